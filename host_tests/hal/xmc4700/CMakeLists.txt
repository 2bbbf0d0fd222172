# Register-level tests of the XMC4700 drivers on the host: the drivers are
# linked against the emulated register file (hal/xmc4700/emulator) instead of
# real registers.
radavoid_gtest(hal_xmc4700_tests
  SOURCES test_clock_tree.cpp test_gpio_spi.cpp test_watchdog.cpp test_usic_uart.cpp
          test_acquisition.cpp test_config_flash.cpp test_usb0_device.cpp
  LIBS radavoid_hal_xmc4700_emulator radavoid_position2go_composition radavoid_chips_mock_bus
       radavoid_hal_usb radavoid_firmware_core radavoid_hal_emulated)
