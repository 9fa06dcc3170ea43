# The URDF route (minorctl-model): headers generated at build time from the shipped URDFs equal the
# shipped models; the --eval JSON holds together; bad input exits 2 with one line; the tables in
# docs/models.md are the tool's.
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${gen_dir}/minorctl/models)
set(urdf_dir ${PROJECT_SOURCE_DIR}/models/urdf)
set(gen_headers)
# arm, base link, tip link
foreach(spec "panda;panda_link0;panda_link8" "iiwa14;iiwa_link_0;iiwa_link_ee")
  list(GET spec 0 arm)
  list(GET spec 1 base)
  list(GET spec 2 tip)
  set(out ${gen_dir}/minorctl/models/${arm}_urdf.hpp)
  add_custom_command(OUTPUT ${out}
    COMMAND minorctl-model --urdf ${urdf_dir}/${arm}.urdf --base ${base} --tip ${tip} --name ${arm}_urdf --header ${out}
    DEPENDS minorctl-model ${urdf_dir}/${arm}.urdf
    COMMENT "minorctl-model: ${arm}.urdf -> ${arm}_urdf.hpp"
    VERBATIM)
  list(APPEND gen_headers ${out})
endforeach()

minorctl_add_test(tools_model_test LABEL unit SOURCES generated_model_test.cpp ${gen_headers})
target_include_directories(tools_model_test PRIVATE ${gen_dir})
# Line tables only, as the core tests (tests/core/CMakeLists.txt): Eigen-heavy objects stay small.
target_compile_options(tools_model_test PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-g1>)

add_test(NAME ModelEvalJsonIsConsistent
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/model_eval_test.py $<TARGET_FILE:minorctl-model> ${urdf_dir})
add_test(NAME ModelCliRejectsBadInput
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/model_cli_test.py $<TARGET_FILE:minorctl-model> ${urdf_dir}
    ${PROJECT_SOURCE_DIR}/docs/models.md)
set_tests_properties(ModelEvalJsonIsConsistent ModelCliRejectsBadInput PROPERTIES LABELS unit)

# A URDF with fixed joints, welded links, a rotated inertial and a continuous joint against the
# same arm composed by hand; the 5-joint header it writes must compile (with this compiler).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)  # its imported target is scoped to lib/
add_test(NAME ModelUrdfFoldsFixedJointsAndLinks
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/model_urdf_test.py $<TARGET_FILE:minorctl-model>
    ${CMAKE_CXX_COMPILER} ${PROJECT_SOURCE_DIR}/lib/include
    $<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>
  COMMAND_EXPAND_LISTS)
set_tests_properties(ModelUrdfFoldsFixedJointsAndLinks PROPERTIES LABELS unit)
