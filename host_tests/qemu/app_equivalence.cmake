# cmake -DTOOL=<radavoid_app_vectors> -DELF=<qemu_app_on_m4.elf> -DDIR=<work dir>
#       [-DFRAMES=n] [-DPERTURB_FRAME=k] [-DCFAR_KIND=ca|row] -P app_equivalence.cmake
# The application on the emulated Cortex-M4F against the host build, on the
# same frames: the host tool makes a closed-loop stimulus and runs it through
# the host's application; the QEMU image runs it through the M4F's; the tool
# compares the two: detections, tracks and commands bit for bit, the FC bytes
# with their times, the log stream and the health counters byte for byte. With PERTURB_FRAME the
# image gets a copy in which frame k differs, and the test passes only when
# the comparison FAILS (the check can see a difference). CFAR_KIND (default ca)
# is the detector of the closed loop and of the configuration in the stimulus;
# with row the scene has a wall too and the comparison requires extent cells.
cmake_minimum_required(VERSION 3.25)
foreach(v TOOL ELF DIR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "app_equivalence: -D${v}= is required")
  endif()
endforeach()
if(NOT EXISTS "${TOOL}")
  message(FATAL_ERROR "app_equivalence: ${TOOL} does not exist: build the host preset first "
                      "(tools/test.sh builds every preset before running any test)")
endif()
if(NOT DEFINED FRAMES)
  set(FRAMES 60)
endif()
if(NOT DEFINED CFAR_KIND)
  set(CFAR_KIND ca)
endif()
set(compare_options)
if(CFAR_KIND STREQUAL "row")
  set(compare_options --require-extents)
endif()
file(REMOVE_RECURSE "${DIR}")
file(MAKE_DIRECTORY "${DIR}/m4")

function(run what)
  execute_process(COMMAND ${ARGN} OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE status TIMEOUT 120
                  WORKING_DIRECTORY "${DIR}/m4")
  message("${out}${err}")
  set(${what}_status "${status}" PARENT_SCOPE)
endfunction()

run(generate ${TOOL} generate --out ${DIR}/app_stimulus.bin --frames ${FRAMES} --cfar-kind ${CFAR_KIND})
if(NOT generate_status STREQUAL "0")
  message(FATAL_ERROR "app_equivalence: generating the stimulus failed (${generate_status})")
endif()
run(host ${TOOL} run --stimulus ${DIR}/app_stimulus.bin --results ${DIR}/app_results_host.bin)
if(NOT host_status STREQUAL "0")
  message(FATAL_ERROR "app_equivalence: the host run failed (${host_status})")
endif()
if(DEFINED PERTURB_FRAME)
  run(perturb ${TOOL} perturb --in ${DIR}/app_stimulus.bin --out ${DIR}/m4/app_stimulus.bin --frame ${PERTURB_FRAME})
  if(NOT perturb_status STREQUAL "0")
    message(FATAL_ERROR "app_equivalence: perturbing frame ${PERTURB_FRAME} failed")
  endif()
else()
  file(COPY_FILE "${DIR}/app_stimulus.bin" "${DIR}/m4/app_stimulus.bin")
endif()
# The image reads app_stimulus.bin and writes app_results_m4.bin in its working directory.
run(qemu bash ${CMAKE_CURRENT_LIST_DIR}/../../tools/qemu-run.sh ${ELF})
if(NOT qemu_status STREQUAL "0")
  message(FATAL_ERROR "app_equivalence: the QEMU image failed (${qemu_status})")
endif()
run(compare ${TOOL} compare ${DIR}/app_results_host.bin ${DIR}/m4/app_results_m4.bin ${compare_options})
if(DEFINED PERTURB_FRAME)
  if(compare_status STREQUAL "0")
    message(FATAL_ERROR "app_equivalence: frame ${PERTURB_FRAME} was changed for the M4F, yet the comparison passed")
  endif()
  message("app_equivalence: the changed frame ${PERTURB_FRAME} was seen as a difference, as it must be")
elseif(NOT compare_status STREQUAL "0")
  message(FATAL_ERROR "app_equivalence: the Cortex-M4F build differs from the host build")
endif()
