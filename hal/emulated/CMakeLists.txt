# The emulated HAL: the same interfaces as the board, backed by buffers, so the
# firmware runs unchanged on the host (tests, replay, closed-loop simulation)
# and in the QEMU images that run the application.
#
# radavoid_hal_emulated_core: the heap-free part (radar front end on given
# buffers, ring serial ports, clock, LED, watchdog), built for the host and
# for qemu-m4. Like the USB class, not a radavoid_portable_library: on the
# host its tests' UBSan vptr checks need the classes' typeinfo (the target
# builds compile everything without RTTI anyway).
add_library(radavoid_hal_emulated_core STATIC
  src/emulated_radar_front_end.cpp
  src/ring_serial_port.cpp
  src/emulated_led.cpp
  src/emulated_watchdog.cpp)
target_include_directories(radavoid_hal_emulated_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(radavoid_hal_emulated_core PUBLIC radavoid_hal PRIVATE radavoid_options)

if(RADAVOID_PLATFORM STREQUAL "host")
  # The host-only part (heap, OS): the serial port sized at run time with its
  # std::vector conveniences, the configuration flash with power cuts.
  add_library(radavoid_hal_emulated STATIC
    src/emulated_serial_port.cpp
    src/emulated_config_flash.cpp)
  target_link_libraries(radavoid_hal_emulated PUBLIC radavoid_hal_emulated_core PRIVATE radavoid_options)

  # The host's RADAVOID_ASSERT handler (print and abort). Every portable library
  # gets it through radavoid_common on the host; on the targets the board's
  # fault handler provides the same symbol.
  add_library(radavoid_host_assert STATIC src/host_assert.cpp)
  target_link_libraries(radavoid_host_assert PRIVATE radavoid_common radavoid_options)
endif()
