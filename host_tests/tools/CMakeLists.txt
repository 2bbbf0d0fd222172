# The tool tests' shared helpers (tool_test_support.hpp): scratch directories,
# files, subcommand runs, a pty, simulated recordings, scenario files.
add_library(radavoid_tool_test_support STATIC tool_test_support.cpp)
target_include_directories(radavoid_tool_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(radavoid_tool_test_support PUBLIC GTest::gtest radavoid_sim radavoid_firmware_core
  PRIVATE radavoid_options)
add_subdirectory(sim)
add_subdirectory(radavoid)
