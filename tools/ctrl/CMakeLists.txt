find_package(CLI11 REQUIRED)
# MINORCTL_CTRL_SPATIAL=OFF builds the controller for the planar arm only: the aarch64 tier
# (tools/scripts/target-tests) checks the platform layer, the codecs and glibc, which the planar
# run exercises as the spatial ones do, and the spatial arms' laws are its heaviest compile.
option(MINORCTL_CTRL_SPATIAL "minorctl-ctrl: the spatial arms (--arm panda|iiwa14) too" ON)
add_executable(minorctl-ctrl main.cpp run_planar3.cpp)
if(MINORCTL_CTRL_SPATIAL)
  target_sources(minorctl-ctrl PRIVATE run_serial7_m3.cpp run_serial7_m6.cpp)
  target_compile_definitions(minorctl-ctrl PRIVATE MINORCTL_CTRL_SPATIAL=1)
  target_link_libraries(minorctl-ctrl PRIVATE minorctl::arms::serial7)
  # Where the build keeps debug information, line tables only for the 7-joint laws' units: the
  # same code as -g (debug information never changes what GCC generates), in less compile time.
  set_source_files_properties(run_serial7_m3.cpp run_serial7_m6.cpp PROPERTIES COMPILE_OPTIONS
    "$<$<AND:$<CXX_COMPILER_ID:GNU,Clang>,$<CONFIG:RelWithDebInfo,Debug>>:-g1>")
endif()
target_link_libraries(minorctl-ctrl PRIVATE minorctl::core minorctl::arms::planar3 minorctl::socketcan minorctl_tools_common minorctl_urdf_arm minorctl_policy CLI11::CLI11)
install(TARGETS minorctl-ctrl)
