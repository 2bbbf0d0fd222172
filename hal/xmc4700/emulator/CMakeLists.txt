# The XMC4700 emulator (host only): a register file that implements
# mmio::read / mmio::write, delay_us and the interrupt lock for the drivers,
# records every access and models the bits they poll; on it, the DWC2 USB
# core and the VADC/DLR/GPDMA0 acquisition path. Tests and tools link it instead of real registers.
add_library(radavoid_hal_xmc4700_emulator STATIC src/register_file.cpp src/dwc2_model.cpp src/vadc_dma_model.cpp)
target_include_directories(radavoid_hal_xmc4700_emulator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(radavoid_hal_xmc4700_emulator PUBLIC radavoid_hal_xmc4700 PRIVATE radavoid_options)
