# cmake -DELF=<image.elf> -DNM=<nm> [-DEXPECT_FOUND=<symbols>] -P check_no_heap.cmake
# Fails when the linked image contains a symbol of the heap, of exception
# handling or of RTTI: the firmware promises none of them (docs/style.md).
# With EXPECT_FOUND (the checker's own test on a deliberately bad image) it
# passes only when every listed symbol is reported.
cmake_minimum_required(VERSION 3.25)
foreach(v ELF NM)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_no_heap: -D${v}= is required")
  endif()
endforeach()
execute_process(COMMAND ${NM} --defined-only ${ELF} OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "check_no_heap: ${NM} could not read ${ELF}")
endif()

# Whole symbol names (newlib and libstdc++/libsupc++ for arm-none-eabi; the
# operator new/delete manglings of a 32-bit target use 'j' for size_t).
set(forbidden
  malloc free calloc realloc memalign aligned_alloc posix_memalign
  _malloc_r _free_r _calloc_r _realloc_r _memalign_r _sbrk _sbrk_r __malloc_lock
  __cxa_throw __cxa_rethrow __cxa_allocate_exception __cxa_begin_catch __cxa_end_catch
  __gxx_personality_v0 __cxa_call_unexpected _Unwind_RaiseException _Unwind_Resume
  __cxa_guard_acquire __cxa_atexit __dynamic_cast)
set(forbidden_prefixes _Znwj _Znaj _ZdlPv _ZdaPv _ZTI _ZTS)

set(found "")
string(REPLACE "\n" ";" lines "${symbols}")
foreach(line IN LISTS lines)
  string(REGEX REPLACE "^[0-9a-fA-F]+ +[A-Za-z] +" "" name "${line}")
  if(name IN_LIST forbidden)
    list(APPEND found ${name})
  endif()
  foreach(prefix IN LISTS forbidden_prefixes)
    string(FIND "${name}" "${prefix}" at)
    if(at EQUAL 0)
      list(APPEND found ${name})
    endif()
  endforeach()
endforeach()

if(DEFINED EXPECT_FOUND)
  foreach(symbol IN LISTS EXPECT_FOUND)
    set(hit FALSE)
    foreach(f IN LISTS found)
      string(FIND "${f}" "${symbol}" at)
      if(at EQUAL 0)
        set(hit TRUE)
      endif()
    endforeach()
    if(NOT hit)
      message(FATAL_ERROR "check_no_heap: expected to report ${symbol} in ${ELF}, found only: ${found}")
    endif()
  endforeach()
  message(STATUS "check_no_heap: reports ${EXPECT_FOUND} in ${ELF} as it must")
  return()
endif()

if(found)
  list(REMOVE_DUPLICATES found)
  message(FATAL_ERROR "check_no_heap: ${ELF} links forbidden runtime symbols: ${found}")
endif()
message(STATUS "check_no_heap: ${ELF}: no heap, exception or RTTI symbols")
