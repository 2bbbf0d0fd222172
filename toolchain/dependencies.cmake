# Eigen and libccd, both from Debian's packages.
#  host:    Debian's libeigen3-dev and libccd-dev (libccd there is double precision).
#  targets: Eigen's headers from the same package; libccd compiled here from
#           Debian's source package (tools/setup.sh unpacks it into .deps/) in
#           single precision, as a static library.

# Eigen: header-only. Fixed-size float matrices only; EIGEN_NO_MALLOC makes any
# dynamic allocation an assertion on the host, and the target's link-time
# no-heap check catches what the assertion cannot.
add_library(radavoid_eigen INTERFACE)
if(RADAVOID_TARGET_BUILD)
  find_path(RADAVOID_EIGEN_INCLUDE_DIR Eigen/Core PATHS /usr/include/eigen3 NO_CMAKE_FIND_ROOT_PATH REQUIRED)
  target_include_directories(radavoid_eigen SYSTEM INTERFACE ${RADAVOID_EIGEN_INCLUDE_DIR})
else()
  find_package(Eigen3 3.4 REQUIRED CONFIG)
  target_link_libraries(radavoid_eigen INTERFACE Eigen3::Eigen)
endif()
# The same definitions in every translation unit that sees an Eigen type (ODR,
# alignment): they travel with the target.
target_compile_definitions(radavoid_eigen INTERFACE
  EIGEN_NO_MALLOC EIGEN_DONT_VECTORIZE EIGEN_MAX_STATIC_ALIGN_BYTES=0 EIGEN_NO_IO)

add_library(radavoid_ccd INTERFACE)
if(RADAVOID_TARGET_BUILD)
  set(RADAVOID_CCD_SOURCE_DIR "${CMAKE_SOURCE_DIR}/.deps/libccd-src" CACHE PATH "Debian libccd source tree")
  if(NOT EXISTS "${RADAVOID_CCD_SOURCE_DIR}/src/ccd.c")
    message(FATAL_ERROR "libccd source not found in ${RADAVOID_CCD_SOURCE_DIR}: run tools/setup.sh")
  endif()
  set(ccd_gen "${CMAKE_BINARY_DIR}/ccd_config/ccd")
  file(MAKE_DIRECTORY "${ccd_gen}")
  file(WRITE "${ccd_gen}/config.h"
    "#ifndef __CCD_CONFIG_H__\n#define __CCD_CONFIG_H__\n#define CCD_SINGLE\n#endif\n")
  # Only the allocation-free parts are called (GJK/MPR intersection); EPA's
  # polytope code is compiled but never referenced, and --gc-sections drops it.
  add_library(ccd_m4 STATIC
    ${RADAVOID_CCD_SOURCE_DIR}/src/ccd.c
    ${RADAVOID_CCD_SOURCE_DIR}/src/mpr.c
    ${RADAVOID_CCD_SOURCE_DIR}/src/polytope.c
    ${RADAVOID_CCD_SOURCE_DIR}/src/support.c
    ${RADAVOID_CCD_SOURCE_DIR}/src/vec3.c)
  target_include_directories(ccd_m4 SYSTEM PUBLIC "${CMAKE_BINARY_DIR}/ccd_config" "${RADAVOID_CCD_SOURCE_DIR}/src")
  target_compile_definitions(ccd_m4 PUBLIC CCD_STATIC_DEFINE)
  # -ffp-contract=off: no VFMA fusing (the host links Debian's double-precision libccd:
  # its contact answers can differ from the M4F's only at the boundary).
  target_compile_options(ccd_m4 PRIVATE -O2 -ffunction-sections -fdata-sections -w -ffp-contract=off)
  target_link_libraries(radavoid_ccd INTERFACE ccd_m4)
else()
  find_package(ccd REQUIRED CONFIG)
  target_link_libraries(radavoid_ccd INTERFACE ccd)
endif()
