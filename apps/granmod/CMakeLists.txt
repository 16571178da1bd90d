# The granmod CLI: main.cpp plus one file per subcommand (cmd_<name>.cpp).
if(TARGET granmod_io)
  file(GLOB GRANMOD_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_executable(granmod ${GRANMOD_APP_SOURCES})
  target_link_libraries(granmod PRIVATE CLI11::CLI11)
  foreach(lib granmod_study granmod_io granmod_analysis granmod_theory granmod_preparation
      granmod_elasticity
      granmod_dem granmod_packing)
    if(TARGET ${lib})
      target_link_libraries(granmod PRIVATE ${lib})
    endif()
  endforeach()
endif()
