# Tutorial programs: each examples/*.cpp is one short program of the same name, read top to
# bottom (make particles, set parameters, run, compare with the exact answer, print).
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS _sources)
  get_filename_component(name ${src} NAME_WE)
  sph_program(${name} ${src})
  if(TARGET sph_engine)
    target_link_libraries(${name} PRIVATE sph_engine)
  endif()
  if(SPH_WITH_IO)
    target_link_libraries(${name} PRIVATE sph::io)
  endif()
endforeach()
