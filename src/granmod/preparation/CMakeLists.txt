add_library(granmod_preparation STATIC prepare.cpp progress_file.cpp newton_relax.cpp
                                          preconditioned_fire.cpp)
target_link_libraries(granmod_preparation PUBLIC granmod_dem granmod_elasticity)
