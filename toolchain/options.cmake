# Compiler options shared by every radavoid target, on one INTERFACE target.

add_library(radavoid_options INTERFACE)
target_compile_options(radavoid_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
  -Wdouble-promotion -Wnull-dereference -Wformat=2 -Wundef
  $<$<COMPILE_LANGUAGE:CXX>:-Wold-style-cast -Wnon-virtual-dtor -Woverloaded-virtual>
  -ffunction-sections -fdata-sections)

# Rules for code that runs on the radar board: no heap, no exceptions, no RTTI,
# no thread-safe static guards. In the target builds they apply to everything;
# on the host the portable libraries are compiled with them too (PRIVATE), so a
# throw or typeid in portable code fails to compile on every platform.
set(RADAVOID_EMBEDDED_CXX_FLAGS -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit)
if(RADAVOID_TARGET_BUILD)
  add_compile_options("$<$<COMPILE_LANGUAGE:CXX>:${RADAVOID_EMBEDDED_CXX_FLAGS}>")
  add_compile_definitions(RADAVOID_TARGET=1 EIGEN_NO_DEBUG)
  # __FILE__ (the assertion records) relative to the repository: the image's
  # bytes, and so its size on docs/benchmarks.md, do not depend on where the
  # tree is checked out.
  add_compile_options(-fmacro-prefix-map=${CMAKE_SOURCE_DIR}/=)
endif()

option(RADAVOID_WERROR "Treat warnings as errors" ON)
if(RADAVOID_WERROR)
  target_compile_options(radavoid_options INTERFACE -Werror)
endif()

option(RADAVOID_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (host only)" OFF)
if(RADAVOID_SANITIZE)
  if(RADAVOID_TARGET_BUILD)
    message(FATAL_ERROR "RADAVOID_SANITIZE is for the host build only")
  endif()
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

option(RADAVOID_FUZZ "Instrument for libFuzzer (clang, host only; build the 'fuzzers' target)" OFF)
if(RADAVOID_FUZZ)
  if(RADAVOID_TARGET_BUILD OR NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RADAVOID_FUZZ needs the host platform and clang (use the fuzz preset)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Helper: a portable library (dsp, tracking, avoidance, firmware core).
# It may use only the C++ library, Eigen, libccd and the libraries it names.
function(radavoid_portable_library name)
  target_link_libraries(${name} PUBLIC radavoid_common PRIVATE radavoid_options)
  target_compile_options(${name} PRIVATE "$<$<COMPILE_LANGUAGE:CXX>:${RADAVOID_EMBEDDED_CXX_FLAGS}>")
endfunction()
