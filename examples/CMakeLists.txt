# Every examples/<name>/main.cpp becomes build/examples/<name>.
# The examples' command lines (CLI11), summary.json files (nlohmann-json) and parameter files
# (toml++) are application code: the installed library needs none of them.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(tomlplusplus REQUIRED)
# toml++ is used header-only (examples/common/parameter_toml.hpp prints floats with
# std::to_chars), so only its include directory, not its shared-library target.
get_target_property(HFDEM_TOMLPP_INCLUDE tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
file(GLOB _mains CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/main.cpp)
foreach(m ${_mains})
  get_filename_component(_dir ${m} DIRECTORY)
  get_filename_component(_name ${_dir} NAME)
  file(GLOB _srcs CONFIGURE_DEPENDS ${_dir}/*.cpp)
  add_executable(${_name} ${_srcs})
  target_link_libraries(${_name} PRIVATE hfdem_scenarios CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_include_directories(${_name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/common)
  target_include_directories(${_name} SYSTEM PRIVATE ${HFDEM_TOMLPP_INCLUDE})
  target_compile_definitions(${_name} PRIVATE
    HFDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HFDEM_PYTHON="${HFDEM_PYTHON}")
  set_target_properties(${_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples)
endforeach()

# The git commit of the sources, embedded at build time (cmake/hfdem_git_info.cmake): the sweep's
# manifest.json names the commit its binary was built from (examples/sweep/provenance.hpp). The
# target runs at every build; the header changes, and sweep recompiles, only with the commit.
if(TARGET sweep)
  set(HFDEM_GIT_INFO_DIR ${CMAKE_BINARY_DIR}/generated)
  add_custom_target(hfdem_git_info
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${HFDEM_GIT_INFO_DIR}/hfdem_git_info.hpp
            -P ${PROJECT_SOURCE_DIR}/cmake/hfdem_git_info.cmake
    BYPRODUCTS ${HFDEM_GIT_INFO_DIR}/hfdem_git_info.hpp
    COMMENT "hfdem: git commit of the sources")
  add_dependencies(sweep hfdem_git_info)
  target_include_directories(sweep PRIVATE ${HFDEM_GIT_INFO_DIR})
  target_compile_definitions(sweep PRIVATE HFDEM_HAVE_GIT_INFO=1)
endif()
