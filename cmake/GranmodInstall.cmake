# cmake --install (docs/install.md): the CLI, the layer libraries with their headers and a CMake
# package (find_package(granmod) gives granmod::granmod and granmod::granmod_<layer>), the
# Python module, the study's figure and report scripts, the configurations, the docs, a man
# page and the bash completion.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(GRANMOD_LAYERS granmod_core granmod_packing granmod_dem granmod_elasticity
  granmod_preparation granmod_theory granmod_analysis granmod_io granmod_study)
# Everything in one target for users of the installed package: granmod::granmod.
add_library(granmod_library INTERFACE)
target_link_libraries(granmod_library INTERFACE ${GRANMOD_LAYERS})
set_target_properties(granmod_library PROPERTIES EXPORT_NAME granmod)

install(TARGETS ${GRANMOD_LAYERS} granmod_library EXPORT granmodTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/granmod/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/granmod
  FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/generated/granmod/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/granmod)
set(GRANMOD_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/granmod)
install(EXPORT granmodTargets NAMESPACE granmod:: DESTINATION ${GRANMOD_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/granmodConfig.cmake.in
  ${PROJECT_BINARY_DIR}/granmodConfig.cmake INSTALL_DESTINATION ${GRANMOD_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/granmodConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/granmodConfig.cmake
  ${PROJECT_BINARY_DIR}/granmodConfigVersion.cmake ${PROJECT_SOURCE_DIR}/cmake/FindCHOLMOD.cmake
  DESTINATION ${GRANMOD_CMAKE_DIR})

install(TARGETS granmod RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The study's Python stage (figures, claims, report), found by an installed granmod next to
# itself (study::scripts_dir), and the shipped configurations.
set(GRANMOD_DATA_DIR ${CMAKE_INSTALL_DATADIR}/granmod)
install(FILES ${PROJECT_SOURCE_DIR}/python/report.py ${PROJECT_SOURCE_DIR}/python/make_figures.py
  ${PROJECT_SOURCE_DIR}/python/claims.py DESTINATION ${GRANMOD_DATA_DIR}/python)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/python/granmod_study DESTINATION ${GRANMOD_DATA_DIR}/python
  PATTERN __pycache__ EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs/ DESTINATION ${GRANMOD_DATA_DIR}/configs)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${PROJECT_SOURCE_DIR}/scripts/granmod-completion.bash
  DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME granmod)

# The man page, from the CLI's own --help (help2man), when help2man is there.
find_program(HELP2MAN help2man)
if(HELP2MAN)
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/granmod.1
    COMMAND ${HELP2MAN} --no-info --no-discard-stderr
      --name "micromechanics and elastic moduli of 2D granular assemblies of disks"
      --output ${PROJECT_BINARY_DIR}/granmod.1 $<TARGET_FILE:granmod>
    DEPENDS granmod COMMENT "man page granmod.1")
  add_custom_target(granmod_man ALL DEPENDS ${PROJECT_BINARY_DIR}/granmod.1)
  install(FILES ${PROJECT_BINARY_DIR}/granmod.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()

# The Python module into the prefix's site directory (Debian: lib/python3.X/dist-packages, on
# /usr/bin/python3's path for the prefix /usr/local).
if(GRANMOD_BUILD_PYTHON)
  set(GRANMOD_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the Python package granmod (relative to the prefix)")
  install(TARGETS _granmod LIBRARY DESTINATION ${GRANMOD_PYTHON_INSTALL_DIR}/granmod)
  file(GLOB GRANMOD_PYTHON_FILES ${PROJECT_SOURCE_DIR}/python/granmod/*.py
    ${PROJECT_SOURCE_DIR}/python/granmod/*.pyi ${PROJECT_SOURCE_DIR}/python/granmod/py.typed)
  install(FILES ${GRANMOD_PYTHON_FILES} DESTINATION ${GRANMOD_PYTHON_INSTALL_DIR}/granmod)
endif()
