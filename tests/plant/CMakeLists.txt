# The portable plant (lib/include/minorctl/plant): one test binary per header.
minorctl_add_test(plant_arm_plant_test LABEL unit SOURCES arm_plant_test.cpp LIBS minorctl::arms::planar3)
