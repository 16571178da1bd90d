add_library(granmod_core STATIC cell.cpp random.cpp)
target_include_directories(granmod_core PUBLIC ${PROJECT_SOURCE_DIR}/src
  ${PROJECT_BINARY_DIR}/generated)
target_include_directories(granmod_core SYSTEM PUBLIC ${RANDOM123_INCLUDE_DIR})
target_link_libraries(granmod_core PUBLIC granmod_options fmt::fmt)
add_dependencies(granmod_core granmod_version_header)
