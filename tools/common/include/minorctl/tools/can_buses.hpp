#pragma once
// The SocketCAN interfaces of a run, one per bus in bus order, received as one stream
// (platform::SocketCanSet): what minorctl-ctrl and minorctl-plant open from --iface. The programs
// link minorctl::socketcan themselves.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "minorctl/platform/socketcan.hpp"
#include "minorctl/platform/socketcan_set.hpp"

namespace minorctl::tools {

class CanBuses {
 public:
  CanBuses() = default;
  CanBuses(const CanBuses&) = delete;  // the set points into the sockets
  CanBuses& operator=(const CanBuses&) = delete;

  // Opens every interface; false with the first failure's message (it names the interface).
  bool open(const std::vector<std::string>& ifaces, std::string& error) {
    sockets_.clear();
    sockets_.reserve(ifaces.size());
    for (const std::string& name : ifaces) {
      sockets_.push_back(platform::SocketCan::open(name));
      if (!sockets_.back().is_open()) {
        error = sockets_.back().error_message();
        return false;
      }
    }
    ptrs_.clear();
    for (auto& s : sockets_) ptrs_.push_back(&s);
    set_.emplace(std::span<platform::SocketCan* const>(ptrs_));
    return true;
  }
  std::size_t size() const { return sockets_.size(); }
  platform::SocketCan& operator[](std::size_t b) { return sockets_[b]; }
  platform::SocketCanSet& set() { return *set_; }

 private:
  std::vector<platform::SocketCan> sockets_;
  std::vector<platform::SocketCan*> ptrs_;
  std::optional<platform::SocketCanSet> set_;
};

}  // namespace minorctl::tools
