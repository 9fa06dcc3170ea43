# The plant's engines (tools/engine): MuJoCo against the project's model, the model errors in both
# engines, the drive's effects. The MuJoCo cases skip in a build without it.
if(TARGET minorctl_engine)
  minorctl_add_test(engine_test LABEL unit SOURCES engine_test.cpp LIBS minorctl_engine minorctl::arms)
endif()
