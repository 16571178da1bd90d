granmod_add_test(test_study_config test_study_config.cpp)
target_link_libraries(test_study_config PRIVATE granmod_study)
if(TARGET granmod)
  add_test(NAME study_end_to_end
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_study_end_to_end.py
            $<TARGET_FILE:granmod>)
  set_tests_properties(study_end_to_end PROPERTIES LABELS "study" TIMEOUT 900)
endif()
target_compile_definitions(test_study_config PRIVATE GRANMOD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
granmod_add_test(test_study_stop test_study_stop.cpp)
target_link_libraries(test_study_stop PRIVATE granmod_study)
granmod_add_test(test_study_mechanisms test_study_mechanisms.cpp)
target_link_libraries(test_study_mechanisms PRIVATE granmod_study)
