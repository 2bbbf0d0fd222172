# hal/include/hal : interfaces and plain types (no registers).
# hal/chips       : MCU-independent chip drivers (BGT24MTR12, LMX2491, PGA112), SpiDevice, bit-banged SPI.
# hal/cortex_m    : the ARMv7-M system registers (SCB, NVIC, SysTick, DWT, ...), one header.
# hal/emulated    : the emulated implementation: heap-free core (host and qemu-m4), host-only part.
# hal/xmc4700     : XMC4700 MCU drivers, register maps in include/hal/xmc4700/regs/ (xmc4700 build; host:
#                   register-level tests on its emulator/; qemu-m4: target tests, bench). The Position2Go board
#                   composition (RF chain, radar front end) is with the board: firmware/boards/position2go/.
# hal/qemu_mps2   : console, instruction counter, semihosting (qemu-m4 build only).
add_library(radavoid_hal STATIC src/radar_config.cpp)
target_include_directories(radavoid_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
radavoid_portable_library(radavoid_hal)
# The USB CDC-ACM function (portable: no registers). Polymorphic, so on the
# host it is built with RTTI like hal/emulated (UBSan's vptr check needs the
# type info); the target builds apply the no-RTTI, no-exception rules to it.
add_library(radavoid_hal_usb STATIC src/cdc_acm.cpp)
target_link_libraries(radavoid_hal_usb PUBLIC radavoid_hal PRIVATE radavoid_options)

add_subdirectory(cortex_m)
add_subdirectory(chips)
if(RADAVOID_PLATFORM STREQUAL "host")
  add_subdirectory(emulated)
  add_subdirectory(xmc4700)
elseif(RADAVOID_PLATFORM STREQUAL "xmc4700")
  add_subdirectory(xmc4700)
else()
  add_subdirectory(emulated)
  add_subdirectory(qemu_mps2)
  add_subdirectory(xmc4700)
endif()
