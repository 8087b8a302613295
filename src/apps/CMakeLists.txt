# Every *.cpp here is one program of the same name, linked with sph::sph and the problem set-ups
# (and sph::io, the command line or the parameter files when the source contains the line
#  // needs: io cli params).
# The same line names the compiled engine scenes (src/engine) a program runs: scenes-1d scenes-2d
# scenes-3d scenes-3d-gravity (with io, also their compiled snapshot I/O: engine/program_io.hpp).
# A program builds only the scenes it names, so that `scripts/bootstrap.sh run` compiles no more
# than the default Sod run needs.
# The programs land in <build>/bin.

# The command line of the programs and benches (common/command_line.hpp): CLI11 compiled once.
find_package(CLI11 REQUIRED)
add_library(sph_command_line STATIC common/command_line.cpp)
target_include_directories(sph_command_line PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sph_command_line PRIVATE CLI11::CLI11 sph_warnings)
# Parsing a command line needs no optimisation: -O1 builds it in two thirds of the time.
target_compile_options(sph_command_line PRIVATE $<$<CONFIG:Release>:-O1>)
target_compile_features(sph_command_line PUBLIC cxx_std_17)  # clang defaults to C++14

file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS _sources)
  get_filename_component(name ${src} NAME_WE)
  file(STRINGS ${src} needs_line REGEX "^// needs:" LIMIT_COUNT 1)
  string(REGEX REPLACE "^// needs:[ ]*" "" needs "${needs_line}")
  separate_arguments(needs)
  if("io" IN_LIST needs AND NOT SPH_WITH_IO)
    continue()
  endif()
  # The program sph.cpp is the target sph_program (the library is the target sph), built as bin/sph.
  set(target ${name})
  if(name STREQUAL "sph")
    set(target sph_program)
  endif()
  sph_program(${target} ${src})
  set(engine_parts)
  foreach(part IN ITEMS 1d 2d 3d 3d-gravity)
    if("scenes-${part}" IN_LIST needs)
      string(REPLACE "-" "_" lib "${part}")
      list(APPEND engine_parts sph_engine_${lib})
      if("io" IN_LIST needs)
        list(APPEND engine_parts sph_engine_io_${lib})
      endif()
    endif()
  endforeach()
  target_link_libraries(${target} PRIVATE sph_problems ${engine_parts})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${name} RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  if("io" IN_LIST needs)
    target_link_libraries(${target} PRIVATE sph::io)
  endif()
  if("cli" IN_LIST needs)
    target_link_libraries(${target} PRIVATE sph_command_line)
  endif()
  if("params" IN_LIST needs)
    target_link_libraries(${target} PRIVATE sph_params)
  endif()
endforeach()
