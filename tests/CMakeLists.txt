# Every tests/test_*.cpp is one Catch2 executable; each TEST_CASE becomes its own ctest entry.
# A test file declares its ctest labels in a comment line of its own:
#     // ctest-labels: unit physics
# and, if it needs HDF5, the line  // ctest-needs: io
find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(sph_catch_main STATIC catch_main.cpp)
target_link_libraries(sph_catch_main PUBLIC Catch2::Catch2)

file(GLOB SPH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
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
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sph_catch_main sph::sph sph_problems sph_engine sph_warnings)
  target_compile_definitions(${name} PRIVATE
    SPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SPH_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if("io" IN_LIST needs)
    target_link_libraries(${name} PRIVATE sph::io)
  endif()
  # Catch's PROPERTIES option flattens a list of labels, so the labels are set by a second
  # include file that runs after discovery, on the list of tests it found.
  catch_discover_tests(${name}
    TEST_PREFIX "${name}: "
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    TEST_LIST ${name}_TESTS)
  set(label_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
  file(WRITE ${label_file}
    "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${labels}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${label_file})
endforeach()

# Extra ctest entries that are not Catch2 cases live in tests/*.cmake (consumer project, interop ...).
file(GLOB SPH_TEST_SCRIPTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ctest_*.cmake)
foreach(script IN LISTS SPH_TEST_SCRIPTS)
  include(${script})
endforeach()
