# avoidance/: portable velocity-obstacle planner, sidestep mode, collision
# checks (libccd) and command shaping.
add_library(radavoid_avoidance STATIC
  src/command_shaper.cpp
  src/planner.cpp
  src/swept_disc_check.cpp
  src/velocity_obstacle.cpp)
target_include_directories(radavoid_avoidance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(radavoid_avoidance PUBLIC radavoid_tracking PRIVATE radavoid_ccd_single)
radavoid_portable_library(radavoid_avoidance)
# Commands bit-identical on the host and the Cortex-M4F (see tracking/).
target_compile_options(radavoid_avoidance PRIVATE -ffp-contract=off)
