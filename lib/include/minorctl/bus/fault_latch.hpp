#pragma once
// The first fault of a drive bus, latched, for every protocol: the protocol's own (Info, in its
// terms: its code, the node, a detail) or one raised through the seam (bus::DriveFault: a boot or
// enabling timeout, a joint state that does not convert), kept and reported as it was raised.
// Later faults are ignored, so what a program reports is what went wrong first. Info must have a
// free to_drive_fault(const Info&) -> bus::DriveFault found by argument-dependent lookup.
#include "minorctl/bus/drive_fault.hpp"

namespace minorctl::bus {

template <typename Info>
class FaultLatch {
 public:
  // The protocol's own fault; false (and nothing kept) when one is latched already.
  bool latch(const Info& own) {
    if (faulted_) return false;
    faulted_ = true;
    own_ = own;
    return true;
  }
  // A fault through the seam, reported as raised; as_own is what the protocol records for it, so
  // that the bus stops as for one of its own. A fault of kind kNone is no fault.
  bool latch(const DriveFault& raised, const Info& as_own) {
    if (faulted_ || raised.kind == FaultKind::kNone) return false;
    raised_ = raised;
    return latch(as_own);
  }
  bool faulted() const { return faulted_; }
  const Info& own() const { return own_; }  // Info{} until a fault is latched
  DriveFault drive_fault() const {
    return raised_.kind != FaultKind::kNone ? raised_ : to_drive_fault(own_);
  }

 private:
  bool faulted_ = false;
  Info own_{};
  DriveFault raised_{};
};

}  // namespace minorctl::bus
