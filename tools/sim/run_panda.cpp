// minorctl-sim --arm panda: the default scenario of models/scenarios.hpp, position or pose task.
#include "minorctl/models/scenarios.hpp"
#include "study.hpp"

namespace minorctl::sim {

int run_panda(bool task_pose, const tools::ScenarioFlags& flags, const std::vector<Method>& methods,
              const std::string& csv_dir, bool summary) {
  return task_pose ? run_all(models::panda_scenario<6>(), flags, methods, csv_dir, summary, "panda")
                   : run_all(models::panda_scenario<3>(), flags, methods, csv_dir, summary, "panda");
}

int study_panda(bool task_pose, const tools::ScenarioFlags& flags, const StudyRequest& request) {
  return task_pose ? study_arm(models::panda_scenario<6>(), flags, request, spatial_study_config(), "panda")
                   : study_arm(models::panda_scenario<3>(), flags, request, spatial_study_config(), "panda");
}

}  // namespace minorctl::sim
