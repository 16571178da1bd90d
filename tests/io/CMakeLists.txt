granmod_add_test(test_io test_atomic_file.cpp test_native_format.cpp test_lammps_data.cpp
  test_lammps_fixture.cpp test_vtk.cpp test_tables.cpp test_json.cpp test_bad_input.cpp
  test_compensated_centres.cpp test_output_paths.cpp test_lammps_dump_read.cpp)
target_link_libraries(test_io PRIVATE granmod_io)
