radavoid_gtest(common_tests SOURCES test_text_writer.cpp LIBS radavoid_common)
# common/portable_math.hpp: the functions against the C library, and the hash
# the Cortex-M4F image reproduces (built as the libraries are: no contraction).
radavoid_gtest(common_portable_math_tests SOURCES test_portable_math.cpp LIBS radavoid_common)
set_source_files_properties(test_portable_math.cpp
  PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-Wno-double-promotion;-Wno-conversion;-Wno-sign-conversion")
