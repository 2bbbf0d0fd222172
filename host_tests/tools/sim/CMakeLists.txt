radavoid_gtest(sim_tests
  SOURCES test_if_synthesizer.cpp test_scene_objects.cpp test_sim_front_end.cpp test_ifx_txt.cpp
          test_recording_profile.cpp
  LIBS radavoid_sim)
# The closed loop's models: flight controller (docs/msp.md, byte for byte and timings),
# vehicle, collision truth, scenarios.
radavoid_gtest(sim_loop_tests
  SOURCES test_fc_model.cpp test_vehicle_model.cpp test_collision_truth.cpp test_scenario.cpp
          test_scenario_sets.cpp test_flight_plant.cpp
  LIBS radavoid_sim radavoid_firmware_core radavoid_hal_emulated radavoid_tool_test_support)
# The closed-loop rig (tools/rig) and the one-scenario loop on it.
radavoid_gtest(rig_tests SOURCES test_main_loop_rig.cpp test_takeover.cpp
  LIBS radavoid_sim radavoid_rig radavoid_firmware_core radavoid_hal_emulated)
