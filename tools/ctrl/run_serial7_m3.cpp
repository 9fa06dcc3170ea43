// minorctl-ctrl --arm panda|iiwa14 --task position: run.hpp for M = 3.
#include "run.hpp"

namespace minorctl::ctrl {

template int run_serial7<3>(CtrlOptions&);

}  // namespace minorctl::ctrl
