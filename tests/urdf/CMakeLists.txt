# A 7-joint arm from a URDF at run time (--urdf, tools/urdf/read_arm.hpp) with arm7.urdf, an arm
# this project does not ship: its model against KDL read from the file by kdl_parser
# (libkdl-parser-dev, independent of this project's URDF reading), and the programs' errors on bad
# URDFs (urdf_cli_test.sh). The HIL run is tests/hil's HilUrdfArm case.
if(CMAKE_CROSSCOMPILING OR NOT TARGET minorctl_urdf)
  return()
endif()
find_package(orocos_kdl QUIET)
find_library(MINORCTL_KDL_PARSER_LIBRARY kdl_parser)
find_path(MINORCTL_KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp)
if(orocos_kdl_FOUND AND MINORCTL_KDL_PARSER_LIBRARY AND MINORCTL_KDL_PARSER_INCLUDE_DIR)
  find_library(MINORCTL_KDL_LIBRARY NAMES ${orocos_kdl_LIBRARIES} orocos-kdl)
  find_path(MINORCTL_KDL_INCLUDE_DIR kdl/chaindynparam.hpp HINTS ${orocos_kdl_INCLUDE_DIRS})
  minorctl_add_test(urdf_arm_kdl_test LABEL unit SOURCES urdf_arm_kdl_test.cpp
    LIBS minorctl_urdf_arm ${MINORCTL_KDL_PARSER_LIBRARY} ${MINORCTL_KDL_LIBRARY} minorctl_test_support)
  target_include_directories(urdf_arm_kdl_test SYSTEM PRIVATE ${MINORCTL_KDL_PARSER_INCLUDE_DIR} ${MINORCTL_KDL_INCLUDE_DIR})
  target_compile_definitions(urdf_arm_kdl_test PRIVATE MINORCTL_TEST_URDF="${CMAKE_CURRENT_SOURCE_DIR}/arm7.urdf")
else()
  # The check does not vanish: a failing test says what is missing.
  add_test(NAME UrdfArmKdl.KdlParserIsInstalled
    COMMAND sh -c "echo 'kdl_parser (libkdl-parser-dev) or KDL was not found when this tree was configured: install them (tools/scripts/deps.sh) and re-run cmake' >&2; exit 1")
  set_tests_properties(UrdfArmKdl.KdlParserIsInstalled PROPERTIES LABELS unit)
endif()
if(TARGET minorctl-sim)
  set(urdf_cli_programs $<TARGET_FILE:minorctl-sim>)
  if(TARGET minorctl-plant AND TARGET minorctl-ctrl)
    list(APPEND urdf_cli_programs $<TARGET_FILE:minorctl-plant> $<TARGET_FILE:minorctl-ctrl>)
  endif()
  add_test(NAME UrdfArmCliContract COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/urdf_cli_test.sh
    ${CMAKE_CURRENT_SOURCE_DIR}/arm7.urdf ${urdf_cli_programs})
  set_tests_properties(UrdfArmCliContract PROPERTIES LABELS sim)
endif()
