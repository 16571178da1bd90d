# libFuzzer harnesses, one per parser (GRANMOD_FUZZ=ON, the `fuzz` preset; scripts/run-fuzz.sh
# runs them on the seed corpora in corpus/<parser>/).
add_custom_target(granmod_fuzzers)

function(granmod_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  add_dependencies(granmod_fuzzers ${name})
endfunction()

granmod_add_fuzzer(fuzz_lammps_data SOURCES fuzz_lammps_data.cpp LIBS granmod_io)
granmod_add_fuzzer(fuzz_native_packing SOURCES fuzz_native_packing.cpp LIBS granmod_io)
granmod_add_fuzzer(fuzz_lammps_dump SOURCES fuzz_lammps_dump.cpp LIBS granmod_io)
granmod_add_fuzzer(fuzz_checkpoint SOURCES fuzz_checkpoint.cpp LIBS granmod_dem)
granmod_add_fuzzer(fuzz_progress_file SOURCES fuzz_progress_file.cpp LIBS granmod_preparation)
granmod_add_fuzzer(fuzz_study_config SOURCES fuzz_study_config.cpp LIBS granmod_study)
# `granmod run --config`: the settings parser lives in the CLI (apps/granmod/cmd_run.cpp), which
# the harness compiles with the CLI's common helpers.
granmod_add_fuzzer(fuzz_run_config
  SOURCES fuzz_run_config.cpp ${PROJECT_SOURCE_DIR}/apps/granmod/cli_common.cpp
  LIBS CLI11::CLI11 granmod_study granmod_io granmod_preparation granmod_dem
    tomlplusplus::tomlplusplus)
target_include_directories(fuzz_run_config PRIVATE ${PROJECT_SOURCE_DIR}/apps/granmod)

# The binary seeds of the checkpoint and progress harnesses (record bodies, see record_body.hpp).
add_executable(fuzz_write_seeds write_seeds.cpp)
target_link_libraries(fuzz_write_seeds PRIVATE granmod_preparation granmod_packing)
add_dependencies(granmod_fuzzers fuzz_write_seeds)
