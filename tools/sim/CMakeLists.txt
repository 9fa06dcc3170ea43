find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# One translation unit per arm type (the Panda and the iiwa 14 share SerialArm<7, M>, so one per
# task dimension serves both): they compile in parallel, and each law is instantiated once per type.
add_executable(minorctl-sim main.cpp run_planar3.cpp run_serial7_m3.cpp run_serial7_m6.cpp study_report.cpp)
target_link_libraries(minorctl-sim PRIVATE minorctl::core minorctl::arms minorctl_tools_common minorctl_engine minorctl_urdf_arm minorctl_policy CLI11::CLI11 Threads::Threads)
# Line tables only and -O1: full debug info and -O2 of the Eigen-heavy laws on 7 joints multiply
# the compile time (the heaviest of the tree), while a whole run takes a tenth of a second at -O1
# and its arithmetic is the same IEEE arithmetic (no -ffast-math at any level).
target_compile_options(minorctl-sim PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-g1 -O1>)
install(TARGETS minorctl-sim)
