// minorctl-sim --arm panda|iiwa14 --task position: run_serial7.hpp for M = 3.
#include "run_serial7.hpp"

namespace minorctl::sim {

template int run_serial7<3>(const tools::ArmChoice&, const tools::ScenarioFlags&,
                            const engine::EngineFlags&, const std::vector<Method>&,
                            const RunOutputs&);
template int study_serial7<3>(const std::string&, const tools::ScenarioFlags&, const StudyRequest&);

}  // namespace minorctl::sim
