granmod_add_test(test_elasticity test_contact_law.cpp test_linear_response.cpp test_floppy.cpp
  test_prestress.cpp test_dem_moduli.cpp)
target_link_libraries(test_elasticity PRIVATE granmod_elasticity)
if(TARGET granmod)
  add_test(NAME elasticity.cli_moduli
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_moduli.py $<TARGET_FILE:granmod>)
  set_tests_properties(elasticity.cli_moduli PROPERTIES LABELS cli TIMEOUT 120)
endif()
