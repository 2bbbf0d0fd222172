# The heap-free ports of hal/qemu_mps2 (portable C++), on the host.
radavoid_gtest(hal_qemu_ports_tests
  SOURCES test_ring_serial_port.cpp test_fed_radar_front_end.cpp
  LIBS radavoid_hal_qemu_ports)
