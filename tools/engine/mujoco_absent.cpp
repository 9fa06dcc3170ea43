// A build without MuJoCo (libmujoco-dev and libqhull-dev missing): --engine mujoco says so.
#include <cstdlib>

#include "minorctl/engine/mujoco_arm.hpp"

namespace minorctl::engine {

struct MujocoArm::Impl {};

bool mujoco_available() { return false; }

namespace {
const char* const kWhy =
    "this build has no MuJoCo: install libmujoco-dev and libqhull-dev (tools/scripts/deps.sh) and "
    "configure again";
}  // namespace

std::unique_ptr<MujocoArm> MujocoArm::load(const std::string&, const std::vector<std::string>&,
                                           std::string& error) {
  error = kWhy;
  return nullptr;
}

std::unique_ptr<MujocoArm> load_mujoco_arm(const MujocoSetup&, int, std::string& error) {
  error = kWhy;
  return nullptr;
}

// No MujocoArm exists in this build: load() never makes one.
MujocoArm::MujocoArm(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MujocoArm::~MujocoArm() = default;
int MujocoArm::joints() const { std::abort(); }
void MujocoArm::set_joint_terms(const double*, const double*, const double*) { std::abort(); }
void MujocoArm::set_state(const double*, const double*) { std::abort(); }
bool MujocoArm::step(const double*, unsigned, double) { std::abort(); }
const double* MujocoArm::q_rad() const { std::abort(); }
const double* MujocoArm::dq_radps() const { std::abort(); }
std::uint32_t MujocoArm::divergences() const { std::abort(); }
void MujocoArm::dynamics(const double*, const double*, double*, double*) { std::abort(); }
void MujocoArm::acceleration(const double*, const double*, const double*, double*) { std::abort(); }

}  // namespace minorctl::engine
