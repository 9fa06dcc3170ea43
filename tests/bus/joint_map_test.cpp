// bus::JointMap: the joints of an arm spread over buses, and the gather / scatter through it.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "minorctl/bus/joint_map.hpp"

namespace {

using namespace minorctl;
using Map = bus::JointMap<8, 4, 3>;
using bus::JointMapStatus;

JointMapStatus assign(Map& m, std::vector<std::uint8_t> buses) {
  return m.assign(std::span<const std::uint8_t>(buses));
}

TEST(JointMap, EachBusKeepsTheArmsOrderOfItsJoints) {
  Map m;
  ASSERT_EQ(assign(m, {1, 0, 1, 0, 2}), JointMapStatus::kOk);
  EXPECT_EQ(m.joints(), 5u);
  EXPECT_EQ(m.buses(), 3u);
  EXPECT_EQ(m.joints_on(0), 2u);
  EXPECT_EQ(m.joints_on(1), 2u);
  EXPECT_EQ(m.joints_on(2), 1u);
  // Bus 0 serves joints 1 and 3, bus 1 joints 0 and 2, bus 2 joint 4.
  EXPECT_EQ(m.joint(0, 0), 1u);
  EXPECT_EQ(m.joint(0, 1), 3u);
  EXPECT_EQ(m.joint(1, 0), 0u);
  EXPECT_EQ(m.joint(1, 1), 2u);
  EXPECT_EQ(m.joint(2, 0), 4u);
  for (std::size_t j = 0; j < m.joints(); ++j)
    EXPECT_EQ(m.joint(m.bus_of(j), m.local(j)), j) << "joint " << j;
}

TEST(JointMap, GatherThenScatterGivesTheArmVectorBack) {
  Map m;
  ASSERT_EQ(assign(m, {1, 0, 1, 0, 2}), JointMapStatus::kOk);
  Eigen::Matrix<double, 5, 1> arm;
  arm << 10, 11, 12, 13, 14;
  Eigen::Matrix<double, 5, 1> back = Eigen::Matrix<double, 5, 1>::Constant(-1);
  for (std::size_t b = 0; b < m.buses(); ++b) {
    Eigen::Matrix<double, 5, 1> on_bus = Eigen::Matrix<double, 5, 1>::Zero();
    m.gather(b, arm, on_bus);
    for (std::size_t l = 0; l < m.joints_on(b); ++l)
      EXPECT_EQ(on_bus[static_cast<int>(l)], 10.0 + static_cast<double>(m.joint(b, l)));
    m.scatter(b, on_bus, back);
  }
  EXPECT_EQ(back, arm);
}

TEST(JointMap, ABusMaskBecomesAMaskOverTheArmsJoints) {
  Map m;
  ASSERT_EQ(assign(m, {1, 0, 1, 0, 2}), JointMapStatus::kOk);
  EXPECT_EQ(m.arm_mask(0, 0b10), 1u << 3);
  EXPECT_EQ(m.arm_mask(1, 0b11), (1u << 0) | (1u << 2));
  EXPECT_EQ(m.arm_mask(2, 0b1), 1u << 4);
  EXPECT_EQ(m.arm_mask(2, 0b10), 0u);  // beyond the bus's joints: nothing
}

TEST(JointMap, RefusesWhatCannotBeServed) {
  Map m;
  EXPECT_EQ(assign(m, {0, 4}), JointMapStatus::kBusOutOfRange);
  EXPECT_EQ(assign(m, {0, 2}), JointMapStatus::kBusWithoutJoints);  // bus 1 left empty
  EXPECT_EQ(assign(m, {1, 1}), JointMapStatus::kBusWithoutJoints);  // bus 0 left empty
  EXPECT_EQ(assign(m, {0, 0, 0, 0}), JointMapStatus::kTooManyOnOneBus);
  EXPECT_EQ(assign(m, {0, 0, 0, 1, 1, 1, 2, 2, 2}), JointMapStatus::kTooManyJoints);
  EXPECT_EQ(m.joints(), 0u);  // a refused map serves nothing
  EXPECT_EQ(m.assign_single(9), JointMapStatus::kTooManyJoints);
  EXPECT_EQ(m.assign_single(3), JointMapStatus::kOk);
  EXPECT_EQ(m.buses(), 1u);
  EXPECT_EQ(m.joints_on(0), 3u);
}

}  // namespace
