cmake_minimum_required(VERSION 3.19)
project(cgc VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CGC_WERROR "Treat warnings in cgc's own code as errors" OFF)
option(CGC_BUILD_TESTS "Build the test suite" ON)
option(CGC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (scripts/sanitize.sh)" OFF)
if(CGC_SANITIZE)
  # Every target, the tests and apps included; undefined behaviour stops the run (no recovery),
  # so that ctest sees it as a failure.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/Dependencies.cmake)

# Warnings apply to our own targets only, never to the dependencies' headers (included as SYSTEM).
add_library(cgc_warnings INTERFACE)
target_compile_options(cgc_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${CGC_WERROR}>:-Werror>)

# One source per header, in layer folders (docs/architecture.md); the glob keeps the list in one place (src/).
file(GLOB_RECURSE CGC_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
add_library(cgc SHARED ${CGC_SOURCES})
add_library(cgc::cgc ALIAS cgc)
target_include_directories(cgc PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(cgc
  PUBLIC PkgConfig::PETSC PkgConfig::HDF5 Eigen3::Eigen PkgConfig::GSL MPI::MPI_CXX
  PRIVATE cgc::metis $<BUILD_INTERFACE:cgc_warnings>)
target_compile_definitions(cgc PRIVATE CGC_VERSION="${PROJECT_VERSION}")
set_target_properties(cgc PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0
                                     EXPORT_NAME cgc)

add_subdirectory(apps)
add_subdirectory(bench)
if(CGC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(cmake/Install.cmake)
