# XMC4700 MCU drivers only (the chips on the board are in hal/chips, the
# Position2Go composition in firmware/boards/position2go). Register maps are in
# include/hal/xmc4700/regs/; registers are reached only through mmio::read /
# mmio::write, so host tests run the same code on the emulated register file
# (emulator/: radavoid_hal_xmc4700_emulator, which also provides delay_us);
# the target links mmio_target.cpp and cpu_target.cpp.
add_library(radavoid_hal_xmc4700 STATIC
  src/clock_tree.cpp
  src/systick_clock.cpp
  src/gpio.cpp
  src/scu.cpp
  src/bitbang_spi.cpp
  src/watchdog.cpp
  src/nvic.cpp
  src/usic_uart.cpp
  src/adc_acquisition.cpp
  src/config_flash.cpp
  src/usb0_device.cpp
  src/usb_clock.cpp)
# On the host the library is built like hal/emulated (with RTTI, which
# UBSan's vptr check needs); the target build applies the no-RTTI,
# no-exception rules to it.
# qemu-m4: the same drivers on a RAM register bank (mmio_ram.cpp), for
# target tests and instruction counts on the Cortex-M4F.
if(RADAVOID_PLATFORM STREQUAL "xmc4700")
  target_sources(radavoid_hal_xmc4700 PRIVATE src/mmio_target.cpp src/cpu_target.cpp)
  # The flash sequences that run from RAM, as their own object so the image
  # check can prove they reach nothing outside themselves.
  add_library(radavoid_flash_ramfunc OBJECT src/flash_ram_target.cpp)
  target_include_directories(radavoid_flash_ramfunc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  # radavoid_hal: hal/volatile_reg.hpp; radavoid_cortex_m: the DWT cycle counter.
  target_link_libraries(radavoid_flash_ramfunc PRIVATE radavoid_hal radavoid_cortex_m radavoid_options)
  target_sources(radavoid_hal_xmc4700 PRIVATE $<TARGET_OBJECTS:radavoid_flash_ramfunc>)
  add_test(NAME xmc4700_flash_sequences_self_contained_in_ram
    COMMAND ${CMAKE_COMMAND} -DOBJ=$<TARGET_OBJECTS:radavoid_flash_ramfunc> -DOBJDUMP=${CMAKE_OBJDUMP}
            -P ${CMAKE_SOURCE_DIR}/toolchain/check_ramfunc.cmake)
  add_library(radavoid_ramfunc_bad_sample OBJECT ${CMAKE_SOURCE_DIR}/host_tests/hal/xmc4700/ramfunc_calls_flash.cpp)
  target_link_libraries(radavoid_ramfunc_bad_sample PRIVATE radavoid_options)
  add_test(NAME ramfunc_check_catches_a_call_to_flash
    COMMAND ${CMAKE_COMMAND} -DOBJ=$<TARGET_OBJECTS:radavoid_ramfunc_bad_sample> -DOBJDUMP=${CMAKE_OBJDUMP}
            -DEXPECT_CALLS=1 -P ${CMAKE_SOURCE_DIR}/toolchain/check_ramfunc.cmake)
elseif(RADAVOID_PLATFORM STREQUAL "qemu-m4")
  target_sources(radavoid_hal_xmc4700 PRIVATE src/mmio_ram.cpp src/cpu_target.cpp src/flash_ram_mmio.cpp)
else()
  # Host: the flash sequences on the emulated register file.
  target_sources(radavoid_hal_xmc4700 PRIVATE src/flash_ram_mmio.cpp)
endif()
target_include_directories(radavoid_hal_xmc4700 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(radavoid_hal_xmc4700
  PUBLIC radavoid_hal radavoid_hal_chips radavoid_cortex_m PRIVATE radavoid_options)
if(RADAVOID_PLATFORM STREQUAL "host")
  add_subdirectory(emulator)
endif()
