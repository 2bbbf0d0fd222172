# The benchmark image for QEMU mps2-an386 (run by tools/bench).
radavoid_qemu_image(radavoid_bench bench_main.cpp bench_dsp.cpp bench_tracking.cpp bench_avoidance.cpp bench_board.cpp
  bench_msp.cpp bench_faults.cpp bench_hostlink.cpp bench_app.cpp bench_usb.cpp bench_recovery.cpp)
target_link_libraries(radavoid_bench PRIVATE radavoid_firmware_core radavoid_tracking radavoid_avoidance)
target_link_libraries(radavoid_bench PRIVATE radavoid_hal_xmc4700 radavoid_hal_usb)
target_link_libraries(radavoid_bench PRIVATE radavoid_hal_emulated_core)  # bench_app.cpp: the application's ports
# bench_app.cpp, bench_recovery.cpp: the main-loop rig; bench_msp.cpp: its loopback FC.
target_link_libraries(radavoid_bench PRIVATE radavoid_rig)
radavoid_no_heap_test(radavoid_bench)
