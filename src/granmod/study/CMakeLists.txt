add_library(granmod_study STATIC study_config.cpp table.cpp packing_stage.cpp moduli_stage.cpp
  run_study.cpp)
target_link_libraries(granmod_study PUBLIC granmod_io granmod_theory granmod_preparation granmod_dem
  granmod_analysis granmod_elasticity tomlplusplus::tomlplusplus)
target_compile_definitions(granmod_study PRIVATE
  GRANMOD_PYTHON_DIR="${PROJECT_SOURCE_DIR}/python")
