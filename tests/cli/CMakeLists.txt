# End-to-end tests of the granmod binary (Python 3 standard library + numpy).
if(TARGET granmod)
  add_test(NAME cli.end_to_end
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py $<TARGET_FILE:granmod>
      ${PROJECT_SOURCE_DIR}/tests/data)
  add_test(NAME cli.vtk_parsed
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_vtk.py $<TARGET_FILE:granmod>)
  add_test(NAME cli.output_safety
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_output_safety.py $<TARGET_FILE:granmod>)
  add_test(NAME cli.bad_input
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_bad_input_cli.py
      $<TARGET_FILE:granmod> ${PROJECT_SOURCE_DIR}/tests/data)
  # Dumps written by the real LAMMPS (skipped when /usr/bin/lmp is absent) and by `run`.
  add_test(NAME cli.lammps_dump
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_lammps_dump.py $<TARGET_FILE:granmod>
      ${PROJECT_SOURCE_DIR}/tests/data)
  set_tests_properties(cli.lammps_dump PROPERTIES LABELS "cli;lammps" SKIP_RETURN_CODE 77
    TIMEOUT 300)
  set_tests_properties(cli.end_to_end cli.vtk_parsed cli.output_safety cli.bad_input
    PROPERTIES LABELS cli
    TIMEOUT 120)
endif()
