# host_tests/ mirrors the source tree. On the host: GoogleTest suites, one
# executable per library. In the qemu-m4 build: images that run on the
# emulated Cortex-M4F (qemu/). The xmc4700 build tests its image where it is
# built (firmware/boards/position2go).
if(RADAVOID_PLATFORM STREQUAL "host")
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # radavoid_gtest(<name> SOURCES <files...> LIBS <libraries...>)
  function(radavoid_gtest name)
    cmake_parse_arguments(arg "" "" "SOURCES;LIBS" ${ARGN})
    add_executable(${name} ${arg_SOURCES})
    target_link_libraries(${name} PRIVATE ${arg_LIBS} GTest::gtest GTest::gtest_main radavoid_options)
    # Each build tree has its own scratch directory (gtest's TempDir()), so two
    # build trees or worktrees testing at once never share files.
    set(tmp ${CMAKE_BINARY_DIR}/test_tmp)
    file(MAKE_DIRECTORY ${tmp})
    if(RADAVOID_SANITIZE)
      # Third-party libraries' own leaks (PLplot's font stack) are suppressed; ours are not.
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300
        ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/toolchain/lsan_third_party.supp"
        ENVIRONMENT_MODIFICATION "TEST_TMPDIR=set:${tmp}/")
    else()
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300
        ENVIRONMENT_MODIFICATION "TEST_TMPDIR=set:${tmp}/")
    endif()
  endfunction()
  add_subdirectory(common)
  add_subdirectory(dsp)
  add_subdirectory(hal)
  add_subdirectory(boards)
  add_subdirectory(tracking)
  add_subdirectory(avoidance)
  add_subdirectory(firmware)
  add_subdirectory(tools)
  add_subdirectory(qemu/host)   # the host's half of the QEMU application test
  # Every tracked C/C++ file as clang-format makes it (the repository's .clang-format).
  add_test(NAME clang_format_clean COMMAND bash ${CMAKE_SOURCE_DIR}/tools/format_check.sh)
  if(RADAVOID_FUZZ)
    add_subdirectory(fuzz)
  endif()
elseif(RADAVOID_PLATFORM STREQUAL "qemu-m4")
  add_subdirectory(qemu)
endif()
# The generated benchmark page against the build (each platform its part).
add_subdirectory(docs)
