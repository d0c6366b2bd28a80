# The Python module's tests (pytest from Debian) and its example, run with the module from this
# build tree. Registered only when the module is built (python/CMakeLists.txt).
if(TARGET frond_python)
  add_test(NAME python.pytest
           COMMAND ${FROND_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_LIST_DIR})
  add_test(NAME python.example_figure13_period
           COMMAND ${FROND_PYTHON} ${PROJECT_SOURCE_DIR}/examples/python/figure13_period.py)
  add_test(NAME python.installed_module_runs
           COMMAND ${CMAKE_CURRENT_LIST_DIR}/installed.sh ${PROJECT_BINARY_DIR} ${FROND_PYTHON}
                   ${PROJECT_SOURCE_DIR}/examples/python/figure13_period.py)
  set_tests_properties(python.installed_module_runs PROPERTIES LABELS python)
  set_tests_properties(python.pytest python.example_figure13_period PROPERTIES LABELS python
      ENVIRONMENT "PYTHONPATH=${FROND_PYTHON_MODULE_DIR};FROND_BIN=$<TARGET_FILE:frond>;FROND_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
