// tools::DriveFlags: the interfaces, the bus of each joint and the node ids, as minorctl-ctrl and
// minorctl-plant parse them from the command line.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "minorctl/tools/drive_flags.hpp"

namespace {

using minorctl::tools::DriveFlags;

// Parses args into flags and builds them for 3 joints; the error, or "" on success.
std::string parse(DriveFlags& f, std::vector<std::string> args, std::size_t joints = 3) {
  CLI::App app;
  f.add_to(app);
  args.insert(args.begin(), "prog");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    return std::string("parse: ") + e.what();
  }
  std::string error;
  return f.build(joints, error) ? "" : error;
}

TEST(DriveFlags, OneInterfaceServesEveryJoint) {
  DriveFlags f;
  ASSERT_EQ(parse(f, {}), "");
  EXPECT_EQ(f.ifaces, std::vector<std::string>{"vcan0"});
  EXPECT_EQ(f.map.buses(), 1u);
  EXPECT_EQ(f.joints_on(0), (std::vector<std::size_t>{0, 1, 2}));
}

TEST(DriveFlags, WithoutBusesTheJointsAreSplitInOrder) {
  DriveFlags f;
  ASSERT_EQ(parse(f, {"--iface", "vcan0,vcan1"}), "");
  EXPECT_EQ(f.joints_on(0), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(f.joints_on(1), (std::vector<std::size_t>{2}));
  DriveFlags g;
  ASSERT_EQ(parse(g, {"--iface", "a,b,c"}), "");
  for (std::size_t b = 0; b < 3; ++b) EXPECT_EQ(g.joints_on(b), std::vector<std::size_t>{b});
}

TEST(DriveFlags, SevenJointsOnFourBusesDefaultToNodesOneToSeven) {
  DriveFlags f;
  ASSERT_EQ(parse(f, {"--iface", "a,b,c,d"}, 7), "");
  EXPECT_EQ(f.node_ids, (std::vector<int>{1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(f.joints_on(0), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(f.joints_on(1), (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(f.joints_on(2), (std::vector<std::size_t>{4, 5}));
  EXPECT_EQ(f.joints_on(3), (std::vector<std::size_t>{6}));
  EXPECT_EQ(f.nodes_on(3), std::vector<int>{7});
  DriveFlags g;  // given ids are kept, and their count is checked against the joints
  EXPECT_EQ(parse(g, {"--nodes", "1,2,3"}, 7), "--nodes: 7 ids needed (one per joint), got 3");
}

TEST(DriveFlags, MitPresetsAreOneForEveryMotorOrOnePerJoint) {
  DriveFlags one;
  ASSERT_EQ(parse(one, {"--protocol", "mit", "--mit-preset", "ak60-6"}), "");
  for (std::size_t j = 0; j < 3; ++j)
    EXPECT_EQ(one.ranges_of(j).t_max_Nm, minorctl::mit::kAk60_6.t_max_Nm);
  DriveFlags each;
  ASSERT_EQ(parse(each, {"--protocol", "mit", "--mit-preset", "ak70-10,ak80-9,ak60-6"}), "");
  EXPECT_EQ(each.ranges_of(0).t_max_Nm, minorctl::mit::kAk70_10.t_max_Nm);
  EXPECT_EQ(each.ranges_of(1).t_max_Nm, minorctl::mit::kAk80_9.t_max_Nm);
  EXPECT_EQ(each.ranges_of(2).t_max_Nm, minorctl::mit::kAk60_6.t_max_Nm);
  DriveFlags over;  // --mit-ranges overrides every joint's preset
  ASSERT_EQ(parse(over, {"--protocol", "mit", "--mit-preset", "ak70-10,ak80-9,ak60-6",
                         "--mit-ranges", "12.5,50,600"}),
            "");
  for (std::size_t j = 0; j < 3; ++j) EXPECT_EQ(over.ranges_of(j).t_max_Nm, 600.0f);
  DriveFlags two;
  EXPECT_EQ(parse(two, {"--protocol", "mit", "--mit-preset", "ak80-9,ak60-6"}),
            "--mit-preset: 1 preset (every motor) or 3 (one per joint), got 2");
  DriveFlags bad;
  EXPECT_EQ(parse(bad, {"--protocol", "mit", "--mit-preset", "ak80-9,ak99,ak60-6"}),
            "--mit-preset: unknown preset 'ak99' (ak80-9|ak60-6|ak70-10)");
}

TEST(DriveFlags, BusesMapEachJointAndNodeIdsMayRepeatAcrossBuses) {
  DriveFlags f;
  ASSERT_EQ(parse(f, {"--iface", "vcan0,vcan1", "--buses", "1,0,1", "--nodes", "1,1,2"}), "");
  EXPECT_EQ(f.joints_on(0), std::vector<std::size_t>{1});
  EXPECT_EQ(f.joints_on(1), (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(f.nodes_on(1), (std::vector<int>{1, 2}));
  EXPECT_EQ(f.nodes_on(0), std::vector<int>{1});
}

TEST(DriveFlags, RefusesWhatNoBusCanServe) {
  struct Case {
    std::vector<std::string> args;
    const char* says;
  };
  const std::vector<Case> cases = {
      {{"--iface", "vcan0,vcan1", "--buses", "0,0,2"}, "not an index into --iface"},
      {{"--iface", "vcan0,vcan1", "--buses", "0,0,0"}, "an interface serves no joint"},
      {{"--iface", "vcan0,vcan1", "--buses", "0,1"}, "3 bus indices needed"},
      {{"--iface", "vcan0,vcan0"}, "vcan0 given twice"},
      {{"--iface", "a,b,c,d,e"}, "1 to 4 interfaces"},
      {{"--iface", "vcan0,vcan1", "--buses", "0,1,1", "--nodes", "1,2,2"},
       "id 2 given twice on bus 1 (vcan1)"},
      {{"--nodes", "1,2,2"}, "id 2 given twice on bus 0"},
  };
  for (const Case& c : cases) {
    DriveFlags f;
    const std::string error = parse(f, c.args);
    EXPECT_NE(error.find(c.says), std::string::npos)
        << "got '" << error << "', wanted '" << c.says << "'";
  }
}

TEST(DriveFlags, NineJointsDoNotFitOneBus) {
  DriveFlags f;
  f.node_ids = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  EXPECT_NE(parse(f, {}, 9).find("too many joints on one bus"), std::string::npos);
  DriveFlags g;
  g.node_ids = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  EXPECT_EQ(parse(g, {"--iface", "vcan0,vcan1"}, 9), "");
  EXPECT_EQ(g.joints_on(0).size(), 5u);
  EXPECT_EQ(g.joints_on(1).size(), 4u);
}

}  // namespace
