# Tiny board support for QEMU mps2-an386: semihosting console, exit status
# and host files, SysTick instruction counter (docs/benchmarks.md). The ports the
# QEMU images run the application on (radar front end, serial ports, clock)
# are the emulated HAL's heap-free core (hal/emulated, radavoid_hal_emulated_core).
add_library(radavoid_hal_qemu STATIC src/semihosting.cpp src/console.cpp src/instruction_counter.cpp)
target_include_directories(radavoid_hal_qemu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(radavoid_hal_qemu PUBLIC radavoid_hal PRIVATE radavoid_cortex_m radavoid_options)
