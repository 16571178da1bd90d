granmod_add_test(test_elasticity test_contact_law.cpp test_linear_response.cpp test_mechanisms.cpp
  test_prestress.cpp test_dem_moduli.cpp test_solver_options.cpp)
target_link_libraries(test_elasticity PRIVATE granmod_elasticity)
if(TARGET granmod)
  add_test(NAME elasticity.cli_moduli
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_moduli.py $<TARGET_FILE:granmod>)
  set_tests_properties(elasticity.cli_moduli PROPERTIES LABELS cli TIMEOUT 120)
endif()
# The real peer: granmod --prestress against LAMMPS's own measurement on a LAMMPS-jammed packing
# (tests/data/lammps/jammed, docs/theory.md "Checked against LAMMPS"); the second test re-runs
# LAMMPS on the committed state (skipped when /usr/bin/lmp is absent).
set(GRANMOD_LAMMPS_JAMMED ${CMAKE_CURRENT_SOURCE_DIR}/../data/lammps/jammed)
if(TARGET granmod)
  add_test(NAME elasticity.lammps_peer
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_lammps_peer.py
      $<TARGET_FILE:granmod> ${GRANMOD_LAMMPS_JAMMED})
  set_tests_properties(elasticity.lammps_peer PROPERTIES LABELS cli TIMEOUT 120)
endif()
add_test(NAME elasticity.lammps_rerun
  COMMAND /usr/bin/python3 ${GRANMOD_LAMMPS_JAMMED}/make_fixture.py --check 1e-6)
set_tests_properties(elasticity.lammps_rerun PROPERTIES LABELS lammps SKIP_RETURN_CODE 77
  TIMEOUT 180)
# Packings through the real LAMMPS: round trips keep every contact, a LAMMPS-jammed frictional
# packing and a honeycomb lattice (gear mode) have moduli (skipped when /usr/bin/lmp is absent).
if(TARGET granmod)
  add_test(NAME elasticity.lammps_round_trip
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_lammps_round_trip.py
      $<TARGET_FILE:granmod>)
  set_tests_properties(elasticity.lammps_round_trip PROPERTIES LABELS lammps
    SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
