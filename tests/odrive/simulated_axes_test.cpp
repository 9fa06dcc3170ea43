// odrive::SimulatedAxes, the plant's side of ODrive: joint units through each joint's gearing
// (computed here from the definition: motor turns = sign * ratio * joint rad / 2 pi), the lockstep
// trigger, and which joints are held.
#include "minorctl/odrive/simulated_axes.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

namespace {

using namespace minorctl;
using namespace minorctl::odrive;

template <typename M>
can::Frame frame(const M& m) {
  can::Frame f;
  EXPECT_EQ(encode(m, f), Status::kOk);
  return f;
}

struct Bench {
  SimulatedAxes<> axes;
  can::Outbox<64> out;
  Bench() {
    EXPECT_TRUE(axes.add(SimulatedAxisConfig{1, 0, 0, 0}, Gearing<double>{9.0, 1}));
    EXPECT_TRUE(axes.add(SimulatedAxisConfig{2, 0, 0, 0}, Gearing<double>{6.0, -1}));
    axes.boot(0, out);
    out.clear();
  }
  void closed_loop(std::uint8_t node) {
    axes.on_frame(
        frame(SetControllerMode{node, control_mode::kTorqueControl, input_mode::kPassthrough}), 0,
        out);
    axes.on_frame(frame(SetAxisState{node, axis_state::kClosedLoopControl}), 0, out);
  }
};

TEST(SimulatedAxes, JointTorqueIsTheMotorTorqueThroughTheGear) {
  Bench b;
  b.closed_loop(1);
  b.closed_loop(2);
  b.axes.on_frame(frame(SetInputTorque{1, 1.5f}), 0, b.out);
  b.axes.on_frame(frame(SetInputTorque{2, 2.0f}), 0, b.out);
  Eigen::Vector2d tau;
  b.axes.torques_Nm(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.0, 0.0), tau);
  EXPECT_DOUBLE_EQ(tau[0], 1.5 * 9.0);
  EXPECT_DOUBLE_EQ(tau[1], -2.0 * 6.0);
  EXPECT_EQ(b.axes.braked_mask(), 0u);
}

TEST(SimulatedAxes, FeedbackIsInMotorTurnsThroughTheGear) {
  Bench b;
  b.closed_loop(1);
  b.closed_loop(2);
  b.out.clear();
  b.axes.send_feedback(Eigen::Vector2d(M_PI, M_PI / 2), Eigen::Vector2d(2 * M_PI, -M_PI), b.out);
  ASSERT_EQ(b.out.size(), 2u);
  EncoderEstimates e;
  ASSERT_EQ(decode(b.out[0], e), Status::kOk);
  EXPECT_EQ(e.node, 1);
  EXPECT_FLOAT_EQ(e.position_turn, 4.5f);    // half a joint turn through 9:1
  EXPECT_FLOAT_EQ(e.velocity_turnps, 9.0f);  // one joint turn per second
  ASSERT_EQ(decode(b.out[1], e), Status::kOk);
  EXPECT_FLOAT_EQ(e.position_turn, -1.5f);  // a quarter joint turn through 6:1, reversed
  EXPECT_FLOAT_EQ(e.velocity_turnps, 3.0f);
}

TEST(SimulatedAxes, LockstepStepsOnceEveryAxisInClosedLoopHoldsACommand) {
  Bench b;
  EXPECT_FALSE(b.axes.all_commanded());  // nothing in closed loop: nothing to step for
  EXPECT_EQ(b.axes.braked_mask(), 0b11u);
  b.closed_loop(1);
  EXPECT_TRUE(b.axes[0].wants_first_feedback());
  b.out.clear();
  b.axes.send_first_feedback(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.0, 0.0), b.out);
  ASSERT_EQ(b.out.size(), 1u);  // only the axis that entered closed loop
  EXPECT_EQ(b.out[0].id, (1u << 5) | 0x09u);
  b.out.clear();
  b.axes.send_first_feedback(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.0, 0.0), b.out);
  EXPECT_EQ(b.out.size(), 0u);  // and once
  EXPECT_FALSE(b.axes.all_commanded());
  b.axes.on_frame(frame(SetInputTorque{1, 0.5f}), 0, b.out);
  EXPECT_TRUE(b.axes.all_commanded());  // axis 2 is idle: only axis 1 counts
  EXPECT_EQ(b.axes.braked_mask(), 0b10u);
  b.closed_loop(2);
  EXPECT_FALSE(b.axes.all_commanded());
  b.axes.on_frame(frame(SetInputTorque{2, 0.5f}), 0, b.out);
  EXPECT_TRUE(b.axes.all_commanded());
  b.axes.send_feedback(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.0, 0.0), b.out);
  EXPECT_FALSE(b.axes.all_commanded());
}

TEST(SimulatedAxes, RefusesABadGearing) {
  SimulatedAxes<> axes;
  EXPECT_FALSE(axes.add(SimulatedAxisConfig{1, 0, 0, 0}, Gearing<double>{0.0, 1}));
  EXPECT_FALSE(axes.add(SimulatedAxisConfig{1, 0, 0, 0}, Gearing<double>{2.0, 0}));
  EXPECT_EQ(axes.size(), 0u);
}

}  // namespace
