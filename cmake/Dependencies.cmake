# Every dependency is a Debian 12 package; a missing one stops configure naming that package.
find_package(PkgConfig QUIET)
if(NOT PkgConfig_FOUND)
  message(FATAL_ERROR "pkg-config not found: apt-get install pkg-config")
endif()

macro(cgc_require_pkg target module debpkg)
  pkg_check_modules(${target} QUIET IMPORTED_TARGET GLOBAL ${module})
  if(NOT ${target}_FOUND)
    message(FATAL_ERROR "${module} not found through pkg-config: apt-get install ${debpkg}")
  endif()
endmacro()

cgc_require_pkg(PETSC PETSc petsc-dev)
# PETSc.pc lacks HDF5's include directory, and petscviewerhdf5.h includes <hdf5.h>.
cgc_require_pkg(HDF5 hdf5-openmpi libhdf5-openmpi-dev)
cgc_require_pkg(GSL gsl libgsl-dev)

find_package(Eigen3 3.3 QUIET NO_MODULE)
if(NOT Eigen3_FOUND)
  message(FATAL_ERROR "Eigen3 not found: apt-get install libeigen3-dev")
endif()

find_package(MPI QUIET COMPONENTS C CXX)
if(NOT MPI_FOUND)
  message(FATAL_ERROR "MPI not found: apt-get install libopenmpi-dev openmpi-bin")
endif()

find_path(METIS_INCLUDE_DIR metis.h)
find_library(METIS_LIBRARY metis)
if(NOT METIS_INCLUDE_DIR OR NOT METIS_LIBRARY)
  message(FATAL_ERROR "METIS not found: apt-get install libmetis-dev")
endif()
add_library(cgc::metis INTERFACE IMPORTED)
set_target_properties(cgc::metis PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES ${METIS_INCLUDE_DIR}
  INTERFACE_LINK_LIBRARIES ${METIS_LIBRARY})

if(CGC_BUILD_TESTS)
  find_package(Catch2 2 QUIET CONFIG)
  if(NOT Catch2_FOUND)
    message(FATAL_ERROR "Catch2 2.x not found: apt-get install catch2")
  endif()
endif()
