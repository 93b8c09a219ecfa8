# The Python module `mien` (pybind11; Debian pybind11-dev, python3-dev, python3-numpy), built
# where pybind11 and Python's headers are found, installed into the prefix's dist-packages, and
# tested with pytest on real data (tests/).
# Debian's python3 (the one its pybind11, numpy and pytest packages belong to), unless one is given.
if(NOT DEFINED PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
endif()
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found: the Python module is not built (apt-get install pybind11-dev)")
  return()
endif()
# NO_EXTRAS: without pybind11's link-time optimisation (a minute more per build, for a thin layer).
pybind11_add_module(mien_python NO_EXTRAS mien_python.cpp)
set_target_properties(mien_python PROPERTIES OUTPUT_NAME mien)
target_link_libraries(mien_python PRIVATE mien::portrait mien::fap mien::asm mien::stylize mien::core)
set(MIEN_PYTHON_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages CACHE PATH
    "where the Python module is installed, relative to the prefix")
install(TARGETS mien_python LIBRARY DESTINATION ${MIEN_PYTHON_DIR})
# The installed module finds the installed libraries (lib/python3/dist-packages -> lib).
file(RELATIVE_PATH module_to_lib "${CMAKE_INSTALL_PREFIX}/${MIEN_PYTHON_DIR}"
     "${CMAKE_INSTALL_FULL_LIBDIR}")
set_target_properties(mien_python PROPERTIES INSTALL_RPATH "$ORIGIN/${module_to_lib}")

if(MIEN_BUILD_TESTS)
  add_test(NAME python.bindings
           COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.bindings PROPERTIES LABELS cli TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:mien_python>;MIEN_SOURCE=${CMAKE_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()
