# The Python module granmod: the compiled extension _granmod (pybind11, one file per layer
# bound) and the pure-Python package python/granmod/, assembled in BUILD/python/granmod so that
# PYTHONPATH=BUILD/python makes `import granmod` work (README.md, "Python").
set(GRANMOD_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/granmod)

pybind11_add_module(_granmod MODULE NO_EXTRAS
  module.cpp convert.cpp bind_packing.cpp bind_dump.cpp bind_contacts.cpp bind_prepare.cpp bind_moduli.cpp
  bind_theory.cpp bind_analysis.cpp bind_vtk.cpp)
target_link_libraries(_granmod PRIVATE granmod_io granmod_theory granmod_analysis
  granmod_elasticity granmod_preparation granmod_dem granmod_packing)
# pybind11 and the Python headers as system headers: the project's warnings stay on for our code.
target_include_directories(_granmod SYSTEM PRIVATE ${pybind11_INCLUDE_DIRS} ${Python_INCLUDE_DIRS})
set_target_properties(_granmod PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${GRANMOD_PYTHON_PACKAGE_DIR})

# The pure-Python layer, copied next to the extension at build time (edits are picked up).
file(GLOB GRANMOD_PYTHON_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/python/granmod/*.py ${PROJECT_SOURCE_DIR}/python/granmod/*.pyi
  ${PROJECT_SOURCE_DIR}/python/granmod/py.typed)
set(GRANMOD_PYTHON_COPIES "")
foreach(src ${GRANMOD_PYTHON_SOURCES})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${GRANMOD_PYTHON_PACKAGE_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${GRANMOD_PYTHON_PACKAGE_DIR}/${name}
    DEPENDS ${src} COMMENT "python/granmod/${name}")
  list(APPEND GRANMOD_PYTHON_COPIES ${GRANMOD_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(granmod_python ALL DEPENDS _granmod ${GRANMOD_PYTHON_COPIES})
