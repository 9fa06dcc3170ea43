// minorctl-sim --arm panda|iiwa14 --task pose: the default scenarios of models/scenarios.hpp.
// Both arms are SerialArm<7, 6>, so this one translation unit instantiates the laws for both (run.hpp).
#include "study.hpp"

namespace minorctl::sim {

int run_serial7_m6(const std::string& arm, const tools::ScenarioFlags& flags, const std::vector<Method>& methods,
                   const std::string& csv_dir, bool summary) {
  return run_all(serial7_scenario<6>(arm), flags, methods, csv_dir, summary, arm.c_str());
}

int study_serial7_m6(const std::string& arm, const tools::ScenarioFlags& flags, const StudyRequest& request) {
  return study_arm(serial7_scenario<6>(arm), flags, request, spatial_study_config(), arm.c_str());
}

}  // namespace minorctl::sim
