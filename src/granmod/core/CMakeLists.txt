add_library(granmod_core STATIC cell.cpp random.cpp)
# Build and install trees: the headers under src/ (install: include/) and the generated
# version.hpp. The project's flags (granmod_options) stay inside the build; an installed
# library carries only C++20 and its dependencies (cmake/granmodConfig.cmake.in).
target_include_directories(granmod_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated> $<INSTALL_INTERFACE:include>)
target_include_directories(granmod_core SYSTEM PUBLIC $<BUILD_INTERFACE:${RANDOM123_INCLUDE_DIR}>)
target_compile_features(granmod_core PUBLIC cxx_std_20)
target_link_libraries(granmod_core PUBLIC $<BUILD_INTERFACE:granmod_options> fmt::fmt)
add_dependencies(granmod_core granmod_version_header)
