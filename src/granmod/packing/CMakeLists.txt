add_library(granmod_packing STATIC
  particles.cpp size_distribution.cpp random_gas.cpp cell_list.cpp contact_network.cpp
  adjacency.cpp lattice.cpp rattlers.cpp stress.cpp geometry_stats.cpp)
target_link_libraries(granmod_packing PUBLIC granmod_core)
