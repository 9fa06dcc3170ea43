#pragma once
// SDO abort codes (CiA 301 table 22). The underlying type is fixed, so a received code this list
// does not name is still held exactly (static_cast from the wire value).
#include <cstdint>

namespace minorctl::canopen {

enum class SdoAbortCode : std::uint32_t {
  kNone = 0x00000000,                 // no abort (not sent on the wire)
  kToggleBit = 0x05030000,            // toggle bit not alternated
  kTimeout = 0x05040000,              // SDO protocol timed out
  kBadCommandSpecifier = 0x05040001,  // client/server command specifier not valid or unknown
  kUnsupportedAccess = 0x06010000,    // unsupported access to an object
  kWriteOnly = 0x06010001,            // attempt to read a write-only object
  kReadOnly = 0x06010002,             // attempt to write a read-only object
  kObjectDoesNotExist = 0x06020000,   // object does not exist in the object dictionary
  kParameterIncompatible =
      0x06040043,  // general parameter incompatibility (e.g. wrong index echoed)
  kLengthMismatch =
      0x06070010,  // data type does not match, length of service parameter does not match
  kLengthTooHigh = 0x06070012,
  kLengthTooLow = 0x06070013,
  kSubindexDoesNotExist = 0x06090011,
  kValueRangeExceeded = 0x06090030,  // invalid value for parameter (download only)
  kValueTooHigh = 0x06090031,
  kValueTooLow = 0x06090032,
  kGeneral = 0x08000000,      // general error
  kDeviceState = 0x08000022,  // data cannot be transferred because of the present device state
};

}  // namespace minorctl::canopen
