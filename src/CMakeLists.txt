# What is compiled: the problem set-ups the programs share (src/problems, private headers), the
# engine instances of the programs' scenes (src/engine: library sph_engine), and the programs
# themselves (src/apps).
add_library(sph_problems INTERFACE)
target_include_directories(sph_problems INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sph_problems INTERFACE sph::sph sph_simd)

# One library per dimension (four kernels each) and one of the 3-D scenes with self-gravity, so
# that a program builds only the scenes it runs (sod_shock_tube: 1-D and 3-D) and two cores build
# them in parallel. sph_engine is all of them.
foreach(part IN ITEMS 1d 2d 3d 3d_gravity)
  add_library(sph_engine_${part} STATIC engine/program_scenes_${part}.cpp)
  target_include_directories(sph_engine_${part} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(sph_engine_${part} PUBLIC sph::sph sph_simd PRIVATE sph_warnings)
  sph_use_pch(sph_engine_${part})
endforeach()
add_library(sph_engine INTERFACE)
target_link_libraries(sph_engine INTERFACE sph_engine_1d sph_engine_2d sph_engine_3d sph_engine_3d_gravity)
# The snapshot I/O of the same stores and the run loop of the same scenes (engine/program_io.hpp),
# one library per part as well.
if(SPH_WITH_IO)
  foreach(part IN ITEMS 1d 2d 3d 3d_gravity)
    add_library(sph_engine_io_${part} STATIC engine/program_io_${part}.cpp)
    target_include_directories(sph_engine_io_${part} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(sph_engine_io_${part} PUBLIC sph_engine_${part} sph::sph sph::io sph_simd PRIVATE sph_warnings)
    sph_use_pch(sph_engine_io_${part})
    target_link_libraries(sph_engine INTERFACE sph_engine_io_${part})
  endforeach()
endif()

# The parameter files of the `sph` program (src/params, SWIFT's layout) on yaml-cpp.
find_package(yaml-cpp REQUIRED)
add_library(sph_params STATIC params/parameter_file.cpp params/run_config.cpp)
target_include_directories(sph_params PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sph_params PUBLIC sph::sph sph_simd PRIVATE yaml-cpp sph_warnings)
sph_use_pch(sph_params)

add_subdirectory(apps)
