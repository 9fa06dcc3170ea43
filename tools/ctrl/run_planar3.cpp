// minorctl-ctrl --arm planar3: the paper's 3R arm and its scenario (run.hpp).
#include "run.hpp"

namespace minorctl::ctrl {

int run_planar3(CtrlOptions& o) { return run_arm(o, paper_scenario<double>()); }

}  // namespace minorctl::ctrl
