# The host's half of the application's host-versus-Cortex-M4F test: the tool
# the qemu-m4 build's ctest runs (build/host/bin/radavoid_app_vectors), and
# its own tests.
add_library(radavoid_app_vectors_host STATIC app_vectors_host.cpp)
target_include_directories(radavoid_app_vectors_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(radavoid_app_vectors_host PUBLIC radavoid_firmware_core radavoid_hal_emulated radavoid_sim
  PRIVATE radavoid_options)
add_executable(radavoid_app_vectors app_vectors_main.cpp)
target_link_libraries(radavoid_app_vectors PRIVATE radavoid_app_vectors_host radavoid_options)
radavoid_gtest(app_vectors_tests SOURCES test_app_vectors.cpp LIBS radavoid_app_vectors_host)
