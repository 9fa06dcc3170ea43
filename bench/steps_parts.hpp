#pragma once
// run_part (steps_driver.hpp): the parts of parts.hpp in the callgrind driver.
#include <cstddef>
#include <string_view>

#include "parts.hpp"
#include "steps_driver.hpp"

namespace minorctl::bench {

template <typename Arm, typename Inputs>
bool run_part(const Arm& arm, const Inputs& states, std::size_t stride, std::string_view what,
              long iterations, double& sum) {
  constexpr std::string_view prefix = "part:";
  Part p{};
  if (what.substr(0, prefix.size()) != prefix || !parse_part(what.substr(prefix.size()), p))
    return false;
  PartRunner<Arm> runner(arm, states, stride);
  const std::size_t n = runner.count(p);
  std::size_t i = 0;
  for (long k = 0; k < iterations; ++k) {
    runner.run(p, i);
    if (++i == n) i = 0;
  }
  sum = runner.checksum();
  return true;
}

}  // namespace minorctl::bench
