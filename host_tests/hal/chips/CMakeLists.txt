# The MCU-independent chip drivers on a recording mock bus and a recording
# GPIO driver: no XMC4700 code is linked.
radavoid_gtest(hal_chips_tests
  SOURCES test_chip_drivers.cpp test_lmx2491_ramp.cpp test_bitbang_spi.cpp
  LIBS radavoid_hal_chips)
# The recording mock bus, for the tests of what is built on the chip drivers
# (the Position2Go RF chain and radar front end).
add_library(radavoid_chips_mock_bus INTERFACE)
target_include_directories(radavoid_chips_mock_bus INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(radavoid_chips_mock_bus INTERFACE radavoid_hal_chips)
