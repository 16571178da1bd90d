# Find CHOLMOD from SuiteSparse (Debian's libsuitesparse-dev ships no CMake config).
# Defines CHOLMOD::CHOLMOD.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
find_library(AMD_LIBRARY amd)
find_library(COLAMD_LIBRARY colamd)
find_library(CAMD_LIBRARY camd)
find_library(CCOLAMD_LIBRARY ccolamd)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig)
find_package(BLAS)
find_package(LAPACK)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(CHOLMOD REQUIRED_VARS CHOLMOD_LIBRARY CHOLMOD_INCLUDE_DIR
  AMD_LIBRARY COLAMD_LIBRARY SUITESPARSECONFIG_LIBRARY)
if(CHOLMOD_FOUND AND NOT TARGET CHOLMOD::CHOLMOD)
  add_library(CHOLMOD::CHOLMOD UNKNOWN IMPORTED)
  set(_deps ${AMD_LIBRARY} ${COLAMD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})
  foreach(_lib ${CAMD_LIBRARY} ${CCOLAMD_LIBRARY})
    if(_lib)
      list(APPEND _deps ${_lib})
    endif()
  endforeach()
  if(LAPACK_FOUND)
    list(APPEND _deps ${LAPACK_LIBRARIES})
  endif()
  if(BLAS_FOUND)
    list(APPEND _deps ${BLAS_LIBRARIES})
  endif()
  set_target_properties(CHOLMOD::CHOLMOD PROPERTIES
    IMPORTED_LOCATION "${CHOLMOD_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${_deps}")
endif()
mark_as_advanced(CHOLMOD_INCLUDE_DIR CHOLMOD_LIBRARY AMD_LIBRARY COLAMD_LIBRARY CAMD_LIBRARY
  CCOLAMD_LIBRARY SUITESPARSECONFIG_LIBRARY)
