#pragma once
// A DBC reader for tests: enough of the format to check a protocol's DBC against its codec.
// Messages (BO_), signals (SG_, plain or multiplexed), value types (SIG_VALTYPE_) and value
// tables (VAL_); every other section is skipped. A BO_, SG_, SIG_VALTYPE_ or VAL_ line that does
// not parse is reported with ADD_FAILURE, so a typo cannot hide a signal from the checks.
//
// Bit numbering is cantools' (and Vector's): bit b of byte k is frame bit 8k + b, b = 0 the least
// significant bit of the byte. An Intel signal (@1) starts at its least significant bit and counts
// up through the frame; a Motorola signal (@0) starts at its most significant bit and counts down
// inside a byte, then continues at bit 7 of the next byte (big endian, "sawtooth" numbering).
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "minorctl/can/frame.hpp"

namespace minorctl::test::dbc {

enum class ByteOrder { kIntel, kMotorola };
// SIG_VALTYPE_ 1 is an IEEE-754 binary32, 2 a binary64 (length 64); 0 or absent an integer.
enum class ValueType { kInteger, kFloat32, kFloat64 };

struct Signal {
  std::string name;
  int start_bit = 0;
  int length = 0;
  ByteOrder byte_order = ByteOrder::kIntel;
  bool is_signed = false;
  ValueType value_type = ValueType::kInteger;
  double factor = 1;
  double offset = 0;
  double min = 0;
  double max = 0;
  std::string unit;
  std::vector<std::string> receivers;
  bool is_multiplexer = false;  // "M"
  int multiplexer_value = -1;   // "m<k>": present only when the multiplexer reads k; -1: always
  std::map<std::int64_t, std::string> choices;  // VAL_
};

struct Message {
  std::uint32_t id = 0;  // as written: bit 31 set for a 29-bit id
  std::string name;
  int dlc = 0;
  std::string transmitter;
  std::vector<Signal> signals;

  bool is_extended() const { return (id & 0x80000000u) != 0; }
  std::uint32_t frame_id() const { return id & 0x1FFFFFFFu; }
};

struct Database {
  std::map<std::string, Message> messages;  // by name
  std::vector<std::string> nodes;           // BU_
};

// The frame bits a signal occupies, most significant first (8k + b numbering, see above).
inline std::vector<int> bit_positions(const Signal& s) {
  std::vector<int> bits;
  if (s.byte_order == ByteOrder::kIntel) {
    for (int i = s.length - 1; i >= 0; --i) bits.push_back(s.start_bit + i);
    return bits;
  }
  int b = s.start_bit;
  for (int i = 0; i < s.length; ++i) {
    bits.push_back(b);
    b = (b % 8 == 0) ? b + 15 : b - 1;  // after bit 0 of a byte comes bit 7 of the next
  }
  return bits;
}

// The signal's bits as an unsigned number. A bit beyond the frame's 8 bytes reads as 0 (the
// layout checks of a test catch such a signal; this function only reads).
inline std::uint64_t raw_bits(const can::Frame& f, const Signal& s) {
  std::uint64_t v = 0;
  for (int bit : bit_positions(s)) {
    const int byte = bit / 8;
    const unsigned set = (byte >= 0 && byte < can::kMaxDlc)
                             ? (f.data[static_cast<std::size_t>(byte)] >> (bit % 8)) & 1u
                             : 0u;
    v = (v << 1) | set;
  }
  return v;
}

// The raw integer value, sign-extended for a signed signal.
inline std::int64_t raw(const can::Frame& f, const Signal& s) {
  const std::uint64_t v = raw_bits(f, s);
  if (s.is_signed && s.length < 64 && s.length > 0 && ((v >> (s.length - 1)) & 1u) != 0) {
    return static_cast<std::int64_t>(v | (~std::uint64_t{0} << s.length));
  }
  return static_cast<std::int64_t>(v);
}

// The physical value as cantools decodes it: raw * factor + offset, the raw value being the float
// for a SIG_VALTYPE_ signal.
inline double physical(const can::Frame& f, const Signal& s) {
  double r = 0;
  switch (s.value_type) {
    case ValueType::kInteger: r = static_cast<double>(raw(f, s)); break;
    case ValueType::kFloat32:
      r = std::bit_cast<float>(static_cast<std::uint32_t>(raw_bits(f, s)));
      break;
    case ValueType::kFloat64: r = std::bit_cast<double>(raw_bits(f, s)); break;
  }
  return r * s.factor + s.offset;
}

inline std::vector<std::string> split_receivers(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : text) {
    if (c == ',' || c == ' ' || c == '\t') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

inline Database parse(const std::string& text) {
  Database db;
  const std::regex bo(R"(^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+(\w+)\s*$)");
  const std::regex sg(
      R"(^\s+SG_\s+(\w+)(?:\s+(M|m\d+))?\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*\(([^,]+),([^)]+)\)\s*\[([^|]+)\|([^\]]+)\]\s*\"([^\"]*)\"\s*(.*)$)");
  const std::regex valtype(R"(^SIG_VALTYPE_\s+(\d+)\s+(\w+)\s*:\s*([0-3])\s*;\s*$)");
  const std::regex val(R"(^VAL_\s+(\d+)\s+(\w+)((?:\s+-?\d+\s+\"[^\"]*\")*)\s*;\s*$)");
  const std::regex choice(R"((-?\d+)\s+\"([^\"]*)\")");
  const std::regex bu(R"(^BU_\s*:(.*)$)");
  const std::regex sg_start(R"(^\s+SG_\s)");

  struct Deferred {
    std::uint32_t id;
    std::string signal;
    std::string line;
    int valtype = 0;
    std::map<std::int64_t, std::string> choices;
  };
  std::vector<Deferred>
      deferred;  // SIG_VALTYPE_ and VAL_ name a message by id, usually after all BO_

  std::istringstream in(text);
  std::string line;
  Message* current = nullptr;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::smatch m;
    if (std::regex_match(line, m, bo)) {
      Message msg;
      msg.id = static_cast<std::uint32_t>(std::stoul(m[1]));
      msg.name = m[2];
      msg.dlc = std::stoi(m[3]);
      msg.transmitter = m[4];
      EXPECT_EQ(db.messages.count(msg.name), 0u) << "message defined twice: " << msg.name;
      current = &(db.messages[msg.name] = msg);
    } else if (std::regex_match(line, m, sg)) {
      EXPECT_NE(current, nullptr) << "signal outside a message: " << line;
      if (current == nullptr) continue;
      Signal s;
      s.name = m[1];
      const std::string mux = m[2];
      s.is_multiplexer = mux == "M";
      if (!mux.empty() && mux[0] == 'm') s.multiplexer_value = std::stoi(mux.substr(1));
      s.start_bit = std::stoi(m[3]);
      s.length = std::stoi(m[4]);
      s.byte_order = m[5] == "1" ? ByteOrder::kIntel : ByteOrder::kMotorola;
      s.is_signed = m[6] == "-";
      s.factor = std::stod(m[7]);
      s.offset = std::stod(m[8]);
      s.min = std::stod(m[9]);
      s.max = std::stod(m[10]);
      s.unit = m[11];
      s.receivers = split_receivers(m[12]);
      EXPECT_FALSE(s.receivers.empty()) << "signal without a receiver: " << line;
      current->signals.push_back(s);
    } else if (std::regex_match(line, m, valtype)) {
      deferred.push_back(
          {static_cast<std::uint32_t>(std::stoul(m[1])), m[2], line, std::stoi(m[3]), {}});
    } else if (std::regex_match(line, m, val)) {
      Deferred d{static_cast<std::uint32_t>(std::stoul(m[1])), m[2], line, -1, {}};
      const std::string list = m[3];
      for (std::sregex_iterator it(list.begin(), list.end(), choice), end; it != end; ++it) {
        d.choices[std::stoll((*it)[1])] = (*it)[2];
      }
      deferred.push_back(d);
    } else if (std::regex_match(line, m, bu)) {
      db.nodes = split_receivers(m[1]);
    } else if (line.rfind("BO_ ", 0) == 0 || line.rfind("SIG_VALTYPE_ ", 0) == 0 ||
               line.rfind("VAL_ ", 0) == 0 || std::regex_search(line, sg_start)) {
      ADD_FAILURE() << "unparsed DBC line: " << line;
    } else if (!line.empty() && line[0] != ' ' && line[0] != '\t') {
      current = nullptr;
    }
  }

  for (const Deferred& d : deferred) {
    Signal* target = nullptr;
    for (auto& [name, msg] : db.messages) {
      if (msg.id != d.id) continue;
      for (Signal& s : msg.signals) {
        if (s.name == d.signal) target = &s;
      }
    }
    EXPECT_NE(target, nullptr) << "names no signal of a message: " << d.line;
    if (target == nullptr) continue;
    if (d.valtype < 0) {
      target->choices = d.choices;
    } else if (d.valtype == 1) {
      EXPECT_EQ(target->length, 32) << "a float32 signal has 32 bits: " << d.line;
      target->value_type = ValueType::kFloat32;
    } else if (d.valtype == 2) {
      EXPECT_EQ(target->length, 64) << "a float64 signal has 64 bits: " << d.line;
      target->value_type = ValueType::kFloat64;
    }
  }
  return db;
}

inline Database load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_FALSE(ss.str().empty()) << path << " is missing or empty";
  return parse(ss.str());
}

// The signal `name` of `m`; a failure (and an empty signal) if there is none.
inline const Signal& signal(const Message& m, const std::string& name) {
  for (const auto& s : m.signals) {
    if (s.name == name) return s;
  }
  static const Signal missing{};
  ADD_FAILURE() << m.name << " has no signal " << name;
  return missing;
}

// The message `name` of `db`; a failure (and an empty message) if there is none.
inline const Message& message(const Database& db, const std::string& name) {
  const auto it = db.messages.find(name);
  if (it != db.messages.end()) return it->second;
  static const Message missing{};
  ADD_FAILURE() << "no message " << name;
  return missing;
}

// Layout faults of a message, empty if none: two signals on one bit (unless they belong to
// different values of one multiplexer), a bit outside the dlc, a length out of 1..64.
inline std::vector<std::string> layout_errors(const Message& m) {
  std::vector<std::string> errors;
  std::map<int, const Signal*> owner;
  for (const Signal& s : m.signals) {
    if (s.length < 1 || s.length > 64)
      errors.push_back(s.name + ": length " + std::to_string(s.length));
    for (int bit : bit_positions(s)) {
      if (bit < 0 || bit >= 8 * m.dlc)
        errors.push_back(s.name + ": bit " + std::to_string(bit) + " outside the dlc");
      const auto [it, fresh] = owner.emplace(bit, &s);
      if (fresh) continue;
      const Signal& other = *it->second;
      const bool exclusive = s.multiplexer_value >= 0 && other.multiplexer_value >= 0 &&
                             s.multiplexer_value != other.multiplexer_value;
      if (!exclusive)
        errors.push_back(s.name + " overlaps " + other.name + " at bit " + std::to_string(bit));
    }
  }
  return errors;
}

// How many bits of the message's dlc its signals cover (a multiplexed bit counts once).
inline int covered_bits(const Message& m) {
  std::vector<bool> used(64, false);
  for (const Signal& s : m.signals) {
    for (int bit : bit_positions(s)) {
      if (bit >= 0 && bit < 64) used[static_cast<std::size_t>(bit)] = true;
    }
  }
  int n = 0;
  for (int bit = 0; bit < 8 * m.dlc && bit < 64; ++bit)
    n += used[static_cast<std::size_t>(bit)] ? 1 : 0;
  return n;
}

}  // namespace minorctl::test::dbc
