# The Position2Go board composition (firmware/boards/position2go/include):
# the RF chain on mock buses, its pins on the emulated XMC4700 registers.
radavoid_gtest(position2go_board_tests
  SOURCES test_position2go_rf.cpp
  LIBS radavoid_position2go_composition radavoid_hal_xmc4700_emulator radavoid_chips_mock_bus)
