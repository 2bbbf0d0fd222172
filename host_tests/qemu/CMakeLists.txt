# Images that run on QEMU mps2-an386 (Cortex-M4F) under ctest.
add_library(radavoid_qtest STATIC qtest.cpp)
target_link_libraries(radavoid_qtest PUBLIC radavoid_hal_qemu PRIVATE radavoid_options)

radavoid_qemu_image(qemu_portable_on_m4 test_portable_on_m4.cpp)
target_link_libraries(qemu_portable_on_m4 PRIVATE radavoid_qtest radavoid_firmware_core)
radavoid_no_heap_test(qemu_portable_on_m4)
radavoid_qemu_test(qemu_portable_on_m4 qemu_portable_on_m4)

# The harness itself: a failing check and a failing assertion must fail ctest.
radavoid_qemu_image(qemu_harness_must_fail harness_must_fail.cpp)
target_link_libraries(qemu_harness_must_fail PRIVATE radavoid_qtest)
radavoid_qemu_test(qemu_harness_failing_check_fails qemu_harness_must_fail
  EXPECT_STATUS 1 EXPECT_OUTPUT "0 passed, 1 failed")

radavoid_qemu_image(qemu_assert_must_fail assert_must_fail.cpp)
target_link_libraries(qemu_assert_must_fail PRIVATE radavoid_qtest)
# 106 = 100 + FaultKind::kAssert (firmware/boards/qemu_mps2/board.cpp).
radavoid_qemu_test(qemu_harness_failing_assert_fails qemu_assert_must_fail
  EXPECT_STATUS 106 EXPECT_OUTPUT "ASSERT FAILED .*assert_must_fail.cpp")

# 108 = 100 + FaultKind::kHeapOrThrow: library error paths fault, never throw.
radavoid_qemu_image(qemu_library_throw_must_fault library_throw_must_fault.cpp)
target_link_libraries(qemu_library_throw_must_fault PRIVATE radavoid_qtest)
radavoid_no_heap_test(qemu_library_throw_must_fault)
radavoid_qemu_test(qemu_library_error_is_a_fault qemu_library_throw_must_fault
  EXPECT_STATUS 108 EXPECT_OUTPUT "FAULT kind=8")

# The no-heap check must catch malloc, new and throw.
radavoid_qemu_image(qemu_heap_canary heap_canary.cpp)
set_source_files_properties(heap_canary.cpp PROPERTIES COMPILE_OPTIONS "-fexceptions;-frtti")
add_test(NAME no_heap_check_catches_malloc_new_throw
  COMMAND ${CMAKE_COMMAND} -DELF=$<TARGET_FILE:qemu_heap_canary> -DNM=${CMAKE_NM}
          "-DEXPECT_FOUND=malloc;_Znwj;__cxa_throw;_sbrk"
          -P ${CMAKE_SOURCE_DIR}/toolchain/check_no_heap.cmake)

# The avoidance stage (planner, libccd in single precision, command shaping).
radavoid_qemu_image(qemu_avoidance_on_m4 test_avoidance_on_m4.cpp)
target_link_libraries(qemu_avoidance_on_m4 PRIVATE radavoid_qtest radavoid_avoidance)
radavoid_no_heap_test(qemu_avoidance_on_m4)
radavoid_qemu_test(qemu_avoidance_on_m4 qemu_avoidance_on_m4)
# The Position2Go drivers on the emulated Cortex-M4F (registers in RAM).
radavoid_qemu_image(qemu_board_on_m4 test_board_on_m4.cpp)
target_link_libraries(qemu_board_on_m4 PRIVATE radavoid_qtest radavoid_hal_xmc4700)
radavoid_no_heap_test(qemu_board_on_m4)
radavoid_qemu_test(qemu_board_on_m4 qemu_board_on_m4)
# The MSP flight-controller link on the Cortex-M4F (codec, link against a loopback FC).
radavoid_qemu_image(qemu_msp_on_m4 test_msp_on_m4.cpp)
target_link_libraries(qemu_msp_on_m4 PRIVATE radavoid_qtest radavoid_firmware_core radavoid_hal_emulated_core
  radavoid_rig)
radavoid_no_heap_test(qemu_msp_on_m4)
radavoid_qemu_test(qemu_msp_on_m4 qemu_msp_on_m4)
# The DSP kernels and the detector on the Cortex-M4F (bit identity with the host).
radavoid_qemu_image(qemu_dsp_on_m4 test_dsp_on_m4.cpp)
target_link_libraries(qemu_dsp_on_m4 PRIVATE radavoid_qtest radavoid_dsp)
radavoid_no_heap_test(qemu_dsp_on_m4)
radavoid_qemu_test(qemu_dsp_on_m4 qemu_dsp_on_m4)
# Tracking (issue 5): Hungarian, filter, ego velocity and tracker on the M4F.
radavoid_qemu_image(qemu_tracking_on_m4 test_tracking_on_m4.cpp)
target_link_libraries(qemu_tracking_on_m4 PRIVATE radavoid_qtest radavoid_tracking)
radavoid_no_heap_test(qemu_tracking_on_m4)
radavoid_qemu_test(qemu_tracking_on_m4 qemu_tracking_on_m4)
# Reliability (issue 10): the application's stuck-channel and non-finite checks on the M4F.
radavoid_qemu_image(qemu_faults_on_m4 test_faults_on_m4.cpp)
target_link_libraries(qemu_faults_on_m4 PRIVATE radavoid_qtest radavoid_firmware_core)
radavoid_no_heap_test(qemu_faults_on_m4)
radavoid_qemu_test(qemu_faults_on_m4 qemu_faults_on_m4)
# The host link (issue 11): command frames, raw-frame records, the flash driver's sequences.
radavoid_qemu_image(qemu_hostlink_on_m4 test_hostlink_on_m4.cpp)
target_link_libraries(qemu_hostlink_on_m4 PRIVATE radavoid_qtest radavoid_firmware_core radavoid_hal_xmc4700)
radavoid_no_heap_test(qemu_hostlink_on_m4)
radavoid_qemu_test(qemu_hostlink_on_m4 qemu_hostlink_on_m4)
# Issue 8: the whole application on the Cortex-M4F (on the heap-free core of
# hal/emulated) against the host build on the same closed-loop frames. The
# host half is build/host/bin/radavoid_app_vectors (host preset; tools/test.sh
# builds it before any test runs).
radavoid_qemu_image(qemu_app_on_m4 test_app_on_m4.cpp)
target_link_libraries(qemu_app_on_m4 PRIVATE radavoid_qtest radavoid_firmware_core radavoid_hal_emulated_core)
radavoid_no_heap_test(qemu_app_on_m4)
set(RADAVOID_HOST_APP_VECTORS ${CMAKE_SOURCE_DIR}/build/host/bin/radavoid_app_vectors CACHE FILEPATH
  "the host build's radavoid_app_vectors (host preset)")
add_test(NAME qemu_app_matches_host
  COMMAND ${CMAKE_COMMAND} -DTOOL=${RADAVOID_HOST_APP_VECTORS} -DELF=$<TARGET_FILE:qemu_app_on_m4>
          -DDIR=${CMAKE_CURRENT_BINARY_DIR}/app_equivalence -P ${CMAKE_CURRENT_SOURCE_DIR}/app_equivalence.cmake)
add_test(NAME qemu_app_difference_is_detected
  COMMAND ${CMAKE_COMMAND} -DTOOL=${RADAVOID_HOST_APP_VECTORS} -DELF=$<TARGET_FILE:qemu_app_on_m4>
          -DDIR=${CMAKE_CURRENT_BINARY_DIR}/app_equivalence_perturbed -DPERTURB_FRAME=30
          -P ${CMAKE_CURRENT_SOURCE_DIR}/app_equivalence.cmake)
# The same with the row scan (cfar_kind = row, its tracker and world keys, a
# wall: extent cells compared too) on the same stimulus recipe (60 frames, 3
# saturated), and its changed-frame check; the comparison's refusal of a
# one-ulp, extent-flag or one-detection difference: app_vectors_tests.
add_test(NAME qemu_app_row_matches_host
  COMMAND ${CMAKE_COMMAND} -DTOOL=${RADAVOID_HOST_APP_VECTORS} -DELF=$<TARGET_FILE:qemu_app_on_m4>
          -DDIR=${CMAKE_CURRENT_BINARY_DIR}/app_equivalence_row -DCFAR_KIND=row
          -P ${CMAKE_CURRENT_SOURCE_DIR}/app_equivalence.cmake)
add_test(NAME qemu_app_row_difference_is_detected
  COMMAND ${CMAKE_COMMAND} -DTOOL=${RADAVOID_HOST_APP_VECTORS} -DELF=$<TARGET_FILE:qemu_app_on_m4>
          -DDIR=${CMAKE_CURRENT_BINARY_DIR}/app_equivalence_row_perturbed -DCFAR_KIND=row -DPERTURB_FRAME=30
          -P ${CMAKE_CURRENT_SOURCE_DIR}/app_equivalence.cmake)
set_tests_properties(qemu_app_matches_host qemu_app_difference_is_detected qemu_app_row_matches_host
  qemu_app_row_difference_is_detected PROPERTIES TIMEOUT 300)
# USB CDC-ACM function (issue 11) on the M4F: descriptors, requests, SerialPort.
radavoid_qemu_image(qemu_usb_on_m4 test_usb_on_m4.cpp)
target_link_libraries(qemu_usb_on_m4 PRIVATE radavoid_qtest radavoid_hal_usb)
radavoid_no_heap_test(qemu_usb_on_m4)
radavoid_qemu_test(qemu_usb_on_m4 qemu_usb_on_m4)
# The text code (TextWriter out of line, describe_error) on the M4F as the board builds it.
radavoid_qemu_image(qemu_text_on_m4 test_text_on_m4.cpp)
target_link_libraries(qemu_text_on_m4 PRIVATE radavoid_qtest radavoid_firmware_core)
radavoid_no_heap_test(qemu_text_on_m4)
radavoid_qemu_test(qemu_text_on_m4 qemu_text_on_m4)
# The portable elementary functions (common/portable_math.hpp) on the M4F: the
# host's result bits, compiled without contraction as the libraries are.
radavoid_qemu_image(qemu_portable_math_on_m4 test_portable_math_on_m4.cpp)
target_link_libraries(qemu_portable_math_on_m4 PRIVATE radavoid_qtest radavoid_common)
set_source_files_properties(test_portable_math_on_m4.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
radavoid_no_heap_test(qemu_portable_math_on_m4)
radavoid_qemu_test(qemu_portable_math_on_m4 qemu_portable_math_on_m4)
