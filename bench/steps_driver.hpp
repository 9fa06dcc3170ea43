#pragma once
// The per-chain entry of minorctl-bench-steps (steps_chain.cpp, one object per (Scalar, N)).
#include <string_view>

namespace minorctl::bench {

// Runs `iterations` steps of `what` (proposed, khatib, hollerbach-suh, rdc, plant) and returns a
// checksum in sum; false for an unknown `what`. Instantiated for the chains of benchmarks.cmake.
template <typename Scalar, int N>
bool run_steps(std::string_view what, long iterations, double& sum);

}  // namespace minorctl::bench
