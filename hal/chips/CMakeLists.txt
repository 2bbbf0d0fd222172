# MCU-independent chip drivers (BGT24MTR12, LMX2491, PGA112), the SpiDevice
# concept they are templated on and the bit-banged SPI over any GpioDriver.
# Depends only on the HAL interfaces: built and tested on every platform
# without MCU code (host_tests/hal/chips).
add_library(radavoid_hal_chips STATIC src/lmx2491_ramp.cpp)
target_include_directories(radavoid_hal_chips PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(radavoid_hal_chips PUBLIC radavoid_hal PRIVATE radavoid_options)
