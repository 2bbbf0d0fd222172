# radavoid_rig: the closed loop's main-loop rig, heap-free (the host tools and
# tests, and the QEMU images: the benchmarks, the target tests): one turn of
# fw::Application on the emulated HAL with what answers on its FC port behind
# the FcSide seam (the FC model and the vehicle it flies in tools/sim, a
# recorded session, the loopback FC here, a real serial link). Headers only.
add_library(radavoid_rig INTERFACE)
target_include_directories(radavoid_rig INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(radavoid_rig INTERFACE radavoid_firmware_core radavoid_hal_emulated_core)
