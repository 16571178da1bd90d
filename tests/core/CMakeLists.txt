granmod_add_test(test_core test_vec_mat.cpp test_cell.cpp test_random.cpp test_compensated.cpp)
target_link_libraries(test_core PRIVATE granmod_core)
