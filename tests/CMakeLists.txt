# The tests/test_*.cpp files are compiled into a few Catch2 executables (sph_tests, and
# sph_tests_io for the files that need HDF5), each a unity build: the files of one batch are one
# translation unit, so the engine headers are parsed and their common instantiations compiled
# once per batch instead of once per file. Each TEST_CASE is still its own ctest entry, named
# "<file>: <case>" and labelled as its file says. A test file declares its ctest labels in a
# comment line of its own:
#     // ctest-labels: unit physics
# and, if it needs HDF5, the line  // ctest-needs: io
#
# A test file keeps its helpers in a namespace of its own (namespace test_<file> { ... }, or an
# anonymous namespace inside it) and #undefs its macros: in a unity batch, file-scope names,
# using-directives and macros of one file are seen by the files after it.
find_package(Catch2 2 REQUIRED)
include(Catch)

# The tests time nothing: -Og compiles them much faster than -O3 (codegen of the engine
# templates dominates), and faster than -O1, and runs the physics cases fast enough
# (bench/README.md, "Build time, fourteenth session", has both figures). The programs
# (src/apps) and the benches keep the build type's flags.
set(SPH_TEST_OPT_FLAGS "$<$<CONFIG:Release,RelWithDebInfo,MinSizeRel>:-Og>" CACHE STRING
    "Optimisation flags appended for the test executables (empty: the build type's)")

# Catch2's runner does no physics: it is compiled without optimisation, which is faster to build.
add_library(sph_catch_main STATIC catch_main.cpp)
target_link_libraries(sph_catch_main PUBLIC Catch2::Catch2)
target_compile_options(sph_catch_main PRIVATE $<$<CONFIG:Release,RelWithDebInfo,MinSizeRel>:-O0>)
# The scenes several test files run, compiled once (compiled_scenes.hpp says how).
add_library(sph_test_scenes STATIC compiled_scenes.cpp)
target_link_libraries(sph_test_scenes PUBLIC sph::sph sph_simd PRIVATE sph_warnings)
target_compile_options(sph_test_scenes PRIVATE ${SPH_TEST_OPT_FLAGS})
# Larger batches share more of the engine's instantiations between test files: a full build
# compiles the tests in fewer CPU-seconds (bench/README.md, build time), while an edit to one test
# file recompiles its whole batch. Set it to 6 or so when iterating on one test.
set(SPH_TEST_UNITY_BATCH_SIZE 24 CACHE STRING "Test files per unity translation unit (0: all in one)")

file(GLOB SPH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
set(_executables)
set(_files)
foreach(src IN LISTS SPH_TEST_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  file(STRINGS ${src} label_line REGEX "^// ctest-labels:" LIMIT_COUNT 1)
  file(STRINGS ${src} needs_line REGEX "^// ctest-needs:" LIMIT_COUNT 1)
  string(REGEX REPLACE "^// ctest-labels:[ ]*" "" labels "${label_line}")
  string(REGEX REPLACE "^// ctest-needs:[ ]*" "" needs "${needs_line}")
  separate_arguments(labels)
  separate_arguments(needs)
  if(NOT labels)
    message(FATAL_ERROR "${src}: missing '// ctest-labels: ...' line")
  endif()
  if("io" IN_LIST needs AND NOT SPH_WITH_IO)
    continue()
  endif()
  if("io" IN_LIST needs)
    set(base sph_tests_io)
  else()
    set(base sph_tests)
  endif()
  # Catch2 refuses two cases of one name in one executable (ctest tells them apart by the file
  # prefix): a file with a case name that an earlier file of its executable has goes to the next
  # executable of the same kind (sph_tests_2, ...).
  file(STRINGS ${src} case_lines REGEX "TEST_CASE\\(\"")
  set(cases)
  foreach(line IN LISTS case_lines)
    if(line MATCHES "TEST_CASE\\(\"([^\"]*)\"")
      # ctest would split a name with ';' into entries that match no case and pass vacuously.
      string(FIND "${CMAKE_MATCH_1}" ";" semicolon)
      if(NOT semicolon EQUAL -1)
        message(FATAL_ERROR "${src}: the TEST_CASE name '${CMAKE_MATCH_1}' contains ';', which ctest splits")
      endif()
      list(APPEND cases "${CMAKE_MATCH_1}")
    endif()
  endforeach()
  set(exe ${base})
  set(k 1)
  while(TRUE)
    set(clash OFF)
    foreach(c IN LISTS cases)
      if(c IN_LIST _cases_${exe})
        set(clash ON)
        break()
      endif()
    endforeach()
    if(NOT clash)
      break()
    endif()
    math(EXPR k "${k} + 1")
    set(exe ${base}_${k})
  endwhile()
  if(NOT exe IN_LIST _executables)
    list(APPEND _executables ${exe})
    set(_io_${exe} OFF)
  endif()
  if("io" IN_LIST needs)
    set(_io_${exe} ON)
  endif()
  list(APPEND _cases_${exe} ${cases})
  list(APPEND _sources_${exe} ${src})
  list(APPEND _files ${name})
  set(_exe_${name} ${exe})
  set(_labels_${name} "${labels}")
endforeach()

foreach(exe IN LISTS _executables)
  add_executable(${exe} ${_sources_${exe}})
  target_link_libraries(${exe} PRIVATE sph_catch_main sph::sph sph_simd sph_problems sph_engine sph_params sph_test_scenes
                                       sph_warnings)
  target_compile_options(${exe} PRIVATE -include ${CMAKE_CURRENT_SOURCE_DIR}/compiled_scenes.hpp)
  target_compile_definitions(${exe} PRIVATE
    SPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SPH_BINARY_DIR="${PROJECT_BINARY_DIR}")
  target_compile_options(${exe} PRIVATE ${SPH_TEST_OPT_FLAGS})
  set_target_properties(${exe} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${SPH_TEST_UNITY_BATCH_SIZE})
  # No precompiled header for the tests. With sph_pch (built with the build type's -O3) a test
  # batch compiled as slowly as at -O3: GCC appears to take the optimisation level from the
  # header, not from SPH_TEST_OPT_FLAGS. A header of their own saves about what it costs to
  # build, their time being code generation (bench/README.md, build time).
  if(_io_${exe})
    target_link_libraries(${exe} PRIVATE sph::io)
  endif()
endforeach()

# One discovery per file: with -# (--filenames-as-tags) Catch tags every case [#<file>], so
# "-# [#test_sfc]" lists the cases of test_sfc.cpp alone, which get the file's prefix and labels.
foreach(name IN LISTS _files)
  set(exe ${_exe_${name}})
  catch_discover_tests(${exe}
    TEST_SPEC "-#" "[#${name}]"
    TEST_PREFIX "${name}: "
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    TEST_LIST ${name}_TESTS)
  # Catch's PROPERTIES option flattens a list of labels, so the labels are set by a second
  # include file that runs after discovery, on the list of tests it found.
  set(label_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
  file(WRITE ${label_file}
    "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${_labels_${name}}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${label_file})
endforeach()

# Extra ctest entries that are not Catch2 cases live in tests/*.cmake (consumer project, interop ...).
file(GLOB SPH_TEST_SCRIPTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ctest_*.cmake)
foreach(script IN LISTS SPH_TEST_SCRIPTS)
  include(${script})
endforeach()
