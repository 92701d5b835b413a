# Install hfdem into a scratch prefix and build a three-line consumer project against it
# with find_package(hfdem) (issue 2 item 2).
add_test(NAME "package: find_package(hfdem) consumer builds and runs"
  COMMAND ${CMAKE_COMMAND}
    -DHFDEM_SRC=${PROJECT_SOURCE_DIR}
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package_consumer
    -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/package/consumer
    -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_consumer.cmake)
