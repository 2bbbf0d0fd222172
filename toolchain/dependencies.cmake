# Eigen and libccd, both from Debian's packages.
#  Eigen:  the headers of libeigen3-dev (host: its CMake package).
#  libccd: compiled here from Debian's source package (tools/setup.sh unpacks
#          it into .deps/), the same way for the host and the targets
#          (toolchain/libccd.cmake).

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

include(${CMAKE_CURRENT_LIST_DIR}/libccd.cmake)
# radavoid_ccd_single: the avoidance stage's libccd, single precision on every
# platform. radavoid_ccd (host only): double precision for the simulator's
# collision truth, its symbols renamed so both fit in one executable.
radavoid_add_libccd(radavoid_libccd_single SINGLE)
add_library(radavoid_ccd_single INTERFACE)
target_link_libraries(radavoid_ccd_single INTERFACE radavoid_libccd_single)
if(NOT RADAVOID_TARGET_BUILD)
  radavoid_add_libccd(radavoid_libccd_double DOUBLE SYMBOL_PREFIX radavoid_ccd_double_)
  add_library(radavoid_ccd INTERFACE)
  target_link_libraries(radavoid_ccd INTERFACE radavoid_libccd_double)
endif()
