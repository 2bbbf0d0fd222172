# The flashable Position2Go image: bin/radavoid.elf, .hex, .bin (and .map).
add_executable(radavoid_position2go main.cpp board.cpp vectors.cpp)
target_link_libraries(radavoid_position2go PRIVATE
  radavoid_board_cortex_m4 radavoid_firmware_core radavoid_position2go_composition radavoid_hal_xmc4700 radavoid_hal_usb
  radavoid_options)
set_target_properties(radavoid_position2go PROPERTIES OUTPUT_NAME radavoid)
radavoid_firmware_image(radavoid_position2go LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/xmc4700.ld HEX_BIN)
radavoid_no_heap_test(radavoid_position2go)
# Code runs from the cached flash alias; the stack is in PSRAM/DSRAM.
radavoid_vector_table_test(radavoid_position2go FLASH 0x08000000 0x08180000 STACK 0x1FFE8000 0x20040000)

# `cmake --build --preset xmc4700 --target flash`: OpenOCD + J-Link (tools/flash.sh).
add_custom_target(flash
  COMMAND bash ${CMAKE_SOURCE_DIR}/tools/flash.sh
  DEPENDS radavoid_position2go
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  USES_TERMINAL)
