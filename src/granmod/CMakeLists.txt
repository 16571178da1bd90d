# One static library per layer; each links only the layers above it in DESIGN.md section 1.
# granmod/version.hpp carries the version and the git revision, refreshed at every build.
add_custom_target(granmod_version_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/core/version.hpp.in
          -DOUTPUT=${PROJECT_BINARY_DIR}/generated/granmod/version.hpp
          -DPROJECT_VERSION=${PROJECT_VERSION}
          -P ${PROJECT_SOURCE_DIR}/cmake/GranmodVersion.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/granmod/version.hpp
  COMMENT "granmod version header")

foreach(layer core packing dem elasticity preparation theory analysis io study)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
