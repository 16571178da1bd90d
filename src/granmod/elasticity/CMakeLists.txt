add_library(granmod_elasticity STATIC stiffness.cpp solver.cpp ordering.cpp floppy.cpp
  linear_response.cpp dem_moduli.cpp)
target_link_libraries(granmod_elasticity PUBLIC granmod_packing granmod_dem Eigen3::Eigen
  CHOLMOD::CHOLMOD)
