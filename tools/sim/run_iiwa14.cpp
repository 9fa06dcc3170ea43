// minorctl-sim --arm iiwa14: the default scenario of models/scenarios.hpp, position or pose task.
#include "minorctl/models/scenarios.hpp"
#include "study.hpp"

namespace minorctl::sim {

int run_iiwa14(bool task_pose, const tools::ScenarioFlags& flags, const std::vector<Method>& methods,
               const std::string& csv_dir, bool summary) {
  return task_pose ? run_all(models::iiwa14_scenario<6>(), flags, methods, csv_dir, summary, "iiwa14")
                   : run_all(models::iiwa14_scenario<3>(), flags, methods, csv_dir, summary, "iiwa14");
}

int study_iiwa14(bool task_pose, const tools::ScenarioFlags& flags, const StudyRequest& request) {
  return task_pose ? study_arm(models::iiwa14_scenario<6>(), flags, request, spatial_study_config(), "iiwa14")
                   : study_arm(models::iiwa14_scenario<3>(), flags, request, spatial_study_config(), "iiwa14");
}

}  // namespace minorctl::sim
