# The study's Python part (python/: figures, claims checker, report), stdlib unittest with
# Debian's python3-numpy and python3-matplotlib, always through /usr/bin/python3.
add_test(NAME python_study
         COMMAND /usr/bin/python3 -m unittest discover -s ${PROJECT_SOURCE_DIR}/python/tests -v)
set_tests_properties(python_study PROPERTIES LABELS python TIMEOUT 300
                     ENVIRONMENT "MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")

# The Python API (module granmod, python/bindings + python/granmod): pytest (Debian
# python3-pytest) on the package assembled in BUILD/python, next to the CLI of the same build.
if(TARGET _granmod AND TARGET granmod)
  set(GRANMOD_PYTEST_ENV
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;GRANMOD_EXE=$<TARGET_FILE:granmod>;MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1;OMP_WAIT_POLICY=passive")
  add_test(NAME python.api
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                   --ignore=${CMAKE_CURRENT_SOURCE_DIR}/test_example.py ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME python.example
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_example.py)
  set_tests_properties(python.api python.example PROPERTIES LABELS python TIMEOUT 600
                       ENVIRONMENT "${GRANMOD_PYTEST_ENV}")
endif()
