#pragma once
// One law as a value: a reference to the model (which must outlive the law), the configuration,
// the workspace and the law's own state. Each law is written once as a step kernel,
//   StepStatus Kernel<Arm>::step(const Arm&, const LawConfig&, Arm::Data&, const Input&, Output&),
// which Law and AnyLaw both call; AnyLaw holds the four kernels with one configuration and one
// workspace.
#include "minorctl/core/arm_model.hpp"
#include "minorctl/core/step_types.hpp"

namespace minorctl {

template <ArmModel Arm, template <class> class Kernel>
class Law : public Kernel<Arm> {
 public:
  using Scalar = typename Arm::Scalar;
  static constexpr int N = Arm::kJoints;
  static constexpr int M = Arm::kTaskDim;
  using Input = StepInput<Scalar, N, M>;
  using Output = StepOutput<Scalar, N>;
  using Config = LawConfig<Scalar, N>;

  Law(const Arm& model, const Config& cfg) : model_(&model), cfg_(cfg) {}
  Law(const Arm&& model, const Config& cfg) = delete;  // the model must outlive the law

  StepStatus step(const Input& in, Output& out) {
    return Kernel<Arm>::step(*model_, cfg_, data_, in, out);
  }

  const Arm& model() const { return *model_; }
  const Config& config() const { return cfg_; }
  // The workspace of the last step: frames, J, M, N at the last measured state.
  const typename Arm::Data& data() const { return data_; }

 private:
  const Arm* model_;
  Config cfg_;
  typename Arm::Data data_{};
};

}  // namespace minorctl
