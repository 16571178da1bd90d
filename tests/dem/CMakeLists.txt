granmod_add_test(test_dem test_contact_law.cpp test_collisions.cpp test_conservation.cpp
  test_cell_and_fire.cpp test_determinism.cpp test_run_checks.cpp test_thread_governor.cpp)
target_link_libraries(test_dem PRIVATE granmod_dem)
