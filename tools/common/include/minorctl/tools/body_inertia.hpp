#pragma once
// A rigid body's mass, centre of mass and inertia, and the sum of two of them: how a URDF's welded
// links become one moving link (urdf/urdf_chain.cpp) and how a payload joins the last link of a
// plant's model (engine/own_engine.hpp).
#include "minorctl/core/types.hpp"

namespace minorctl::tools {

struct BodyInertia {
  double mass_kg = 0;
  Vec<double, 3> com_m = Vec<double, 3>::Zero();               // in the body's frame
  Mat<double, 3, 3> inertia_kgm2 = Mat<double, 3, 3>::Zero();  // about the com, the frame's axes
};

// b, given in a frame reached from a's frame by (R, p), added to a: the parallel-axis theorem
// about the common centre of mass. A zero total mass returns a.
inline BodyInertia combined(const BodyInertia& a, const BodyInertia& b_local,
                            const Mat<double, 3, 3>& R, const Vec<double, 3>& p) {
  using M3 = Mat<double, 3, 3>;
  BodyInertia b;
  b.mass_kg = b_local.mass_kg;
  b.com_m = p + R * b_local.com_m;
  b.inertia_kgm2 = R * b_local.inertia_kgm2 * R.transpose();
  const double m = a.mass_kg + b.mass_kg;
  if (!(m > 0)) return a;
  BodyInertia out;
  out.mass_kg = m;
  out.com_m = (a.mass_kg * a.com_m + b.mass_kg * b.com_m) / m;
  auto shifted = [&out](const BodyInertia& x) {
    const Vec<double, 3> d = x.com_m - out.com_m;
    return M3(x.inertia_kgm2 + x.mass_kg * (d.squaredNorm() * M3::Identity() - d * d.transpose()));
  };
  out.inertia_kgm2 = shifted(a) + shifted(b);
  return out;
}

}  // namespace minorctl::tools
