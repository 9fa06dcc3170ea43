#pragma once
// The scaling ranges of one MIT-mode motor. Position, velocity and torque are symmetric (-max..max),
// the gains start at zero, as the firmware's P_MIN = -P_MAX etc. They are per model and per
// firmware version (DRIVES.md "MIT mode"), so they are configuration; the presets below are from
// neurobionics/TMotorCANControl `src/TMotorCANControl/mit_can.py`.
#include "minorctl/mit/status.hpp"

namespace minorctl::mit {

struct Ranges {
  float p_max_rad = 12.5f;
  float v_max_radps = 50.0f;
  float t_max_Nm = 18.0f;
  float kp_max_Nm_per_rad = 500.0f;  // kp from 0
  float kd_max_Nm_s_per_rad = 5.0f;  // kd from 0
};

inline constexpr float kKpMin = 0.0f;
inline constexpr float kKdMin = 0.0f;

inline constexpr Ranges kAk80_9{12.5f, 50.0f, 18.0f, 500.0f, 5.0f};
inline constexpr Ranges kAk60_6{12.5f, 50.0f, 15.0f, 500.0f, 5.0f};
inline constexpr Ranges kAk70_10{12.5f, 50.0f, 25.0f, 500.0f, 5.0f};

// Every bound finite and positive (a zero span would divide by zero in the scaling).
constexpr Status validate(const Ranges& r) {
  for (const float m :
       {r.p_max_rad, r.v_max_radps, r.t_max_Nm, r.kp_max_Nm_per_rad, r.kd_max_Nm_s_per_rad}) {
    if (!(m > 0.0f) || !(m <= 3.4e38f))
      return Status::kBadRanges;  // NaN fails both, infinity the second
  }
  return Status::kOk;
}

}  // namespace minorctl::mit
