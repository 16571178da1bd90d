add_library(granmod_elasticity STATIC stiffness.cpp solver.cpp floppy.cpp linear_response.cpp)
target_link_libraries(granmod_elasticity PUBLIC granmod_packing Eigen3::Eigen CHOLMOD::CHOLMOD)
