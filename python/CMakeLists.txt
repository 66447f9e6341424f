# The Python package `ftforce`: pybind11 bindings over the C++ core (no algorithm of its own),
# plus the pure-Python plotting helpers. Built into ${PROJECT_BINARY_DIR}/python/ftforce so
# `PYTHONPATH=build/python python3 -c 'import ftforce'` works from the build tree.
#
# The interpreter: Debian's /usr/bin/python3 (where pybind11-dev, numpy and matplotlib are
# installed as Debian packages) unless the caller passes -DPython3_EXECUTABLE=... A pyenv or
# venv python earlier on PATH would otherwise win and lack those packages.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the bindings are built for")
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
# pybind11's config sees Python3_FOUND and uses that interpreter (pybind11NewTools).
find_package(pybind11 2.6 CONFIG REQUIRED)
# The Python minor version the extension is built for, and the next one: the Debian
# package's Depends (cmake/ftforcePackage.cmake).
set(FTFORCE_PYTHON_ABI ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR} PARENT_SCOPE)
math(EXPR next_minor "${Python3_VERSION_MINOR} + 1")
set(FTFORCE_PYTHON_ABI_NEXT ${Python3_VERSION_MAJOR}.${next_minor} PARENT_SCOPE)

set(FTFORCE_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/ftforce)
set(FTFORCE_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where `cmake --install` puts the ftforce Python package, relative to the prefix (Debian's python3 path)")

# NO_EXTRAS: no link-time optimisation (it costs minutes of link on a small machine and the
# binding layer is not on any hot path: the solve itself is in the static library, linked
# with the simulation's, ftforce_sim).
pybind11_add_module(ftforce_python MODULE NO_EXTRAS bindings.cpp)
set_target_properties(ftforce_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${FTFORCE_PYTHON_DIR})
target_link_libraries(ftforce_python PRIVATE ftforce ftforce_sim)
target_compile_options(ftforce_python PRIVATE ${FTFORCE_WARNINGS})

# The pure-Python files, copied into the build tree (re-copied when they change).
set(FTFORCE_PYTHON_FILES __init__.py plot.py distributed.py _core.pyi __init__.pyi plot.pyi distributed.pyi py.typed)
foreach(file IN LISTS FTFORCE_PYTHON_FILES)
  configure_file(ftforce/${file} ${FTFORCE_PYTHON_DIR}/${file} COPYONLY)
endforeach()

install(TARGETS ftforce_python LIBRARY DESTINATION ${FTFORCE_PYTHON_INSTALL_DIR}/ftforce COMPONENT python)
list(TRANSFORM FTFORCE_PYTHON_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ftforce/)
install(FILES ${FTFORCE_PYTHON_FILES} DESTINATION ${FTFORCE_PYTHON_INSTALL_DIR}/ftforce COMPONENT python)

# The pytest suite (tests/python), run by ctest beside the C++ one. It writes only to pytest's
# tmp_path: no cache provider, no bytecode, the hypothesis database off (conftest.py), and
# matplotlib's font cache in the build folder, not the user's home.
# TIMEOUT 900 as the C++ tests: with the figure tests it takes 220 s alone on a loaded machine,
# and more beside ctest -j2 (it timed out at 300 s there).
if(FTFORCE_BUILD_TESTS)
  add_test(NAME python_tests
           COMMAND ${Python3_EXECUTABLE} -m pytest ${PROJECT_SOURCE_DIR}/tests/python -q -p no:cacheprovider
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(python_tests PROPERTIES TIMEOUT 900 ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;MPLCONFIGDIR=${PROJECT_BINARY_DIR}/python-tests/matplotlib;FTFORCE_CLI=$<TARGET_FILE:ftforce_cli>;FTFORCE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
