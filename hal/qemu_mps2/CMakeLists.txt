# Heap-free ports for images that run the application without the board's
# drivers (portable C++: also built on the host, where host_tests/hal tests
# them): a radar front end fed with frames, serial ports on fixed rings, a
# clock set by its owner.
add_library(radavoid_hal_qemu_ports STATIC src/fed_radar_front_end.cpp)
target_include_directories(radavoid_hal_qemu_ports PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Like the emulated HAL, not a radavoid_portable_library: on the host its
# tests' UBSan vptr checks need the classes' typeinfo (the target builds
# compile everything without RTTI anyway).
target_link_libraries(radavoid_hal_qemu_ports PUBLIC radavoid_hal PRIVATE radavoid_options)

if(RADAVOID_PLATFORM STREQUAL "qemu-m4")
  # Tiny board support for QEMU mps2-an386: semihosting console, exit status
  # and host files, SysTick instruction counter (benchmarks.md).
  add_library(radavoid_hal_qemu STATIC src/semihosting.cpp src/console.cpp src/instruction_counter.cpp)
  target_include_directories(radavoid_hal_qemu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(radavoid_hal_qemu PUBLIC radavoid_hal radavoid_hal_qemu_ports PRIVATE radavoid_options)
endif()
