// minorctl-sim --arm planar3: the paper's experiment (Sec. 4).
#include "run.hpp"

namespace minorctl::sim {

int run_planar3(const tools::ScenarioFlags& flags, const std::vector<Method>& methods, const std::string& csv_dir,
                bool summary) {
  return run_all(paper_scenario<double>(), flags, methods, csv_dir, summary, "planar3");
}

}  // namespace minorctl::sim
