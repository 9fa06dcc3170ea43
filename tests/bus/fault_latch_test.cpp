// bus::FaultLatch: the first fault stays, whichever way it came; one raised through the seam is
// reported as raised, while the protocol records its own stand-in for it.
#include <gtest/gtest.h>

#include "minorctl/bus/fault_latch.hpp"

namespace minorctl::test_latch {

// A protocol's own vocabulary, as small as can be.
struct Info {
  int code = 0;
  std::uint8_t node = 0;
  constexpr bool operator==(const Info&) const = default;
};
bus::DriveFault to_drive_fault(const Info& i) {
  return bus::DriveFault{i.code == 0 ? bus::FaultKind::kNone : bus::FaultKind::kFeedbackLost,
                         bus::Protocol::kCia402,
                         i.node,
                         0,
                         static_cast<std::uint32_t>(i.code),
                         0,
                         "own"};
}

namespace {

TEST(FaultLatch, TheFirstOwnFaultStaysAndIsReportedInNeutralTerms) {
  bus::FaultLatch<Info> l;
  EXPECT_FALSE(l.faulted());
  EXPECT_EQ(l.drive_fault().kind, bus::FaultKind::kNone);
  EXPECT_TRUE(l.latch(Info{7, 3}));
  EXPECT_FALSE(l.latch(Info{9, 4}));
  EXPECT_FALSE(l.latch(
      bus::DriveFault{bus::FaultKind::kController, bus::Protocol::kMit, 5, 0, 0, 0, "later"},
      Info{1, 5}));
  EXPECT_TRUE(l.faulted());
  EXPECT_EQ(l.own(), (Info{7, 3}));
  EXPECT_EQ(l.drive_fault().node, 3);
  EXPECT_EQ(l.drive_fault().code, 7u);
  EXPECT_STREQ(l.drive_fault().what, "own");
}

TEST(FaultLatch, ASeamFaultIsReportedAsRaisedWithTheProtocolsStandIn) {
  bus::FaultLatch<Info> l;
  const bus::DriveFault raised{bus::FaultKind::kEnableFailed, bus::Protocol::kODrive, 0, 0, 0, 42,
                               "drives not enabled"};
  EXPECT_TRUE(l.latch(raised, Info{5, 0}));
  EXPECT_FALSE(l.latch(Info{9, 4}));
  EXPECT_EQ(l.own(), (Info{5, 0}));
  EXPECT_EQ(l.drive_fault().kind, bus::FaultKind::kEnableFailed);
  EXPECT_EQ(l.drive_fault().detail, 42u);
  EXPECT_STREQ(l.drive_fault().what, "drives not enabled");
}

TEST(FaultLatch, ASeamFaultOfKindNoneIsNoFault) {
  bus::FaultLatch<Info> l;
  EXPECT_FALSE(l.latch(bus::DriveFault{}, Info{5, 0}));
  EXPECT_FALSE(l.faulted());
  EXPECT_TRUE(l.latch(Info{2, 1}));
}

}  // namespace
}  // namespace minorctl::test_latch
