#pragma once
// Several SocketCAN interfaces received as one stream: one controller (or plant) serving several
// buses waits on all of them at once. Which interface a frame came from is part of what receive()
// returns; the interfaces are served in turn, so a busy bus cannot starve a quiet one.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "minorctl/can/transport.hpp"
#include "minorctl/platform/socketcan.hpp"

namespace minorctl::platform {

class SocketCanSet {
 public:
  static constexpr std::size_t kCapacity = 8;

  // At most kCapacity sockets, each open and owned by the caller for the set's lifetime.
  explicit SocketCanSet(std::span<SocketCan* const> sockets);

  std::size_t size() const { return size_; }
  bool valid() const { return valid_; }  // within capacity, every socket open
  SocketCan& operator[](std::size_t i) { return *sockets_[i]; }

  // Waits at most timeout_us (0: only what is queued) for one frame or bus event on any socket;
  // `which` gets its index. kTimeout: nothing; any other status is that socket's (`which` says
  // which one failed: see its error_message()).
  can::IoStatus receive(can::Received& received, std::size_t& which, std::int32_t timeout_us);

 private:
  std::array<SocketCan*, kCapacity> sockets_{};
  std::size_t size_ = 0;
  std::size_t next_ = 0;  // the socket tried first next time
  bool valid_ = false;
};

}  // namespace minorctl::platform
