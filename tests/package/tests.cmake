# Install hfdem into a scratch prefix (no scenario headers in it) and build a consumer project
# against it with find_package(hfdem): a two-disc program and every installed header in one unit.
add_test(NAME "package: find_package(hfdem) consumer builds and runs"
  COMMAND ${CMAKE_COMMAND}
    -DHFDEM_SRC=${PROJECT_SOURCE_DIR}
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package_consumer
    -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/package/consumer
    -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_consumer.cmake)
