radavoid_gtest(avoidance_tests
  SOURCES test_swept_disc_check.cpp test_velocity_obstacle.cpp test_planner.cpp test_planner_world.cpp test_planner_way_round.cpp test_planner_gap.cpp test_planner_wall_follow.cpp test_planner_movers.cpp test_planner_blind.cpp test_planner_look.cpp test_planner_growth.cpp test_planner_passage.cpp test_command_shaper.cpp
  LIBS radavoid_avoidance)
# Planner::reset() against a fresh init() (the application's recovery after a non-finite velocity).
radavoid_gtest(avoidance_reset_tests SOURCES test_planner_reset.cpp LIBS radavoid_avoidance)
