// mit/ranges.hpp: the presets against DRIVES.md's table, and the validation.
#include <gtest/gtest.h>

#include <limits>

#include "minorctl/mit/ranges.hpp"

namespace {

using namespace minorctl::mit;

// DRIVES.md "MIT mode" (from neurobionics/TMotorCANControl mit_can.py): p +-12.5 rad, kp 0..500,
// kd 0..5 for all; v max 50 rad/s; t max 18 / 15 / 25 N m.
TEST(MitRanges, PresetsMatchTheDrivesTable) {
  struct Row {
    Ranges r;
    float v, t;
  };
  for (const Row& row :
       {Row{kAk80_9, 50.0f, 18.0f}, Row{kAk60_6, 50.0f, 15.0f}, Row{kAk70_10, 50.0f, 25.0f}}) {
    EXPECT_EQ(row.r.p_max_rad, 12.5f);
    EXPECT_EQ(row.r.v_max_radps, row.v);
    EXPECT_EQ(row.r.t_max_Nm, row.t);
    EXPECT_EQ(row.r.kp_max_Nm_per_rad, 500.0f);
    EXPECT_EQ(row.r.kd_max_Nm_s_per_rad, 5.0f);
    EXPECT_EQ(validate(row.r), Status::kOk);
  }
  EXPECT_EQ(kKpMin, 0.0f);
  EXPECT_EQ(kKdMin, 0.0f);
}

TEST(MitRanges, RefusesNonPositiveOrNonFiniteBounds) {
  const float bad[] = {0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN(),
                       std::numeric_limits<float>::infinity()};
  for (int field = 0; field < 5; ++field) {
    for (const float b : bad) {
      Ranges r = kAk80_9;
      float* f[] = {&r.p_max_rad, &r.v_max_radps, &r.t_max_Nm, &r.kp_max_Nm_per_rad,
                    &r.kd_max_Nm_s_per_rad};
      *f[field] = b;
      EXPECT_EQ(validate(r), Status::kBadRanges) << field << " " << b;
    }
  }
}

TEST(MitRanges, ValidatesAtCompileTime) {
  static_assert(validate(kAk70_10) == Status::kOk);
  static_assert(validate(Ranges{12.5f, 0.0f, 1.0f, 1.0f, 1.0f}) == Status::kBadRanges);
  SUCCEED();
}

}  // namespace
