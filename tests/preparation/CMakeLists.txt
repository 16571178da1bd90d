# The protocols are slower (seconds each): a separate executable.
granmod_add_test(test_preparation test_prepare.cpp test_progress_file.cpp test_newton_relax.cpp
                 test_preconditioned_fire.cpp)
target_link_libraries(test_preparation PRIVATE granmod_preparation)
