# Register-level tests of the XMC4700 drivers on the host: the drivers are
# linked against an emulated register file instead of real registers.
radavoid_gtest(hal_xmc4700_tests
  SOURCES register_file.cpp test_clock_tree.cpp test_gpio_spi.cpp test_chip_drivers.cpp
          test_lmx2491_ramp.cpp test_watchdog.cpp test_usic_uart.cpp
          test_position2go_rf.cpp test_acquisition.cpp test_config_flash.cpp dwc2_model.cpp test_usb0_device.cpp
  LIBS radavoid_hal_xmc4700 radavoid_hal_usb radavoid_firmware_core radavoid_hal_emulated)
