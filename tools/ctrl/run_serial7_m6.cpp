// minorctl-ctrl --arm panda|iiwa14 --task pose: run.hpp for M = 6.
#include "run.hpp"

namespace minorctl::ctrl {

template int run_serial7<6>(CtrlOptions&);

}  // namespace minorctl::ctrl
