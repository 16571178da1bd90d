add_library(granmod_dem STATIC
  state.cpp neighbour_list.cpp forces.cpp integrator.cpp fire.cpp equilibrium.cpp checkpoint.cpp run.cpp
  thread_governor.cpp)
target_link_libraries(granmod_dem PUBLIC granmod_packing OpenMP::OpenMP_CXX)
# The pair loop vectorises only when sqrt need not set errno (its argument, a squared length,
# is never negative) and, without AVX-512's masks, only when arithmetic under a condition may be
# formed in every lane (no trapping math: granmod never unmasks floating-point exceptions).
# IEEE results and NaN checks are unaffected by either.
set_source_files_properties(forces.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
