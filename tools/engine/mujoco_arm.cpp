// MuJoCo behind MujocoArm (mujoco_arm.hpp).
#include "minorctl/engine/mujoco_arm.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>  // std::call_once

#include "minorctl/urdf/mjcf.hpp"

namespace minorctl::engine {
namespace {

// MuJoCo's warnings (a divergence among them) are read from mjData's counters (step()); the hook
// only keeps MuJoCo from printing them and appending them to a MUJOCO_LOG.TXT in the working
// directory.
void on_warning(const char*) {}
// MuJoCo's errors are not recoverable (it goes on after the hook returns): say so and stop.
[[noreturn]] void on_error(const char* msg) {
  std::fprintf(stderr, "minorctl: error: MuJoCo: %s\n", msg);
  std::exit(1);
}
void set_hooks() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = on_warning;
    mju_user_error = on_error;
  });
}

}  // namespace

struct MujocoArm::Impl {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  mjData* scratch = nullptr;   // dynamics(), acceleration(): the state is not touched
  std::vector<int> qpos, dof;  // the chain's joint j in MuJoCo's arrays
  std::vector<double> q, dq, last_q;
  std::uint32_t divergences = 0;
  int bad_qacc_seen = 0;
  ~Impl() {
    if (scratch) mj_deleteData(scratch);
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
  void read() {
    for (std::size_t j = 0; j < qpos.size(); ++j) {
      q[j] = d->qpos[qpos[j]];
      dq[j] = d->qvel[dof[j]];
    }
  }
  void write(mjData* to, const double* qj, const double* dqj) const {
    for (std::size_t j = 0; j < qpos.size(); ++j) {
      to->qpos[qpos[j]] = qj[j];
      to->qvel[dof[j]] = dqj[j];
    }
  }
};

bool mujoco_available() { return true; }

std::unique_ptr<MujocoArm> MujocoArm::load(const std::string& mjcf,
                                           const std::vector<std::string>& joint_names,
                                           std::string& error) {
  set_hooks();
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "minorctl.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(mjcf.size())) != 0) {
    error = "MuJoCo: cannot hold the model in memory";
    return nullptr;
  }
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name)], mjcf.data(), mjcf.size());
  char message[1000] = "";
  auto impl = std::make_unique<Impl>();
  impl->m = mj_loadXML(name, vfs.get(), message, sizeof message);
  mj_deleteVFS(vfs.get());
  if (!impl->m) {
    error = std::string("MuJoCo could not load the arm: ") + message;
    // One line: MuJoCo names the body (the URDF's link) on a line of its own.
    std::replace(error.begin(), error.end(), '\n', ' ');
    return nullptr;
  }
  if (static_cast<std::size_t>(impl->m->nv) != joint_names.size()) {
    error = "MuJoCo's model has " + std::to_string(impl->m->nv) +
            " degrees of freedom, the chain " + std::to_string(joint_names.size());
    return nullptr;
  }
  for (const std::string& j : joint_names) {
    const int id = mj_name2id(impl->m, mjOBJ_JOINT, j.c_str());
    if (id < 0) {
      error = "MuJoCo's model has no joint " + j;
      return nullptr;
    }
    impl->qpos.push_back(impl->m->jnt_qposadr[id]);
    impl->dof.push_back(impl->m->jnt_dofadr[id]);
  }
  impl->d = mj_makeData(impl->m);
  impl->scratch = mj_makeData(impl->m);
  impl->q.assign(joint_names.size(), 0.0);
  impl->dq.assign(joint_names.size(), 0.0);
  impl->last_q = impl->q;
  return std::unique_ptr<MujocoArm>(new MujocoArm(std::move(impl)));
}

MujocoArm::MujocoArm(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MujocoArm::~MujocoArm() = default;

int MujocoArm::joints() const { return static_cast<int>(impl_->qpos.size()); }

void MujocoArm::set_joint_terms(const double* armature_kgm2, const double* damping_Nmsprad,
                                const double* frictionloss_Nm) {
  for (std::size_t j = 0; j < impl_->dof.size(); ++j) {
    impl_->m->dof_armature[impl_->dof[j]] = armature_kgm2[j];
    impl_->m->dof_damping[impl_->dof[j]] = damping_Nmsprad[j];
    impl_->m->dof_frictionloss[impl_->dof[j]] = frictionloss_Nm[j];
  }
}

void MujocoArm::set_state(const double* q_rad, const double* dq_radps) {
  impl_->write(impl_->d, q_rad, dq_radps);
  mj_forward(impl_->m, impl_->d);
  impl_->read();
}

bool MujocoArm::step(const double* tau_Nm, unsigned braked_mask, double period_s) {
  Impl& s = *impl_;
  s.m->opt.timestep = period_s;
  s.last_q = s.q;
  for (std::size_t j = 0; j < s.dof.size(); ++j) {
    if ((braked_mask >> j) & 1u) s.d->qvel[s.dof[j]] = 0;
    s.d->qfrc_applied[s.dof[j]] = tau_Nm[j];
  }
  mj_step(s.m, s.d);
  for (std::size_t j = 0; j < s.dof.size(); ++j) {
    if ((braked_mask >> j) & 1u) {
      s.d->qpos[s.qpos[j]] = s.last_q[j];
      s.d->qvel[s.dof[j]] = 0;
    }
  }
  const int bad = s.d->warning[mjWARN_BADQACC].number;
  bool finite = true;
  for (int i = 0; i < s.m->nq; ++i) finite = finite && std::isfinite(s.d->qpos[i]);
  for (int i = 0; i < s.m->nv; ++i) finite = finite && std::isfinite(s.d->qvel[i]);
  if (!finite || bad != s.bad_qacc_seen) {
    s.bad_qacc_seen = bad;
    ++s.divergences;
    const std::vector<double> zero(s.dof.size(), 0.0);
    s.write(s.d, s.last_q.data(), zero.data());
    mj_forward(s.m, s.d);
    s.read();
    return false;
  }
  s.read();
  return true;
}

const double* MujocoArm::q_rad() const { return impl_->q.data(); }
const double* MujocoArm::dq_radps() const { return impl_->dq.data(); }
std::uint32_t MujocoArm::divergences() const { return impl_->divergences; }

void MujocoArm::dynamics(const double* q_rad, const double* dq_radps, double* mass_rowmajor,
                         double* bias_Nm) {
  Impl& s = *impl_;
  s.write(s.scratch, q_rad, dq_radps);
  mj_forward(s.m, s.scratch);
  std::vector<mjtNum> full(static_cast<std::size_t>(s.m->nv * s.m->nv));
  mj_fullM(s.m, full.data(), s.scratch->qM);
  const std::size_t n = s.dof.size();
  for (std::size_t r = 0; r < n; ++r) {
    bias_Nm[r] = s.scratch->qfrc_bias[s.dof[r]];
    for (std::size_t c = 0; c < n; ++c)
      mass_rowmajor[r * n + c] = full[static_cast<std::size_t>(s.dof[r] * s.m->nv + s.dof[c])];
  }
}

void MujocoArm::acceleration(const double* q_rad, const double* dq_radps, const double* tau_Nm,
                             double* ddq_radps2) {
  Impl& s = *impl_;
  s.write(s.scratch, q_rad, dq_radps);
  for (std::size_t j = 0; j < s.dof.size(); ++j) s.scratch->qfrc_applied[s.dof[j]] = tau_Nm[j];
  mj_forward(s.m, s.scratch);
  for (std::size_t j = 0; j < s.dof.size(); ++j) ddq_radps2[j] = s.scratch->qacc[s.dof[j]];
}

std::unique_ptr<MujocoArm> load_mujoco_arm(const MujocoSetup& setup, int joints,
                                           std::string& error) {
  const UrdfArm& u = setup.urdf;
  tools::MjcfOptions o;
  o.joints = joints;
  o.gravity_mps2 = setup.gravity_mps2;
  o.timestep_s = setup.period_s;
  o.mass_scale = setup.mass_scale;
  o.payload_kg = setup.payload_kg;
  o.payload_offset_m = setup.payload_offset_m;  // in the tool frame, the tip link's
  std::string mjcf;
  std::vector<std::string> names;
  if (!tools::write_mjcf(u.text, u.label, u.base, u.tip, o, mjcf, names, error)) return nullptr;
  std::unique_ptr<MujocoArm> arm = MujocoArm::load(mjcf, names, error);
  if (!arm) return nullptr;
  const std::vector<double> zero(names.size(), 0.0);
  auto or_zero = [&zero](const std::vector<double>& v) {
    return v.empty() ? zero.data() : v.data();
  };
  arm->set_joint_terms(or_zero(setup.armature_kgm2), or_zero(setup.viscous_Nmsprad),
                       or_zero(setup.coulomb_Nm));
  return arm;
}

}  // namespace minorctl::engine
