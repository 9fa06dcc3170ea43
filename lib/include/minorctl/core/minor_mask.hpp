#pragma once
// Which of the C(N, M) minors enter the minor measure. On spatial arms some minors are zero at
// every pose by the arm's structure (a spherical shoulder, a tool point on the last axis; see
// docs/theory.md): they carry no information about aspects and would make the product of
// Eq. (7) identically zero, so the model leaves them out. A minor that is zero only at some
// poses stays in: keeping it away from zero is what the measure is for.
#include <array>

#include "minorctl/core/combinatorics.hpp"

namespace minorctl {

template <int N, int M>
struct MinorMask {
  static constexpr int kCount = binomial(N, M);
  // kept[c]: minor c (lexicographic subsets, Subsets<N, M>) enters H and its gradient.
  std::array<bool, kCount> kept{};

  static constexpr MinorMask all() {
    MinorMask m;
    for (auto& k : m.kept) k = true;
    return m;
  }
  // Leaves out the minor of the given joint subset (0-based joints, increasing).
  constexpr MinorMask leave_out(const std::array<int, M>& subset) const {
    MinorMask m = *this;
    for (int c = 0; c < kCount; ++c) {
      if (Subsets<N, M>::kAll[c] == subset) m.kept[c] = false;
    }
    return m;
  }
  // Leaves out every minor whose subset contains the joint (0-based).
  constexpr MinorMask leave_out_containing(int joint) const {
    MinorMask m = *this;
    for (int c = 0; c < kCount; ++c) {
      for (int j : Subsets<N, M>::kAll[c]) m.kept[c] = m.kept[c] && j != joint;
    }
    return m;
  }
  // p of Eq. (7): the number of minors in the product.
  constexpr int kept_count() const {
    int p = 0;
    for (bool k : kept) p += k ? 1 : 0;
    return p;
  }
  constexpr bool operator==(const MinorMask&) const = default;
};

}  // namespace minorctl
