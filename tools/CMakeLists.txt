# tools/: host programs and scripts; nothing in the firmware depends on them.
if(RADAVOID_PLATFORM STREQUAL "host" OR RADAVOID_PLATFORM STREQUAL "qemu-m4")
  add_subdirectory(rig)         # the closed loop's main-loop rig (heap-free: host and QEMU images)
endif()
if(RADAVOID_PLATFORM STREQUAL "qemu-m4")
  add_subdirectory(benchmark)   # the QEMU benchmark image run by tools/bench
endif()
if(RADAVOID_PLATFORM STREQUAL "host")
  add_subdirectory(sim)         # radar scene simulator (host only)
  add_subdirectory(radavoid)    # the host program: capture (replay, sim, plot to come)
endif()
