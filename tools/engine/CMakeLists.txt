# The plant's engines (include/minorctl/engine): the project's own everywhere, and MuJoCo loading
# the arm's URDF where Debian's libmujoco-dev (and urdfdom) are installed; cross builds and builds
# without them say so at --engine mujoco (mujoco_absent.cpp).
# The shipped URDFs go into the programs as text: the build machine's paths stay out of them.
file(READ ${PROJECT_SOURCE_DIR}/models/urdf/planar3.urdf PLANAR3_URDF)
file(READ ${PROJECT_SOURCE_DIR}/models/urdf/panda.urdf PANDA_URDF)
file(READ ${PROJECT_SOURCE_DIR}/models/urdf/iiwa14.urdf IIWA14_URDF)
configure_file(shipped_urdf.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/shipped_urdf.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/models/urdf/planar3.urdf ${PROJECT_SOURCE_DIR}/models/urdf/panda.urdf
  ${PROJECT_SOURCE_DIR}/models/urdf/iiwa14.urdf)
if(NOT CMAKE_CROSSCOMPILING AND TARGET minorctl_urdf)
  find_package(mujoco 2.2 CONFIG QUIET)  # needs libqhull-dev beside libmujoco-dev (its config names it)
endif()
# For tests/ (the MuJoCo HIL case): whether this build has the engine.
set(MINORCTL_HAVE_MUJOCO "${mujoco_FOUND}" CACHE INTERNAL "minorctl_engine has MuJoCo")
if(mujoco_FOUND)
  add_library(minorctl_engine STATIC mujoco_arm.cpp ${CMAKE_CURRENT_BINARY_DIR}/shipped_urdf.cpp)
  target_link_libraries(minorctl_engine PRIVATE mujoco::mujoco minorctl_urdf)
else()
  message(STATUS "--engine mujoco left out: needs libmujoco-dev, libqhull-dev and liburdfdom-dev (tools/scripts/deps.sh)")
  add_library(minorctl_engine STATIC mujoco_absent.cpp ${CMAKE_CURRENT_BINARY_DIR}/shipped_urdf.cpp)
endif()
target_include_directories(minorctl_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(minorctl_engine PUBLIC minorctl::core minorctl_tools_common PRIVATE minorctl_policy)
