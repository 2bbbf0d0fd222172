radavoid_gtest(hal_tests
  SOURCES test_radar_config.cpp test_emulated_radar_front_end.cpp test_emulated_serial_port.cpp test_ring_serial_port.cpp
          test_emulated_clock_watchdog.cpp test_cdc_acm.cpp
          test_frame_buffers.cpp
  LIBS radavoid_hal_emulated radavoid_hal_usb)
add_subdirectory(chips)
add_subdirectory(xmc4700)
