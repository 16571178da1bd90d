# The study's Python part (python/: figures, claims checker, report), stdlib unittest with
# Debian's python3-numpy and python3-matplotlib, always through /usr/bin/python3.
add_test(NAME python_study
         COMMAND /usr/bin/python3 -m unittest discover -s ${PROJECT_SOURCE_DIR}/python/tests -v)
set_tests_properties(python_study PROPERTIES LABELS python TIMEOUT 300
                     ENVIRONMENT "MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
