add_library(granmod_theory STATIC subassembly.cpp predictions.cpp)
target_link_libraries(granmod_theory PUBLIC granmod_elasticity Eigen3::Eigen OpenMP::OpenMP_CXX)
