# Every global symbol a renamed libccd variant defines carries its prefix
# (a libccd version with a new function would otherwise clash with the other
# variant in one executable). -DARCHIVE=... -DNM=... -DPREFIX=...
execute_process(COMMAND ${NM} -g --defined-only ${ARCHIVE} OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "nm failed on ${ARCHIVE}")
endif()
string(REPLACE "\n" ";" lines "${out}")
set(count 0)
foreach(line IN LISTS lines)
  if(line MATCHES "^[0-9a-fA-F]+ [A-Z] (.+)$")
    # AddressSanitizer adds one __odr_asan.<name> per global: the name counts.
    string(REGEX REPLACE "^__odr_asan\\." "" sym "${CMAKE_MATCH_1}")
    math(EXPR count "${count} + 1")
    string(FIND "${sym}" "${PREFIX}" at)
    if(NOT at EQUAL 0)
      message(FATAL_ERROR "${ARCHIVE}: global symbol ${sym} is not renamed (add it to RADAVOID_CCD_SYMBOLS)")
    endif()
  endif()
endforeach()
if(count EQUAL 0)
  message(FATAL_ERROR "${ARCHIVE}: no global symbols found")
endif()
message(STATUS "${count} global symbols, all with ${PREFIX}")
