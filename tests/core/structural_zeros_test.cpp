// find_structural_zeros / largest_minor_ratios (structural_zeros.hpp) on the shipped arms: the masks
// they find are the masks the models ship (panda_minor_mask, iiwa14_minor_mask), with the counts of
// shared/ARMS.md; each left-out minor is zero at every pose and each kept one is not, checked with
// the test's own reference Jacobian (spatial_test_support.hpp) and its own determinants; a minor
// that is zero only at some poses (the Panda's ready pose) stays in; and H over the kept minors is
// non-zero where the plain product of all the iiwa's 6 x 6 minors is zero.
#include "minorctl/core/structural_zeros.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <string>

#include "core_test_support.hpp"
#include "minorctl/core/minors.hpp"
#include "minorctl/models/iiwa14.hpp"
#include "minorctl/models/panda.hpp"
#include "spatial_test_support.hpp"

namespace minorctl::test {
namespace {

template <int N, int M>
std::string describe(const MinorMask<N, M>& mask) {
  std::string s;
  for (int c = 0; c < mask.kCount; ++c) {
    if (mask.kept[c]) continue;
    s += "{";
    for (int j : Subsets<N, M>::kAll[c]) s += std::to_string(j + 1);
    s += "} ";
  }
  return s.empty() ? "none" : s;
}

// The geometric Jacobian at the tool point from the reference frames (not SerialArm).
template <int M>
Mat<double, M, 7> ref_jacobian(const SerialChain<7, double>& chain, const Vec<double, 7>& q) {
  const RefFrames<7> f = ref_frames<7>(chain, q);
  Mat<double, M, 7> J;
  for (int i = 0; i < 7; ++i) {
    J.col(i).template head<3>() = f.z[i].cross(f.p_tool - f.p[i]);
    if constexpr (M == 6) J.col(i).template tail<3>() = f.z[i];
  }
  return J;
}

// The largest |minor| / L^M over 200 poses of the test's own RNG, for every minor, from the reference
// Jacobian and Eigen's determinant.
template <int M>
Vec<double, binomial(7, M)> ref_largest_ratios(const SerialChain<7, double>& chain, unsigned seed) {
  using S = Subsets<7, M>;
  Vec<double, S::kCount> largest = Vec<double, S::kCount>::Zero();
  std::mt19937 rng(seed);
  for (int t = 0; t < 200; ++t) {
    const Mat<double, M, 7> J = ref_jacobian<M>(chain, random_vector<7>(rng, -2.0, 2.0));
    double L = 0;
    for (int j = 0; j < 7; ++j) L = std::max(L, J.col(j).norm());
    for (int c = 0; c < S::kCount; ++c) {
      Mat<double, M, M> A;
      for (int i = 0; i < M; ++i) A.col(i) = J.col(S::kAll[c][i]);
      largest[c] = std::max(largest[c], std::abs(A.determinant()) / std::pow(L, M));
    }
  }
  return largest;
}

template <int M>
void check_arm(const SerialArm<7, M>& arm, const MinorMask<7, M>& shipped, int expected_left_out,
               const char* name) {
  const MinorMask<7, M> found = find_structural_zeros(arm);
  EXPECT_TRUE(found == shipped) << name << " M = " << M << ": found " << describe(found)
                                << ", shipped " << describe(shipped);
  EXPECT_EQ(found.kCount - found.kept_count(), expected_left_out)
      << name << " M = " << M << ": " << describe(found);
  // The two sides of the threshold are far apart: by the library's own sampling ...
  const auto ratios = largest_minor_ratios(arm);
  // ... and by the test's (other poses, other RNG, reference Jacobian).
  const auto ref = ref_largest_ratios<M>(arm.chain, 77u);
  double largest_zero = 0, smallest_kept = 1;
  for (int c = 0; c < found.kCount; ++c) {
    if (shipped.kept[c]) {
      EXPECT_GT(ratios[c], 1e-4) << name << " minor " << c;
      EXPECT_GT(ref[c], 1e-4) << name << " minor " << c;
      smallest_kept = std::min({smallest_kept, ratios[c], ref[c]});
    } else {
      EXPECT_LT(ratios[c], 1e-13) << name << " minor " << c;
      EXPECT_LT(ref[c], 1e-13) << name << " minor " << c;
      largest_zero = std::max({largest_zero, ratios[c], ref[c]});
    }
  }
  std::printf(
      "%s M = %d: left out %s(%d of %d); largest ratio of a left-out minor %.1e, smallest largest "
      "ratio "
      "of a kept one %.1e\n",
      name, M, describe(found).c_str(), found.kCount - found.kept_count(), found.kCount,
      largest_zero, smallest_kept);
  ::testing::Test::RecordProperty(
      std::string(name) + "_M" + std::to_string(M) + "_largest_zero_ratio", sci(largest_zero));
  ::testing::Test::RecordProperty(
      std::string(name) + "_M" + std::to_string(M) + "_smallest_kept_ratio", sci(smallest_kept));
}

TEST(StructuralZeros, PandaPositionTaskLeavesOutSixteenOfThirtyFive) {
  check_arm<3>(models::panda<3>(), models::panda_minor_mask<3>(), 16, "panda");
  // {1, 2, 3} and every subset with joint 7.
  const MinorMask<7, 3> mask = models::panda_minor_mask<3>();
  for (int c = 0; c < mask.kCount; ++c) {
    const auto& s = Subsets<7, 3>::kAll[c];
    const bool structural = (s == std::array<int, 3>{0, 1, 2}) || s[2] == 6;
    EXPECT_EQ(mask.kept[c], !structural) << c;
  }
}

TEST(StructuralZeros, PandaPoseTaskLeavesOutNone) {
  check_arm<6>(models::panda<6>(), models::panda_minor_mask<6>(), 0, "panda");
}

TEST(StructuralZeros, IiwaPositionTaskLeavesOutSeventeen) {
  check_arm<3>(models::iiwa14<3>(), models::iiwa14_minor_mask<3>(), 17, "iiwa14");
  const MinorMask<7, 3> mask = models::iiwa14_minor_mask<3>();
  for (int c = 0; c < mask.kCount; ++c) {
    const auto& s = Subsets<7, 3>::kAll[c];
    const bool structural =
        (s == std::array<int, 3>{0, 1, 2}) || (s == std::array<int, 3>{2, 3, 4}) || s[2] == 6;
    EXPECT_EQ(mask.kept[c], !structural) << c;
  }
}

TEST(StructuralZeros, IiwaPoseTaskLeavesOutOnlyTheMinorWithoutJointFour) {
  check_arm<6>(models::iiwa14<6>(), models::iiwa14_minor_mask<6>(), 1, "iiwa14");
  const MinorMask<7, 6> mask = models::iiwa14_minor_mask<6>();
  // Subset c of C(7, 6) is "every joint but 6 - c" (lexicographic): joint 4 (index 3) is c = 3.
  for (int c = 0; c < 7; ++c) EXPECT_EQ(mask.kept[c], c != 3) << c;
  EXPECT_EQ((Subsets<7, 6>::kAll[3]), (std::array<int, 6>{0, 1, 2, 4, 5, 6}));
}

// At the ready pose the Panda is planar: the 6 x 6 minors without joints 2, 4, 6 (c = 5, 3, 1) vanish
// there, yet they are kept (zero at one pose is what the measure must steer away from), and the
// measure H is then ~0 while J has full rank.
TEST(StructuralZeros, AMinorZeroOnlyAtSomePosesStaysIn) {
  const auto arm = models::panda<6>();
  const Vec<double, 7> q = models::panda_ready_pose<double>();
  const Mat<double, 6, 7> J = ref_jacobian<6>(arm.chain, q);
  const auto d = minors<double, 6, 7>(J);
  double L = 0;
  for (int j = 0; j < 7; ++j) L = std::max(L, J.col(j).norm());
  const double L6 = std::pow(L, 6);
  for (int c : {1, 3, 5}) {
    EXPECT_LT(std::abs(d[c]) / L6, 1e-14) << "minor without joint " << 7 - c;
    EXPECT_TRUE(arm.minor_mask().kept[c]) << "minor without joint " << 7 - c << " must stay in";
  }
  for (int c : {0, 2, 4, 6})
    EXPECT_GT(std::abs(d[c]) / L6, 1e-5) << "minor without joint " << 7 - c;
  const double det_JJt = Mat<double, 6, 6>(J * J.transpose()).determinant();
  EXPECT_NEAR(det_JJt, 6.4e-3, 0.1e-3);  // ARMS.md
  EXPECT_LT((minor_measure<double, 7, 7, 6>(d, arm.minor_mask())), 1e-6 * L6);
  // ... and a small step away from it brings all seven back.
  Vec<double, 7> q2 = q;
  q2[2] += 0.3;
  q2[4] += 0.3;
  const auto d2 = minors<double, 6, 7>(ref_jacobian<6>(arm.chain, q2));
  for (int c = 0; c < 7; ++c) EXPECT_GT(std::abs(d2[c]) / L6, 1e-6) << c;
  RecordProperty("ready_pose_minors_2_4_6",
                 sci(std::abs(d[5])) + " " + sci(std::abs(d[3])) + " " + sci(std::abs(d[1])));
  RecordProperty("ready_pose_det_JJt", sci(det_JJt));
}

// On the iiwa (M = 6) the plain product of all 7 minors, Eq. (7) without a mask, is ~0 at every pose
// (the minor without joint 4 is), while H over the 6 kept minors is not.
TEST(StructuralZeros, KeptMinorsGiveANonZeroMeasureWhereThePlainProductIsZero) {
  const auto arm = models::iiwa14<6>();
  std::mt19937 rng(31u);
  double worst_plain = 0, smallest_kept = 1;
  for (int t = 0; t < 64; ++t) {
    const Vec<double, 7> q = random_pose<7>(arm.chain, rng);
    const Mat<double, 6, 7> J = ref_jacobian<6>(arm.chain, q);
    double L = 0;
    for (int j = 0; j < 7; ++j) L = std::max(L, J.col(j).norm());
    const double L6 = std::pow(L, 6);
    const auto all = minors<double, 6, 7>(J);
    double plain = 1;  // prod_c |minor_c| / L^6, every minor
    for (int c = 0; c < 7; ++c) plain *= std::abs(all[c]) / L6;
    const double H =
        minor_measure<double, 7, 7, 6>(minors<double, 6, 7>(J, arm.minor_mask()), arm.minor_mask());
    EXPECT_LT(plain, 1e-20) << "trial " << t;
    EXPECT_GT(H / L6, 1e-8) << "trial " << t;
    EXPECT_EQ(arm.minor_mask().kept_count(), 6);
    worst_plain = std::max(worst_plain, plain);
    smallest_kept = std::min(smallest_kept, H / L6);
  }
  RecordProperty("largest_plain_product_over_L42", sci(worst_plain));
  RecordProperty("smallest_H_over_L6", sci(smallest_kept));
}

}  // namespace
}  // namespace minorctl::test
