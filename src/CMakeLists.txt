# What is compiled: the problem set-ups the programs share (src/problems, private headers), the
# engine instances of the programs' scenes, and the programs themselves (src/apps).
add_library(sph_problems INTERFACE)
target_include_directories(sph_problems INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sph_problems INTERFACE sph::sph)

add_subdirectory(apps)
