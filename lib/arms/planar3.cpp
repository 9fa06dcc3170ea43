// minorctl::arms: the templates of minorctl/arms/compiled_arms.hpp for arms::Planar3.
#include "minorctl/arms/compiled_arms.hpp"

MINORCTL_ARM_LAWS(, ::minorctl::arms::Planar3);
MINORCTL_ARM_ROW(, ::minorctl::arms::Planar3);
