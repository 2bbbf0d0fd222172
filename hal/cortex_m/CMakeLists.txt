# The ARMv7-M system registers in one header (header-only, every platform:
# the host's register-level tests check drivers against the same addresses).
add_library(radavoid_cortex_m INTERFACE)
target_include_directories(radavoid_cortex_m INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
