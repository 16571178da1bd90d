granmod_add_test(test_dem test_contact_law.cpp test_collisions.cpp test_conservation.cpp
  test_cell_and_fire.cpp test_determinism.cpp)
target_link_libraries(test_dem PRIVATE granmod_dem)
# The protocols are slower (seconds each): a separate executable.
granmod_add_test(test_dem_prepare test_prepare.cpp)
target_link_libraries(test_dem_prepare PRIVATE granmod_dem)
