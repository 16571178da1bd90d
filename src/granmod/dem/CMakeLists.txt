add_library(granmod_dem STATIC
  state.cpp neighbour_list.cpp forces.cpp integrator.cpp fire.cpp equilibrium.cpp checkpoint.cpp run.cpp)
target_link_libraries(granmod_dem PUBLIC granmod_packing OpenMP::OpenMP_CXX)
