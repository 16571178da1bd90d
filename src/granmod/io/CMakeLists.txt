add_library(granmod_io STATIC
  atomic_file.cpp output_paths.cpp text_reader.cpp coordinate_text.cpp lammps_frame.cpp lammps_data_read.cpp lammps_data_write.cpp
  native_format.cpp packing_file.cpp column.cpp vtk.cpp time_series.cpp csv.cpp lammps_dump.cpp lammps_dump_read.cpp
  json_output.cpp info_json.cpp results_json.cpp moduli_json.cpp prepare_json.cpp)
target_link_libraries(granmod_io PUBLIC granmod_packing nlohmann_json::nlohmann_json fmt::fmt)
# Result JSON of the moduli and theories (io sits above analysis and elasticity).
target_link_libraries(granmod_io PUBLIC granmod_analysis granmod_elasticity granmod_preparation granmod_dem)
