# firmware/: the application (portable, runs on the board and the host) and
# the board support (startup, linker scripts, vector tables).
add_library(radavoid_firmware_core STATIC
  src/self_test.cpp
  src/config/text_parse.cpp
  src/config/config.cpp
  src/config/config_store.cpp
  src/log/cobs.cpp
  src/log/crc16.cpp
  src/log/log_records.cpp
  src/hostlink/ifx_frame_message.cpp
  src/hostlink/host_command.cpp
  src/hostlink/frame_record.cpp
  src/msp/codec.cpp
  src/msp/messages.cpp
  src/msp/link.cpp
  src/msp/handshake.cpp
  src/msp/rc_stream.cpp
  src/msp/poll_scheduler.cpp
  src/msp/apply_check.cpp
  src/app/application.cpp
  src/app/stage_checks.cpp
  src/app/host_commands.cpp
  src/app/gain_control.cpp
  src/app/radar_supervisor.cpp
  src/app/own_motion.cpp
  src/app/mission.cpp
  src/app/stage_guard.cpp
  src/app/log_writer.cpp
  src/app/host_link.cpp)
target_include_directories(radavoid_firmware_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(radavoid_firmware_core PUBLIC radavoid_hal radavoid_dsp radavoid_tracking radavoid_avoidance)
radavoid_portable_library(radavoid_firmware_core)
# The application's float code (gain control, velocity filter, sidestep
# offset) bit-identical on the host and the Cortex-M4F: no contraction.
target_compile_options(radavoid_firmware_core PRIVATE -ffp-contract=off)

# The Position2Go board composition (header-only: the RF chain of chip
# drivers and the radar front end on the XMC4700 drivers), for the image and
# the host's board tests.
if(RADAVOID_PLATFORM MATCHES "^(host|xmc4700)$")
  add_library(radavoid_position2go_composition INTERFACE)
  target_include_directories(radavoid_position2go_composition
    INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/boards/position2go/include)
  target_link_libraries(radavoid_position2go_composition INTERFACE radavoid_hal_xmc4700 radavoid_hal_chips)
endif()

if(RADAVOID_TARGET_BUILD)
  include(${CMAKE_SOURCE_DIR}/toolchain/firmware_image.cmake)
  # Start-up, fault handling and core vectors shared by both Cortex-M4F boards.
  add_library(radavoid_board_cortex_m4 OBJECT
    boards/cortex_m4/startup.cpp boards/cortex_m4/fault.cpp)
  target_link_libraries(radavoid_board_cortex_m4
    PUBLIC radavoid_common radavoid_hal radavoid_cortex_m PRIVATE radavoid_options)
  target_include_directories(radavoid_board_cortex_m4 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/boards)
  if(RADAVOID_PLATFORM STREQUAL "xmc4700")
    add_subdirectory(boards/position2go)
  else()
    add_subdirectory(boards/qemu_mps2)
  endif()
endif()
