// minorctl::arms: the templates of minorctl/arms/compiled_arms.hpp for arms::Serial7Pose.
#include "minorctl/arms/compiled_arms.hpp"

MINORCTL_ARM_LAWS(, ::minorctl::arms::Serial7Pose);
MINORCTL_ARM_ROW(, ::minorctl::arms::Serial7Pose);
