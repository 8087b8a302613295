cmake_minimum_required(VERSION 3.25)
project(sph VERSION 0.1.0 DESCRIPTION "Header-only C++20 smoothed particle hydrodynamics" LANGUAGES C CXX)

# When sph is the top-level project, build its programs and tests; as a subproject
# (add_subdirectory) it only provides the targets sph::sph and sph::io.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(SPH_TOP_LEVEL ON)
else()
  set(SPH_TOP_LEVEL OFF)
endif()

option(SPH_BUILD_TESTS    "Build the Catch2 test suite"          ${SPH_TOP_LEVEL})
option(SPH_BUILD_EXAMPLES "Build the example programs"           ${SPH_TOP_LEVEL})
option(SPH_BUILD_BENCH    "Build the benchmarks"                 ${SPH_TOP_LEVEL})
option(SPH_WERROR         "Treat compiler warnings as errors"    OFF)
option(SPH_WITH_IO        "Provide sph::io (HDF5 snapshots)"     ON)
option(SPH_BUILD_FUZZERS  "Build the libFuzzer harnesses (clang; preset fuzz)" OFF)
option(SPH_PCH            "Precompile the standard and Eigen headers of the project's own targets" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP COMPONENTS CXX)
# Highway: the portable SIMD of the neighbour filter (tree/candidate_filter.hpp), compiled for the
# instruction set the compiler flags select.
find_package(hwy 1.0 REQUIRED)

# ---- sph::sph : the header-only library ------------------------------------------------------
add_library(sph INTERFACE)
add_library(sph::sph ALIAS sph)
target_compile_features(sph INTERFACE cxx_std_20)
target_include_directories(sph INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sph INTERFACE Eigen3::Eigen hwy::hwy)
# Highway 1.0.3 (Debian 12) leaves AVX3_DL out of the dynamic targets unless asked, but makes it
# the static target when the compiler flags allow it (-march=native on Ice Lake or Zen 4), and then
# stops with "best baseline should be included in dynamic targets". Asking for it keeps the native
# build working there; the portable build gains one more target for the dispatch to choose.
target_compile_definitions(sph INTERFACE HWY_WANT_AVX3_DL)
# No errno from math functions: std::sqrt and friends then compile to one instruction, which is
# what lets the loops over a particle's neighbours vectorise (nothing here reads errno).
# No trapping floating-point operations (Clang's default, not GCC's): GCC otherwise turns
# max(0, 2 - q)^3 in the kernels into a branch it may not execute speculatively, and the loops
# over neighbours stay scalar. Nothing here enables or reads floating-point exceptions; the
# results keep IEEE semantics (no reassociation, no contraction beyond the compiler's default).
target_compile_options(sph INTERFACE $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-fno-math-errno -fno-trapping-math>)
if(OpenMP_CXX_FOUND)
  target_link_libraries(sph INTERFACE OpenMP::OpenMP_CXX)
endif()
install(TARGETS sph EXPORT sphTargets)

# ---- sph::io : HDF5 snapshots (only users who write snapshots link HDF5) ---------------------
if(SPH_WITH_IO)
  find_package(HDF5 REQUIRED COMPONENTS C)
  add_library(sph_io INTERFACE)
  add_library(sph::io ALIAS sph_io)
  set_target_properties(sph_io PROPERTIES EXPORT_NAME io)
  target_link_libraries(sph_io INTERFACE sph HDF5::HDF5)
  install(TARGETS sph_io EXPORT sphIoTargets)
  install(EXPORT sphIoTargets NAMESPACE sph:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sph)
endif()

install(DIRECTORY include/sph DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT sphTargets NAMESPACE sph:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sph)
configure_package_config_file(cmake/sphConfig.cmake.in
  ${PROJECT_BINARY_DIR}/sphConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sph)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/sphConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/sphConfig.cmake ${PROJECT_BINARY_DIR}/sphConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sph)

# ---- warnings for the project's own programs -------------------------------------------------
add_library(sph_warnings INTERFACE)
target_compile_options(sph_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${SPH_WERROR}>:-Werror>)

# ---- precompiled headers of the project's own targets -----------------------------------------
# Parsing Eigen and the standard library is a third of compiling a program or a test batch. The
# project's own targets (never a user's: sph::sph carries no PCH) include one precompiled header
# of them, built once in sph_pch; sph_use_pch(target) adds it. The compiler checks that the flags
# match and otherwise parses the headers as usual, so a target with other flags still builds.
# A precompiled header hides a standard #include that a header of include/sph forgets; the asan
# preset builds without it (SPH_PCH=OFF), so that such a header fails to compile there.
set(SPH_PCH_HEADERS <Eigen/Core> <algorithm> <array> <chrono> <cmath> <cstdint> <cstdio> <cstdlib>
    <filesystem> <fstream> <functional> <limits> <map> <memory> <numeric> <optional> <sstream>
    <stdexcept> <string> <string_view> <tuple> <type_traits> <utility> <vector>)
if(SPH_PCH)
  file(WRITE ${PROJECT_BINARY_DIR}/sph_pch.cpp "// the translation unit that builds the precompiled header\n")
  add_library(sph_pch STATIC ${PROJECT_BINARY_DIR}/sph_pch.cpp)
  target_link_libraries(sph_pch PRIVATE sph::sph sph_simd sph_warnings)
  target_precompile_headers(sph_pch PRIVATE ${SPH_PCH_HEADERS})
endif()
function(sph_use_pch target)
  if(SPH_PCH)
    target_precompile_headers(${target} REUSE_FROM sph_pch)
    target_link_libraries(${target} PRIVATE sph_simd)  # the header was built with its definitions
  endif()
endfunction()

# ---- sph_simd : run-time choice of the instruction set of the innermost loops -----------------
# The project's own targets link it: the neighbour filter (tree/candidate_filter-inl.hpp) and the
# gravity group sums (gravity/group_sums.hpp) are compiled once per instruction set of the
# architecture and the best one the CPU has runs, so the portable release build is fast on AVX2
# and AVX-512 machines alike. Every translation unit of a program
# must agree on SPH_SIMD_DISPATCH, which is why it travels with this target (PUBLIC).
option(SPH_SIMD_DISPATCH "The project's own programs choose the SIMD of the neighbour filter and gravity sums at run time" ON)
add_library(sph_simd INTERFACE)
if(SPH_TOP_LEVEL AND SPH_SIMD_DISPATCH)
  add_library(sph_simd_targets STATIC src/simd/candidate_filter_targets.cpp src/simd/gravity_targets.cpp)
  target_include_directories(sph_simd_targets PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(sph_simd_targets PUBLIC SPH_SIMD_DISPATCH)
  # The filter's r^2 without fused multiply-adds: the same bits on every instruction set. The
  # gravity sums take them where the set has them (their bits differ between sets anyway).
  set_source_files_properties(src/simd/candidate_filter_targets.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
  target_link_libraries(sph_simd_targets PUBLIC sph::sph PRIVATE sph_warnings)
  target_link_libraries(sph_simd INTERFACE sph_simd_targets)
endif()

# sph_program(name source...) : a program of this project (examples, benches, src tools).
function(sph_program name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE sph::sph sph_simd sph_warnings)
  sph_use_pch(${name})
endfunction()

if(SPH_BUILD_TESTS OR SPH_BUILD_FUZZERS)
  enable_testing()
endif()
if(SPH_TOP_LEVEL AND EXISTS ${PROJECT_SOURCE_DIR}/src/CMakeLists.txt)
  add_subdirectory(src)
endif()
if(SPH_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(SPH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SPH_BUILD_TESTS)
  add_subdirectory(tests)  # tests/ctest_fuzz.cmake adds tests/fuzz
elseif(SPH_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
