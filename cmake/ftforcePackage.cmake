# cmake/ftforcePackage.cmake — the Debian packages (room: the build, pkg). `make package`
# (cpack -G DEB) writes one .deb per install component into the build folder:
#   libftforce0.1        libftforce.so.0.1 (the runtime library)
#   ftforce-data         the bundled robot files, share/ftforce/robots (architecture all)
#   libftforce-dev       headers, libftforce.a, libftforce.so, CMake package, pkg-config file
#   libftforce-sim-dev   libftforce_sim.a and simulation.hpp: find_package(ftforce COMPONENTS sim)
#   ftforce              the command-line tool
#   python3-ftforce      the Python package (when FTFORCE_BUILD_PYTHON)
# Depends: dpkg-shlibdeps computes the libraries each package's binaries link; typed here is
# only what it cannot see: the packages among themselves ((= version): they are built
# together), the -dev packages whose headers and CMake configs find_package(ftforce) reads,
# and what the Python module imports. tests/package/check_deb.sh checks contents and Depends.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME ftforce)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_CONTACT "ftforce developers <dev@ftforce.invalid>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_OUTPUT_FILE_PREFIX ${CMAKE_CURRENT_BINARY_DIR})
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_ENABLE_COMPONENT_DEPENDS ON)

set(CPACK_COMPONENTS_ALL data dev sim_dev cli)
if(FTFORCE_BUILD_SHARED)
  list(PREPEND CPACK_COMPONENTS_ALL runtime)
endif()
if(FTFORCE_BUILD_PYTHON)
  list(APPEND CPACK_COMPONENTS_ALL python)
endif()

set(FTFORCE_SONAME_VERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME libftforce${FTFORCE_SONAME_VERSION})
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION libs)
# A shlibs file, so that dpkg-shlibdeps of a package built against libftforce.so names
# libftforce0.1 (CPack has no per-component switch; of the other packages' shared objects
# only the Python extension is one, without a SONAME: CPack says so and lists nothing).
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS_POLICY ">=")
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION "ftforce's runtime library: the Solver a controller links (libftforce.so)")
set(CPACK_COMPONENT_RUNTIME_DEPENDS data)

set(CPACK_DEBIAN_DATA_PACKAGE_NAME ftforce-data)
set(CPACK_DEBIAN_DATA_PACKAGE_ARCHITECTURE all)
set(CPACK_COMPONENT_DATA_DESCRIPTION "ftforce's bundled robot files (published URDF files, with their licences)")

set(CPACK_DEBIAN_DEV_PACKAGE_NAME libftforce-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_COMPONENT_DEV_DESCRIPTION "ftforce's headers, libraries, CMake package and pkg-config file")
# Eigen: the API's types. urdfdom and yaml-cpp: what libftforce.a links, and the CMake
# configs ftforceConfig.cmake finds (find_dependency) for it.
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "libeigen3-dev (>= 3.4), liburdfdom-dev, libyaml-cpp-dev")
set(CPACK_DEBIAN_DEV_PACKAGE_SUGGESTS "pkgconf, cmake")
if(FTFORCE_BUILD_SHARED)
  set(CPACK_COMPONENT_DEV_DEPENDS runtime)
else()
  set(CPACK_COMPONENT_DEV_DEPENDS data)
endif()

set(CPACK_DEBIAN_SIM_DEV_PACKAGE_NAME libftforce-sim-dev)
set(CPACK_DEBIAN_SIM_DEV_PACKAGE_SECTION libdevel)
set(CPACK_COMPONENT_SIM_DEV_DESCRIPTION "ftforce's MuJoCo simulation of a fault, as a static library")
set(CPACK_COMPONENT_SIM_DEV_DEPENDS dev)
if(FTFORCE_WITH_MUJOCO)
  set(CPACK_DEBIAN_SIM_DEV_PACKAGE_DEPENDS "libmujoco-dev")
endif()

set(CPACK_DEBIAN_CLI_PACKAGE_NAME ftforce)
set(CPACK_COMPONENT_CLI_DESCRIPTION "ftforce, the command-line tool: the paper's tables, solve, faults, sweep, simulate")
set(CPACK_COMPONENT_CLI_DEPENDS data)

if(FTFORCE_BUILD_PYTHON)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-ftforce)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_SECTION python)
  set(CPACK_COMPONENT_PYTHON_DESCRIPTION "ftforce's Python package (import ftforce)")
  set(CPACK_COMPONENT_PYTHON_DEPENDS data)
  # What the module imports is not linked, so dpkg-shlibdeps cannot see it; the extension
  # is built for one Python minor version (python/CMakeLists.txt: FTFORCE_PYTHON_ABI).
  set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS
      "python3 (>= ${FTFORCE_PYTHON_ABI}), python3 (<< ${FTFORCE_PYTHON_ABI_NEXT}), python3-numpy")
  # ftforce.plot draws with matplotlib, ftforce.sweep returns pandas DataFrames, and
  # ftforce.distributed runs sweeps on a Dask cluster: imported only when used.
  set(CPACK_DEBIAN_PYTHON_PACKAGE_RECOMMENDS "python3-matplotlib, python3-pandas")
  set(CPACK_DEBIAN_PYTHON_PACKAGE_SUGGESTS "python3-distributed")
endif()

include(CPack)
