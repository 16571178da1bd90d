# One static library per layer; each links only the layers above it in DESIGN.md section 1.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  OUTPUT_VARIABLE GRANMOD_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT GRANMOD_GIT_REVISION)
  set(GRANMOD_GIT_REVISION "unknown")
endif()
configure_file(core/version.hpp.in ${PROJECT_BINARY_DIR}/generated/granmod/version.hpp @ONLY)

foreach(layer core packing dem elasticity theory analysis io study)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
