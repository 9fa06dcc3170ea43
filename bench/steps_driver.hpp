#pragma once
// The per-arm entries of minorctl-bench-steps (steps_chain.cpp, one object per (Scalar, N);
// steps_spatial.cpp, one per (Scalar, arm)).
#include <cstddef>
#include <string_view>

namespace minorctl::bench {

// Runs `iterations` steps of `what` (proposed, khatib, hollerbach-suh, rdc, plant, or part:<Part> of
// parts.hpp) and returns a checksum in sum; false for an unknown `what`. Instantiated for the chains
// of benchmarks.cmake.
template <typename Scalar, int N>
bool run_steps(std::string_view what, long iterations, double& sum);

// The same for a spatial arm of fixtures.hpp (PandaPose, Iiwa14Position), over its closed-loop inputs.
template <typename Scalar, typename ArmTag>
bool run_spatial_steps(std::string_view what, long iterations, double& sum);

// The part named by what = "part:<Part>" (parts.hpp) on the given states; false if what names none.
template <typename Arm, typename Inputs>
bool run_part(const Arm& arm, const Inputs& states, std::size_t stride, std::string_view what,
              long iterations, double& sum);

}  // namespace minorctl::bench
