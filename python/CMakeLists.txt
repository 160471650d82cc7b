# The Python module `eva` (pybind11, Debian's pybind11-dev and python3-dev):
# build/python/eva*.so, importable with PYTHONPATH=build/python, installed
# by `cmake --install` into Python's site-packages.
# Debian's interpreter (python3-numpy is installed for it), not one a user put first on PATH.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(eva_python eva_module.cc use_case_bindings.cc numpy_arrays.cc)
set_target_properties(eva_python PROPERTIES OUTPUT_NAME eva LIBRARY_OUTPUT_DIRECTORY
                                            ${CMAKE_BINARY_DIR}/python)
target_compile_options(eva_python PRIVATE ${EVA_WARNINGS})
target_link_libraries(eva_python PRIVATE eva)
# The static layers go into a shared module.
foreach(layer ${EVA_LAYERS})
  set_target_properties(eva_${layer} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endforeach()
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
  OUTPUT_VARIABLE EVA_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
install(TARGETS eva_python LIBRARY DESTINATION ${EVA_PYTHON_SITE})

if(EVA_BUILD_TESTS)
  add_test(NAME python_test COMMAND ${Python3_EXECUTABLE} -m unittest -v eva_test
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_test PROPERTIES LABELS python TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;EVA_BINARY=$<TARGET_FILE:eva_cli>;EVA_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  # The README's examples, as written (its shell and Python blocks, and the
  # demo). Serial: the demo runs scripts/build.sh on this build folder.
  add_test(NAME readme_examples
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/readme_examples_test.py)
  set_tests_properties(readme_examples PROPERTIES LABELS slow TIMEOUT 900 RUN_SERIAL ON
    ENVIRONMENT "EVA_BINARY=$<TARGET_FILE:eva_cli>;EVA_SOURCE_DIR=${PROJECT_SOURCE_DIR};EVA_BUILD_DIR=${CMAKE_BINARY_DIR}")
endif()
