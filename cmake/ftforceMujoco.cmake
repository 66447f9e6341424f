# cmake/ftforceMujoco.cmake — finds MuJoCo's library and header and makes the imported
# target ftforce::mujoco (room: the build, pkg). Read by the build (CMakeLists.txt) and by an
# installed package's config for find_package(ftforce COMPONENTS sim), so the exported
# targets name ftforce::mujoco, found on the machine that uses them, and never the path of
# the building machine's libmujoco.so. Not find_package(mujoco): Debian's 2.2.2 config
# names a qhull include folder that the package does not install.
if(NOT TARGET ftforce::mujoco)
  find_path(FTFORCE_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  find_library(FTFORCE_MUJOCO_LIBRARY mujoco)
  if(FTFORCE_MUJOCO_INCLUDE_DIR AND FTFORCE_MUJOCO_LIBRARY)
    add_library(ftforce::mujoco UNKNOWN IMPORTED)
    set_target_properties(ftforce::mujoco PROPERTIES
      IMPORTED_LOCATION "${FTFORCE_MUJOCO_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${FTFORCE_MUJOCO_INCLUDE_DIR}")
  endif()
endif()
