#pragma once
// sin and cos usable in constant expressions (std::sin is not constexpr in C++20), so that a
// model written as URDF-style xyz + rpy or as modified DH parameters can be a constexpr value.
// Only for building models: the control loop uses std::sin and std::cos. Accurate to a few ulp
// for |x| up to a few hundred radians: reduction to [-pi/4, pi/4] by quadrant, then the Taylor
// series to degree 23 (remainder below 1e-25 there).
namespace minorctl::constexpr_trig {

inline constexpr double kPi = 3.14159265358979323846264338327950288;

struct SinCos {
  double s = 0;
  double c = 1;
};

constexpr SinCos sin_cos(double x) {
  const double half_pi = kPi / 2;
  const double t = x / half_pi;
  long long k = static_cast<long long>(t >= 0 ? t + 0.5 : t - 0.5);  // nearest quadrant
  // Cody-Waite reduction: pi/2 = hi + lo with hi of 30 significant bits, so k hi and x - k hi are exact.
  const double r = (x - static_cast<double>(k) * 1.570796325802803) -
                   static_cast<double>(k) * 9.920935796805404e-10;
  // Taylor series of sin r and cos r.
  double s = 0, c = 0, term_s = r, term_c = 1;
  for (int n = 1; n <= 23; n += 2) {
    s += term_s;
    c += term_c;
    term_s *= -r * r / static_cast<double>((n + 1) * (n + 2));
    term_c *= -r * r / static_cast<double>(n * (n + 1));
  }
  const int q = static_cast<int>(((k % 4) + 4) % 4);
  switch (q) {
    case 0: return {s, c};
    case 1: return {c, -s};
    case 2: return {-s, -c};
    default: return {-c, s};
  }
}

constexpr double sin(double x) { return sin_cos(x).s; }
constexpr double cos(double x) { return sin_cos(x).c; }

}  // namespace minorctl::constexpr_trig
