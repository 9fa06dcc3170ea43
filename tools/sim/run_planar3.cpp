// minorctl-sim --arm planar3: the paper's experiment (Sec. 4).
#include "study.hpp"

namespace minorctl::sim {

int run_planar3(const tools::ScenarioFlags& flags, const engine::EngineFlags& plant,
                const std::vector<Method>& methods, const RunOutputs& outputs) {
  return run_all(paper_scenario<double>(), flags, plant, methods, outputs, "planar3");
}

int study_planar3(const tools::ScenarioFlags& flags, const StudyRequest& request) {
  StudyConfig cfg;
  cfg.tasks = 1000;
  cfg.min_length_m = 0.5;  // the paper's line is 4.0 m long
  cfg.max_length_m = 4.0;
  return study_arm(paper_scenario<double>(), flags, request, cfg, "planar3");
}

}  // namespace minorctl::sim
