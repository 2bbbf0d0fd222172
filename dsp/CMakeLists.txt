# dsp/: portable fixed-point radar signal processing (no hal/ includes).
# The detector's stages, each in its own file, composed by src/detector.cpp.
add_library(radavoid_dsp STATIC src/fft.cpp src/window.cpp src/cfar.cpp src/range_stage.cpp src/doppler_stage.cpp
  src/power_map.cpp src/interpolation.cpp src/monopulse.cpp src/detector.cpp)
target_include_directories(radavoid_dsp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
radavoid_portable_library(radavoid_dsp)
# Detections must be bit-identical on the host and the Cortex-M4F (issue 8):
# no fused multiply-add contraction (GCC contracts by default in C++ for the
# M4F's VFMA; the x86-64 host has no FMA), so every float result is the same
# sequence of IEEE single-precision operations on both.
target_compile_options(radavoid_dsp PRIVATE -ffp-contract=off)
