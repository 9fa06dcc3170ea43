#pragma once
// The four laws behind one value type, chosen at run time by Method: one configuration, one
// workspace and the four step kernels (only the proposed law has state) in the object, no heap,
// no virtual calls; step() dispatches on the method.
#include <cstdint>
#include <string_view>

#include "minorctl/core/laws/hollerbach_suh.hpp"
#include "minorctl/core/laws/khatib.hpp"
#include "minorctl/core/laws/proposed.hpp"
#include "minorctl/core/laws/rdc.hpp"

namespace minorctl {

enum class Method : std::uint8_t { kProposed = 0, kKhatib, kHollerbachSuh, kRdc };

inline constexpr Method kAllMethods[] = {Method::kProposed, Method::kKhatib, Method::kHollerbachSuh,
                                         Method::kRdc};

constexpr const char* to_string(Method m) {
  switch (m) {
    case Method::kProposed: return "proposed";
    case Method::kKhatib: return "khatib";
    case Method::kHollerbachSuh: return "hollerbach-suh";
    case Method::kRdc: return "rdc";
  }
  return "unknown";
}

// Parses the names to_string gives; false on anything else.
constexpr bool parse_method(std::string_view name, Method& out) {
  for (Method m : kAllMethods) {
    if (name == to_string(m)) {
      out = m;
      return true;
    }
  }
  return false;
}

template <ArmModel Arm>
class AnyLaw {
 public:
  using Scalar = typename Arm::Scalar;
  static constexpr int N = Arm::kJoints;
  static constexpr int M = Arm::kTaskDim;
  using Input = StepInput<Scalar, N, M>;
  using Output = StepOutput<Scalar, N>;
  using Config = LawConfig<Scalar, N>;

  // Keeps a reference to the model, which must outlive the law, and one copy of the configuration.
  AnyLaw(Method method, const Arm& model, const Config& cfg)
      : method_(method), model_(&model), cfg_(cfg) {}
  AnyLaw(Method method, const Arm&& model, const Config& cfg) = delete;

  Method method() const { return method_; }
  const Arm& model() const { return *model_; }
  const Config& config() const { return cfg_; }
  // The workspace of the last step: frames, J, M, N at the last measured state.
  const typename Arm::Data& data() const { return data_; }

  void reset() {
    proposed_.reset();
    khatib_.reset();
    hollerbach_suh_.reset();
    rdc_.reset();
  }

  StepStatus step(const Input& in, Output& out) {
    switch (method_) {
      case Method::kProposed: return proposed_.step(*model_, cfg_, data_, in, out);
      case Method::kKhatib: return khatib_.step(*model_, cfg_, data_, in, out);
      case Method::kHollerbachSuh: return hollerbach_suh_.step(*model_, cfg_, data_, in, out);
      case Method::kRdc: return rdc_.step(*model_, cfg_, data_, in, out);
    }
    fail_step(out, StepStatus::kInvalidInput);
    return out.status;
  }

 private:
  Method method_;
  const Arm* model_;
  Config cfg_;
  typename Arm::Data data_{};
  ProposedStep<Arm> proposed_;
  [[no_unique_address]] KhatibStep<Arm> khatib_;
  [[no_unique_address]] HollerbachSuhStep<Arm> hollerbach_suh_;
  [[no_unique_address]] RdcStep<Arm> rdc_;
};

}  // namespace minorctl
