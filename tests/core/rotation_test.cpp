// rotation.hpp (rotation vectors and the orientation error of the pose task), transform.hpp's
// constructors and constexpr_trig.hpp, against Eigen's AngleAxis and quaternions and std::sin/cos.
#include "minorctl/core/spatial/rotation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <utility>

#include "core_test_support.hpp"
#include "minorctl/core/spatial/constexpr_trig.hpp"
#include "minorctl/core/spatial/transform.hpp"
#include "minorctl/models/panda.hpp"

namespace minorctl::test {
namespace {

// ---- Usable in constant expressions ----
namespace ct = constexpr_trig;
static_assert(ct::sin(0.0) == 0.0 && ct::cos(0.0) == 1.0);
static_assert(ct::sin(0.5) > 0.4794255386 && ct::sin(0.5) < 0.4794255387);
static_assert(ct::cos(1.0) > 0.5403023058 && ct::cos(1.0) < 0.5403023059);
static_assert(ct::sin(-ct::kPi / 2) == -1.0 && ct::cos(ct::kPi) == -1.0);
static_assert(ct::sin_cos(7.0).s > 0.6569865987 && ct::sin_cos(7.0).s < 0.6569865988);
static_assert(Transform3<double>::from_mdh(0.1, ct::kPi / 2, 0.3).p[1] < -0.2999999999);
static_assert(Transform3<double>::from_xyz_rpy(1, 2, 3, 0, 0, ct::kPi / 2).R[1] == -1.0);
// A whole model is a constant expression.
constexpr SerialChain<7, double> kPanda = models::panda_chain<double>();
static_assert(kPanda.joints[0].origin.p[2] == 0.333 && kPanda.tool.p[2] == 0.107);
static_assert(kPanda.joints[3].origin.R[4] < 1e-15 &&
              kPanda.joints[3].origin.R[4] > -1e-15);  // cos(pi/2)

Eigen::Matrix3d rot(const Eigen::Vector3d& r) {
  return r.norm() > 0 ? Eigen::Matrix3d(Eigen::AngleAxisd(r.norm(), r.normalized()))
                      : Eigen::Matrix3d::Identity();
}

Eigen::Vector3d random_unit(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  return Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
}

// ---- constexpr_trig against the C library ----

// Over [-10, 10]: the absolute error is a few ulp of 1 (|sin|, |cos| <= 1) and, where the result is
// not small (|value| >= 1/16), a few ulp of the value itself. Then the same over [-300, 300] (the
// header's "accurate to a few ulp for |x| up to a few hundred radians"). Errors are in units of
// eps |value| (eps = 2.2e-16; 1 ulp of a value in [0.5, 1) is eps / 2).
struct TrigErrors {
  double abs_eps = 0;  // max |error| / eps
  double rel_eps = 0;  // max |error| / (eps |value|) where |value| >= 1/16
};
TrigErrors trig_errors(double lo, double hi, int n) {
  const double eps = std::numeric_limits<double>::epsilon();
  TrigErrors e;
  for (int i = 0; i < n; ++i) {
    const double x = lo + (hi - lo) * i / (n - 1);
    const auto sc = ct::sin_cos(x);
    const std::pair<double, double> pairs[2] = {{sc.s, std::sin(x)}, {sc.c, std::cos(x)}};
    for (const auto& [got, ref] : pairs) {
      const double err = std::abs(got - ref);
      e.abs_eps = std::max(e.abs_eps, err / eps);
      if (std::abs(ref) >= 1.0 / 16) e.rel_eps = std::max(e.rel_eps, err / (eps * std::abs(ref)));
    }
  }
  return e;
}

TEST(ConstexprTrig, SinAndCosMatchTheCLibraryToAFewUlp) {
  const TrigErrors near = trig_errors(-10.0, 10.0, 200001);
  EXPECT_LE(near.abs_eps, 2.0);
  EXPECT_LE(near.rel_eps, 4.0);
  const TrigErrors wide = trig_errors(-300.0, 300.0, 200001);
  EXPECT_LE(wide.abs_eps, 2.0);
  EXPECT_LE(wide.rel_eps, 4.0);
  for (double x : {-7.5, -1.0, 0.0, 0.3, 2.0, 9.9}) {
    EXPECT_EQ(ct::sin(x), ct::sin_cos(x).s);
    EXPECT_EQ(ct::cos(x), ct::sin_cos(x).c);
  }
  std::printf(
      "constexpr_trig vs std: [-10, 10] abs %.2f eps, rel %.2f eps; [-300, 300] abs %.2f eps, rel "
      "%.2f eps\n",
      near.abs_eps, near.rel_eps, wide.abs_eps, wide.rel_eps);
  RecordProperty("max_abs_error_eps_10", sci(near.abs_eps));
  RecordProperty("max_rel_error_eps_10", sci(near.rel_eps));
  RecordProperty("max_abs_error_eps_300", sci(wide.abs_eps));
  RecordProperty("max_rel_error_eps_300", sci(wide.rel_eps));
}

// ---- Rotation vectors ----

TEST(RotationVector, RoundTripsAtGenericSmallAndNearPiAngles) {
  std::mt19937 rng(1u);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst_generic = 0, worst_small = 0, worst_pi = 0;
  for (int t = 0; t < 2000; ++t) {
    const Eigen::Vector3d axis = random_unit(rng);
    // Generic angles in (0, pi).
    const Eigen::Vector3d r = (0.01 + 3.1 * u(rng)) * axis;
    const Eigen::Matrix3d R = rot(r);
    const Vec<double, 3> back = rotation_vector<double>(R);
    EXPECT_TRUE(near_matrix(back, r, 1e-13)) << r.transpose();
    EXPECT_TRUE(near_matrix(rotation_from_vector<double>(r), R, 1e-15));
    worst_generic = std::max(worst_generic, max_abs(Eigen::Vector3d(back - r)));

    // Small angles: 1e-9 rad and below, relative accuracy kept.
    const double small = std::pow(10.0, -9.0 - 6.0 * u(rng));
    const Eigen::Vector3d rs = small * axis;
    const Vec<double, 3> bs = rotation_vector<double>(rot(rs));
    EXPECT_LE((bs - rs).norm(), 1e-6 * small + 1e-16) << small;
    EXPECT_TRUE(near_matrix(rotation_from_vector<double>(rs), rot(rs), 1e-16));
    worst_small = std::max(worst_small, (bs - rs).norm() / small);

    // Near pi: the angle is pi - delta; the returned vector has |r| <= pi and gives the same R
    // (at pi itself r and -r are the same rotation).
    const double delta = std::pow(10.0, -1.0 - 9.0 * u(rng));
    const Eigen::Vector3d rp = (M_PI - delta) * axis;
    const Eigen::Matrix3d Rp = rot(rp);
    const Vec<double, 3> bp = rotation_vector<double>(Rp);
    EXPECT_LE(bp.norm(), M_PI + 1e-15);
    EXPECT_TRUE(near_matrix(rot(bp), Rp, 1e-14)) << delta;
    // Away from pi by more than rounding, the vector itself is recovered (to the matrix's own
    // resolution of the axis, ~eps / delta).
    if (delta > 1e-6) {
      EXPECT_LE((bp - rp).norm(), 1e-15 / delta + 1e-14) << delta;
    }
    worst_pi = std::max(worst_pi, max_abs(Eigen::Matrix3d(rot(bp) - Rp)));
  }
  // Exactly pi about each axis and the identity.
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d rp = M_PI * Eigen::Vector3d::Unit(k);
    const Vec<double, 3> bp = rotation_vector<double>(rot(rp));
    EXPECT_NEAR(bp.norm(), M_PI, 1e-15);
    EXPECT_TRUE(near_matrix(rot(bp), rot(rp), 1e-15));
  }
  EXPECT_TRUE(rotation_vector<double>(Eigen::Matrix3d::Identity()).isZero(0.0));
  EXPECT_TRUE(rotation_from_vector<double>(Vec<double, 3>::Zero()).isIdentity(0.0));
  RecordProperty("max_error_generic", sci(worst_generic));
  RecordProperty("max_relative_error_small", sci(worst_small));
  RecordProperty("max_matrix_error_near_pi", sci(worst_pi));
}

TEST(RotationVector, FloatRoundTripsToFloatPrecision) {
  std::mt19937 rng(2u);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int t = 0; t < 500; ++t) {
    const Eigen::Vector3d r = (1e-6 + 3.0 * u(rng)) * random_unit(rng);
    const Eigen::Matrix3f R = rot(r).cast<float>();
    const Vec<float, 3> back = rotation_vector<float>(R);
    EXPECT_TRUE(near_matrix(back, r, 2e-6)) << r.transpose();
    EXPECT_TRUE(near_matrix(rotation_from_vector<float>(r.cast<float>()), rot(r), 1e-6));
  }
}

// ---- The orientation error ----

TEST(OrientationError, IsZeroAtEqualRotations) {
  std::mt19937 rng(3u);
  for (int t = 0; t < 200; ++t) {
    const Eigen::Matrix3d R = rot(3.0 * random_unit(rng));
    EXPECT_LE(orientation_error<double>(R, R).norm(), 1e-15);
  }
}

// R(t) = exp([w]x t) R0 has the constant angular velocity w (base frame), so the error between
// R(t) and R0 is its integral w t, up to an angle of pi.
TEST(OrientationError, IsTheIntegralOfAConstantAngularVelocity) {
  std::mt19937 rng(4u);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0;
  for (int t = 0; t < 200; ++t) {
    const Eigen::Matrix3d R0 = rot(3.0 * random_unit(rng));
    const Eigen::Vector3d w = (0.1 + 2.0 * u(rng)) * random_unit(rng);
    for (double time = 0.01; time * w.norm() < 3.1; time *= 1.7) {
      const Eigen::Matrix3d Rt = rot(w * time) * R0;
      const Vec<double, 3> e = orientation_error<double>(Rt, R0);
      EXPECT_TRUE(near_matrix(e, w * time, 1e-13)) << time;
      worst = std::max(worst, max_abs(Eigen::Vector3d(e - w * time)));
      // And the other way round: the error to go back is -w t.
      EXPECT_TRUE(near_matrix(orientation_error<double>(R0, Rt), -w * time, 1e-13));
    }
  }
  RecordProperty("max_abs_error_rad", sci(worst));
}

// Siciliano's small-error form e = 1/2 (n x n_d + s x s_d + a x a_d) (n, s, a the columns of R):
// exactly sin(angle) times the axis of R_d R^T, so equal to log(R_d R^T) to third order in the angle.
TEST(OrientationError, SmallErrorsEqualTheHalfCrossProductForm) {
  std::mt19937 rng(5u);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int t = 0; t < 500; ++t) {
    const Eigen::Matrix3d R = rot(3.0 * random_unit(rng));
    const double angle = (t < 250) ? 1e-4 * u(rng) : 0.5 * u(rng);
    const Eigen::Vector3d delta = angle * random_unit(rng);
    const Eigen::Matrix3d Rd = rot(delta) * R;
    const Vec<double, 3> e = orientation_error<double>(Rd, R);
    Eigen::Vector3d half = Eigen::Vector3d::Zero();
    for (int c = 0; c < 3; ++c)
      half += 0.5 * Eigen::Vector3d(R.col(c)).cross(Eigen::Vector3d(Rd.col(c)));
    EXPECT_TRUE(near_matrix(e, delta, 1e-14));
    // sin(angle) axis exactly; |angle - sin(angle)| <= angle^3 / 6.
    const Eigen::Vector3d sin_axis =
        angle > 0 ? Eigen::Vector3d(std::sin(angle) * delta / angle) : delta;
    EXPECT_TRUE(near_matrix(half, sin_axis, 1e-15));
    EXPECT_LE((half - e).norm(), angle * angle * angle / 6 + 1e-15);
  }
}

// ---- Transform3's constructors against Eigen ----

TEST(Transform3, XyzRpyAndModifiedDhMatchEigensCompositions) {
  std::mt19937 rng(6u);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  for (int t = 0; t < 500; ++t) {
    const double x = u(rng), y = u(rng), z = u(rng), roll = u(rng), pitch = u(rng), yaw = u(rng);
    const auto T = Transform3<double>::from_xyz_rpy(x, y, z, roll, pitch, yaw);
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    EXPECT_TRUE(near_matrix(T.rotation(), R, 1e-15));
    EXPECT_TRUE(near_matrix(T.translation(), Eigen::Vector3d(x, y, z), 0.0));

    // MDH: Rot_x(alpha) Trans_x(a) Rot_z(theta) Trans_z(d) = origin * Rot_z(theta).
    const double a = u(rng), alpha = u(rng), d = u(rng), theta = u(rng);
    const auto D = Transform3<double>::from_mdh(a, alpha, d);
    const Eigen::Isometry3d ref =
        Eigen::Isometry3d(Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX())) *
        Eigen::Translation3d(a, 0, 0) * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()) *
        Eigen::Translation3d(0, 0, d);
    Eigen::Isometry3d got = Eigen::Isometry3d::Identity();
    got.linear() = D.rotation();
    got.translation() = D.translation();
    got = got * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ());
    EXPECT_TRUE(near_matrix(got.matrix(), ref.matrix(), 1e-14));
  }
}

}  // namespace
}  // namespace minorctl::test
