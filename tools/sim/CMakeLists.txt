# radavoid_sim: the radar scene simulator (host only, never linked into the
# firmware): scene and trajectory, IF synthesis of Position2Go ADC codes,
# the ifx-txt writer and reader; the closed loop's flight-controller model,
# vehicle, collision truth (libccd), scenarios and their outputs; the closed
# loop of one scenario on the main-loop rig (scenario_loop).
# May use the standard library freely.
add_library(radavoid_sim STATIC
  src/scene.cpp
  src/if_synthesizer.cpp
  src/ifx_txt.cpp
  src/fc_model.cpp
  src/vehicle_model.cpp
  src/collision_truth.cpp
  src/scenario.cpp
  src/flight_plant.cpp
  src/scenario_loop.cpp
  src/frame_statistics.cpp
  src/recording_profile.cpp)
target_include_directories(radavoid_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(radavoid_sim PUBLIC radavoid_hal radavoid_hal_emulated radavoid_rig PRIVATE radavoid_ccd radavoid_options)
target_compile_options(radavoid_sim PRIVATE -O2)

# Host timing tool: frames per second of a two-pole + floor scene (not a test).
add_executable(radavoid_sim_speed sim_speed.cpp)
target_link_libraries(radavoid_sim_speed PRIVATE radavoid_sim radavoid_options)
# the tool itself works (a smoke run, not a timing: speed is read from its output by hand)
add_test(NAME sim_speed_tool_runs COMMAND radavoid_sim_speed 20)

# The figures comparing simulated frames with real recordings (docs/simulation.md, "Calibration").
add_executable(radavoid_sim_stats sim_stats.cpp)
target_link_libraries(radavoid_sim_stats PRIVATE radavoid_sim radavoid_options)
add_test(NAME sim_stats_tool_runs COMMAND radavoid_sim_stats --frames 2 sim:unsaturated sim:saturated)

# Part "staticdop": the firmware's own velocity against the plant's true velocity per scenario set (not a test).
add_executable(radavoid_own_velocity own_velocity_error.cpp)
target_link_libraries(radavoid_own_velocity PRIVATE radavoid_sim radavoid_options)
add_test(NAME own_velocity_tool_runs COMMAND radavoid_own_velocity --trials 1 paper)
