#pragma once
// --nodes: the CANopen node-id of each joint, in joint order (joint i is node i by default).
#include <string>
#include <vector>

#include "minorctl/canopen/classify.hpp"

namespace minorctl::tools {

template <std::size_t Capacity>
bool build_node_list(const std::vector<int>& ids, std::size_t joints,
                     canopen::NodeList<Capacity>& out, std::string& error) {
  if (ids.size() != joints) {
    error = "--nodes: " + std::to_string(joints) + " node-ids needed (one per joint), got " +
            std::to_string(ids.size());
    return false;
  }
  if (ids.size() > Capacity) {
    error = "--nodes: at most " + std::to_string(Capacity) + " node-ids on one bus, got " +
            std::to_string(ids.size());
    return false;
  }
  canopen::NodeList<Capacity> list;
  for (int id : ids) {
    if (id < 1 || id > 127) {
      error = "--nodes: node-id " + std::to_string(id) + " outside 1..127";
      return false;
    }
    if (list.add(static_cast<std::uint8_t>(id)) != canopen::Status::kOk) {
      error = "--nodes: node-id " + std::to_string(id) + " given twice";
      return false;
    }
  }
  out = list;
  return true;
}

}  // namespace minorctl::tools
