## Ember: mechanically induced reaction in energetic materials, on deal.II.
##
## Configure with   cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
## Build with       cmake --build build -j 2
## Test with        ctest --test-dir build -L quick

cmake_minimum_required(VERSION 3.13.4)

find_package(deal.II 9.4 QUIET
  HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR} /usr/share/cmake/deal.II)
if(NOT ${deal.II_FOUND})
  message(FATAL_ERROR
    "\nEmber needs deal.II 9.4 or newer, which was not found.\n"
    "On Debian 12 run scripts/setup.sh (it installs libdeal.ii-dev), or pass\n"
    "-DDEAL_II_DIR=/path/to/deal.II to cmake.\n")
endif()

# Ember relies on these deal.II features; say which is missing instead of failing
# later with an obscure compile error.
foreach(_feature MPI P4EST PETSC SUNDIALS HDF5 GMSH)
  if(NOT DEAL_II_WITH_${_feature})
    message(FATAL_ERROR
      "\nThe deal.II found in ${DEAL_II_PATH} was configured without ${_feature}.\n"
      "Ember needs deal.II with MPI, P4EST, PETSC, SUNDIALS, HDF5 and GMSH\n"
      "(Debian's libdeal.ii-dev has all of them).\n")
  endif()
endforeach()

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE "Release" CACHE STRING "Debug or Release" FORCE)
endif()

deal_ii_initialize_cached_variables()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

project(ember CXX)
set(EMBER_VERSION "0.1.0")

file(GLOB_RECURSE EMBER_LIBRARY_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/source/*.cc)
list(REMOVE_ITEM EMBER_LIBRARY_SOURCES ${CMAKE_SOURCE_DIR}/source/main.cc)

# The commit and build type each run records (summary.json), refreshed at every build.
set(EMBER_BUILD_INFO ${CMAKE_BINARY_DIR}/generated/build_info.cc)
add_custom_target(ember_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${EMBER_BUILD_INFO}
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -P ${CMAKE_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${EMBER_BUILD_INFO}
  COMMENT "Recording the commit")

# A shared library: physics register themselves through static objects, which a
# static archive would let the linker drop.
add_library(ember_lib SHARED ${EMBER_LIBRARY_SOURCES} ${EMBER_BUILD_INFO})
add_dependencies(ember_lib ember_build_info)
# The explicit force loop and the material updates run at every point of every
# sub-step; deal.II's flags say -O2, these files get -O3 (IEEE arithmetic
# still: no fast-math).
set_source_files_properties(
  ${CMAKE_SOURCE_DIR}/source/physics/mechanics/forces.cc
  ${CMAKE_SOURCE_DIR}/source/materials/hencky_plasticity.cc
  ${CMAKE_SOURCE_DIR}/source/materials/j2_plasticity.cc
  ${CMAKE_SOURCE_DIR}/source/base/symmetric_eigen.cc
  PROPERTIES COMPILE_OPTIONS "-O3")
target_include_directories(ember_lib PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_compile_definitions(ember_lib PUBLIC EMBER_VERSION="${EMBER_VERSION}")
deal_ii_setup_target(ember_lib)

add_executable(ember ${CMAKE_SOURCE_DIR}/source/main.cc)
target_link_libraries(ember ember_lib)
deal_ii_setup_target(ember)
set_target_properties(ember PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Regenerate the checked-in parameter reference: cmake --build build --target parameters-doc
add_custom_target(parameters-doc
  COMMAND ember --print-parameters markdown > ${CMAKE_SOURCE_DIR}/doc/parameters.md
  DEPENDS ember
  COMMENT "Writing doc/parameters.md")

enable_testing()
include(${CMAKE_SOURCE_DIR}/cmake/EmberTests.cmake)
add_subdirectory(tests)

# Benchmarks (verification/), built on demand: cmake --build build --target crk_benchmark
add_executable(crk_benchmark EXCLUDE_FROM_ALL ${CMAKE_SOURCE_DIR}/verification/crk_performance/crk_benchmark.cc)
target_link_libraries(crk_benchmark ember_lib)
deal_ii_setup_target(crk_benchmark)
