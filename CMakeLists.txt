cmake_minimum_required(VERSION 3.13.4)

find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
# Must precede project(): it fixes the compiler and the cached flags to deal.II's.
deal_ii_initialize_cached_variables()

project(riprap LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Debug or Release" FORCE)
endif()

if(NOT DEAL_II_WITH_P4EST OR NOT DEAL_II_WITH_TRILINOS OR NOT DEAL_II_WITH_MPI)
  message(FATAL_ERROR "riprap needs deal.II configured with p4est, Trilinos and MPI")
endif()

# Debian's deal.II leaks -g into its flags: Release objects would carry debug info,
# which doubles compile time and object size for no use.
string(REPLACE "-g " " " DEAL_II_CXX_FLAGS "${DEAL_II_CXX_FLAGS}")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The DEM's rigid-body algebra (quaternions, principal axes) uses Eigen.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

file(GLOB_RECURSE RIPRAP_SOURCES CONFIGURE_DEPENDS source/*/*.cc)
# The four-wide momentum kernel (source/fluid/momentum_kernel_avx2.cc) is x86-64 only;
# it runs where the CPU has AVX2 and FMA, checked at run time.
set(RIPRAP_AVX2_KERNEL ${CMAKE_SOURCE_DIR}/source/fluid/momentum_kernel_avx2.cc)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(RIPRAP_WITH_AVX2_KERNEL ON)
else()
  list(REMOVE_ITEM RIPRAP_SOURCES ${RIPRAP_AVX2_KERNEL})
endif()
# The version that run summaries report: `git describe` at each build.
set(RIPRAP_VERSION_SOURCE ${CMAKE_BINARY_DIR}/generated/version.cc)
set(RIPRAP_WRITE_VERSION ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
  -DOUTPUT=${RIPRAP_VERSION_SOURCE} -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake)
execute_process(COMMAND ${RIPRAP_WRITE_VERSION})
add_custom_target(riprap_version COMMAND ${RIPRAP_WRITE_VERSION}
  BYPRODUCTS ${RIPRAP_VERSION_SOURCE})
add_library(riprap_lib SHARED ${RIPRAP_SOURCES} ${RIPRAP_VERSION_SOURCE})
add_dependencies(riprap_lib riprap_version)
set_target_properties(riprap_lib PROPERTIES OUTPUT_NAME riprap)
target_include_directories(riprap_lib PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(riprap_lib Eigen3::Eigen)
target_compile_options(riprap_lib PRIVATE -Wall -Wextra)
# -O3 vectorises the loops of the momentum cell matrices and inlines the matrix-free
# operator's point loop (deal.II's flags give -O2).
set_source_files_properties(source/fluid/navier_stokes_projection.cc
  source/fluid/momentum_operator.cc PROPERTIES COMPILE_OPTIONS -O3)
deal_ii_setup_target(riprap_lib)
target_precompile_headers(riprap_lib PRIVATE ${CMAKE_SOURCE_DIR}/include/riprap/core/precompiled.h)
if(RIPRAP_WITH_AVX2_KERNEL)
  # Its deal.II headers must see its own vectorisation width first: no shared
  # precompiled header.
  set_source_files_properties(${RIPRAP_AVX2_KERNEL} PROPERTIES
    COMPILE_OPTIONS "-O3;-mavx2;-mfma" SKIP_PRECOMPILE_HEADERS ON)
  set_source_files_properties(source/fluid/momentum_operator.cc PROPERTIES
    COMPILE_DEFINITIONS RIPRAP_WITH_AVX2_KERNEL)
endif()

# `riprap study` draws its plot with scripts/plot_study.
set_source_files_properties(source/study/study.cc PROPERTIES
  COMPILE_DEFINITIONS RIPRAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(riprap source/main.cc)
target_link_libraries(riprap riprap_lib)
deal_ii_setup_target(riprap)

enable_testing()
add_subdirectory(tests)
