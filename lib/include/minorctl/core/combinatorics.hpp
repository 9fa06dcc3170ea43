#pragma once
// The C(N, M) joint subsets whose M x M minors partition the joint space into aspects (Sec. 3),
// enumerated at compile time in lexicographic order of joint indices: {0,1}, {0,2}, {1,2}, ...
#include <array>
#include <cstddef>

namespace minorctl {

constexpr int binomial(int n, int k) {
  if (k < 0 || k > n) return 0;
  if (k > n - k) k = n - k;
  long long r = 1;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return static_cast<int>(r);
}

template <int N, int M>
struct Subsets {
  static_assert(M >= 1 && M <= N, "a subset needs 1 <= M <= N");
  static constexpr int kCount = binomial(N, M);
  using Subset = std::array<int, M>;

  static constexpr std::array<Subset, kCount> make() {
    std::array<Subset, kCount> all{};
    Subset s{};
    for (int i = 0; i < M; ++i) s[i] = i;
    for (int c = 0; c < kCount; ++c) {
      all[c] = s;
      // Advance to the next combination in lexicographic order.
      int i = M - 1;
      while (i >= 0 && s[i] == N - M + i) --i;
      if (i < 0) break;
      ++s[i];
      for (int j = i + 1; j < M; ++j) s[j] = s[j - 1] + 1;
    }
    return all;
  }

  static constexpr std::array<Subset, kCount> kAll = make();

  // The joints not in subset c, in increasing order (the ones RDC keeps at constant velocity).
  static constexpr std::array<int, N - M> complement(int c) {
    std::array<int, N - M> out{};
    int k = 0;
    for (int j = 0; j < N; ++j) {
      bool in = false;
      for (int i = 0; i < M; ++i) in = in || (kAll[c][i] == j);
      if (!in) out[k++] = j;
    }
    return out;
  }
};

}  // namespace minorctl
