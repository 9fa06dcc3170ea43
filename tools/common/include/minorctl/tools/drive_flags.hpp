#pragma once
// The drive flags minorctl-ctrl and minorctl-plant share, so both sides of a bus are configured
// alike: the interfaces, --protocol, --nodes, and per joint its bus, the gear ratio (ODrive, MIT)
// and the MIT ranges.
//   --iface vcan0,vcan1    the CAN interfaces, one per bus (bus 0 first)
//   --buses 0,0,1          the bus of each joint, an index into --iface (default: the joints in
//                          order, split as evenly as they go: 3 joints on 2 buses is 0,0,1)
//   --protocol cia402|odrive|mit
//   --nodes 1,2,3          CiA 402 node-id, ODrive node id (1..63) or MIT motor id (1..127) per
//                          joint; unique on its bus, the same id may serve on another bus
//                          (default: 1..N, joint j on node j)
//   --gear-ratio 1,1,1     motor turns per joint turn, a negative value reverses the joint (ODrive, MIT)
//   --mit-preset ak80-9    the AK80-9, AK60-6 or AK70-10 ranges of DRIVES.md: one for every motor,
//                          or one per joint (ak80-9,ak80-9,ak60-6), or
//   --mit-ranges P,V,T     p_max [rad], v_max [rad/s], t_max [N m] of every motor (kp 0..500, kd 0..5)
#include <CLI/CLI.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "minorctl/bus/bus_group.hpp"
#include "minorctl/bus/drive_fault.hpp"
#include "minorctl/mit/ranges.hpp"

namespace minorctl::tools {

struct DriveFlags {
  std::vector<std::string> ifaces{"vcan0"};
  std::vector<int> bus_of;  // empty: split in order
  std::string protocol_name = "cia402";
  std::vector<int> node_ids;                       // empty: 1..N
  std::vector<double> gear_ratios;                 // empty: 1 for every joint
  std::vector<std::string> mit_presets{"ak80-9"};  // one for every motor, or one per joint
  std::vector<double> mit_ranges;                  // empty: the presets'; else every motor's

  // What build() derived.
  bus::Protocol protocol = bus::Protocol::kCia402;
  std::vector<mit::Ranges> joint_ranges;  // the MIT ranges of each joint's motor
  bus::BusJointMap<> map;                 // the joints of each bus

  void add_to(CLI::App& app) {
    app.add_option("--iface", ifaces, "CAN interface of each bus, comma separated (bus 0 first)")
        ->delimiter(',')
        ->capture_default_str();
    app.add_option("--buses", bus_of,
                   "bus of each joint, an index into --iface, comma separated (default: the joints "
                   "in order, "
                   "split evenly over the interfaces)")
        ->delimiter(',');
    app.add_option("--protocol", protocol_name,
                   "drive protocol: cia402 (CiA 402 CST), odrive (CAN Simple, 0.6 firmware), mit "
                   "(MIT mode)")
        ->capture_default_str();
    app.add_option("--nodes", node_ids,
                   "node id of each joint, comma separated (CiA 402 node-id, ODrive node id, MIT "
                   "motor id; default 1..N)")
        ->delimiter(',');
    app.add_option("--gear-ratio", gear_ratios,
                   "odrive, mit: motor turns per joint turn of each joint, comma separated; "
                   "negative reverses the joint (default 1)")
        ->delimiter(',');
    app.add_option("--mit-preset", mit_presets,
                   "mit: the motors' ranges: ak80-9, ak60-6 or ak70-10 (DRIVES.md), one for every "
                   "motor or one per joint, comma separated")
        ->delimiter(',')
        ->capture_default_str();
    app.add_option(
           "--mit-ranges", mit_ranges,
           "mit: P,V,T = p_max rad, v_max rad/s, t_max N m of every motor (overrides --mit-preset)")
        ->delimiter(',')
        ->expected(3);
  }

  bool build(std::size_t joints, std::string& error) {
    if (protocol_name == "cia402")
      protocol = bus::Protocol::kCia402;
    else if (protocol_name == "odrive")
      protocol = bus::Protocol::kODrive;
    else if (protocol_name == "mit")
      protocol = bus::Protocol::kMit;
    else
      return fail(error,
                  "--protocol: unknown protocol '" + protocol_name + "' (cia402|odrive|mit)");
    const int max_id = protocol == bus::Protocol::kODrive ? 63 : 127;
    if (node_ids.empty()) {
      for (std::size_t j = 0; j < joints; ++j) node_ids.push_back(static_cast<int>(j + 1));
    }
    if (node_ids.size() != joints) {
      return fail(error, "--nodes: " + std::to_string(joints) +
                             " ids needed (one per joint), got " + std::to_string(node_ids.size()));
    }
    if (ifaces.empty() || ifaces.size() > bus::kMaxBuses) {
      return fail(error, "--iface: 1 to " + std::to_string(bus::kMaxBuses) + " interfaces, got " +
                             std::to_string(ifaces.size()));
    }
    for (std::size_t b = 0; b < ifaces.size(); ++b) {
      for (std::size_t k = 0; k < b; ++k) {
        if (ifaces[k] == ifaces[b]) return fail(error, "--iface: " + ifaces[b] + " given twice");
      }
    }
    if (bus_of.empty()) {
      for (std::size_t j = 0; j < joints; ++j)
        bus_of.push_back(static_cast<int>(j * ifaces.size() / joints));
    }
    if (bus_of.size() != joints) {
      return fail(error, "--buses: " + std::to_string(joints) +
                             " bus indices needed (one per joint), got " +
                             std::to_string(bus_of.size()));
    }
    std::vector<std::uint8_t> buses;
    for (int b : bus_of) {
      if (b < 0 || static_cast<std::size_t>(b) >= ifaces.size()) {
        return fail(error, "--buses: bus " + std::to_string(b) +
                               " is not an index into --iface (0.." +
                               std::to_string(ifaces.size() - 1) + ")");
      }
      buses.push_back(static_cast<std::uint8_t>(b));
    }
    const bus::JointMapStatus ms = map.assign(std::span<const std::uint8_t>(buses));
    if (ms != bus::JointMapStatus::kOk || map.buses() != ifaces.size()) {
      return fail(error, std::string("--buses: ") +
                             (ms == bus::JointMapStatus::kOk ? "an interface serves no joint"
                                                             : bus::to_string(ms)) +
                             " (" + std::to_string(bus::kMaxJointsPerBus) +
                             " joints per bus at most, every interface at least one)");
    }
    for (std::size_t i = 0; i < node_ids.size(); ++i) {
      if (node_ids[i] < 1 || node_ids[i] > max_id) {
        return fail(error, "--nodes: id " + std::to_string(node_ids[i]) + " outside 1.." +
                               std::to_string(max_id) + " for " + protocol_name);
      }
      for (std::size_t k = 0; k < i; ++k) {
        if (node_ids[k] == node_ids[i] && bus_of[k] == bus_of[i]) {
          return fail(error, "--nodes: id " + std::to_string(node_ids[i]) + " given twice on bus " +
                                 std::to_string(bus_of[i]) + " (" +
                                 ifaces[static_cast<std::size_t>(bus_of[i])] + ")");
        }
      }
    }
    if (gear_ratios.empty()) gear_ratios.assign(joints, 1.0);
    if (gear_ratios.size() != joints) {
      return fail(error, "--gear-ratio: " + std::to_string(joints) + " ratios needed, got " +
                             std::to_string(gear_ratios.size()));
    }
    for (double r : gear_ratios) {
      if (!std::isfinite(r) || r == 0.0)
        return fail(error, "--gear-ratio: ratios must be finite and not zero");
    }
    if (protocol == bus::Protocol::kCia402 && !all_one()) {
      return fail(
          error,
          "--gear-ratio: cia402 drives report joint units themselves (0x608F); no ratio here");
    }
    if (mit_presets.size() != 1 && mit_presets.size() != joints) {
      return fail(error, "--mit-preset: 1 preset (every motor) or " + std::to_string(joints) +
                             " (one per joint), got " + std::to_string(mit_presets.size()));
    }
    joint_ranges.clear();
    for (std::size_t j = 0; j < joints; ++j) {
      const std::string& name = mit_presets[mit_presets.size() == 1 ? 0 : j];
      mit::Ranges r;
      if (name == "ak80-9")
        r = mit::kAk80_9;
      else if (name == "ak60-6")
        r = mit::kAk60_6;
      else if (name == "ak70-10")
        r = mit::kAk70_10;
      else
        return fail(error, "--mit-preset: unknown preset '" + name + "' (ak80-9|ak60-6|ak70-10)");
      if (!mit_ranges.empty()) {
        r.p_max_rad = static_cast<float>(mit_ranges[0]);
        r.v_max_radps = static_cast<float>(mit_ranges[1]);
        r.t_max_Nm = static_cast<float>(mit_ranges[2]);
      }
      if (mit::validate(r) != mit::Status::kOk)
        return fail(error, "--mit-ranges: every range must be finite and above 0");
      joint_ranges.push_back(r);
    }
    return true;
  }

  // The joints of bus b, in the arm's order, and their node ids.
  std::vector<std::size_t> joints_on(std::size_t b) const {
    std::vector<std::size_t> js;
    for (std::size_t l = 0; l < map.joints_on(b); ++l) js.push_back(map.joint(b, l));
    return js;
  }
  std::vector<int> nodes_on(std::size_t b) const {
    std::vector<int> ids;
    for (std::size_t j : joints_on(b)) ids.push_back(node_ids[j]);
    return ids;
  }
  const mit::Ranges& ranges_of(std::size_t joint) const { return joint_ranges[joint]; }
  double ratio(std::size_t joint) const { return std::fabs(gear_ratios[joint]); }
  std::int8_t sign(std::size_t joint) const {
    return gear_ratios[joint] < 0 ? std::int8_t{-1} : std::int8_t{1};
  }

 private:
  bool all_one() const {
    for (double r : gear_ratios) {
      if (r != 1.0) return false;
    }
    return true;
  }
  static bool fail(std::string& error, const std::string& what) {
    error = what;
    return false;
  }
};

}  // namespace minorctl::tools
