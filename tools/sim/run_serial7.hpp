#pragma once
// minorctl-sim --arm panda|iiwa14: the default scenarios of models/scenarios.hpp, position (M = 3)
// or pose (M = 6), or a --urdf arm. All are SerialArm<7, M>; run_serial7_m3.cpp and run_serial7_m6.cpp each
// instantiate these for one M, so the laws are compiled once per type, in parallel (run.hpp).
#include "study.hpp"

namespace minorctl::sim {

template <int M>
int run_serial7(const tools::ArmChoice& arm, const tools::ScenarioFlags& flags,
                const engine::EngineFlags& plant, const std::vector<Method>& methods,
                const RunOutputs& outputs) {
  return run_all(tools::serial7_scenario<M>(arm), flags, plant, methods, outputs,
                 arm.name().c_str());
}

template <int M>
int study_serial7(const std::string& arm, const tools::ScenarioFlags& flags,
                  const StudyRequest& request) {
  return study_arm(tools::serial7_scenario<M>(arm), flags, request, spatial_study_config(),
                   arm.c_str());
}

}  // namespace minorctl::sim
