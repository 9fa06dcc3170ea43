# The plant's engines (tools/engine): MuJoCo against the project's model, the model errors in both
# engines, the drive's effects. The MuJoCo cases skip in a build without it.
if(TARGET minorctl_engine)
  minorctl_add_test(engine_test LABEL unit SOURCES engine_test.cpp LIBS minorctl_engine minorctl::arms)
endif()
if(TARGET minorctl-sim AND TARGET minorctl-plant)
  add_test(NAME EngineCliContract COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/engine_cli_test.sh
    $<TARGET_FILE:minorctl-sim> $<TARGET_FILE:minorctl-plant> "${MINORCTL_HAVE_MUJOCO}")
  set_tests_properties(EngineCliContract PROPERTIES LABELS sim)
endif()
