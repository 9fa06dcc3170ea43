#pragma once
// One line of a candump log, in either of candump's text formats (can-utils lib.c, candump.c):
//   candump -l / -L   (1702823401.123456) vcan0 181#0000100000000000
//                     remote 181#R or 181#R4, CAN FD 181##<flags><data>, a 29-bit id as 8 hex
//                     digits (bit 29 set: an error frame), len8_dlc as 123#11_9
//   candump           [(timestamp)]  vcan0  181   [8]  00 00 10 00 00 00 00 00
//                     "remote request" instead of the bytes, [12] (two digits) for CAN FD,
//                     a trailing 'ascii' column (-a)
// The timestamp is kept as text: -t A prints a date with a space inside the parentheses, -t d a
// delta; a decoder has no use for its value. Only a classic 11-bit frame fills `frame` for the
// codecs; the other kinds are recognised so that a log of a mixed bus is not "malformed".
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "minorctl/can/frame.hpp"

namespace minorctl::tools {

enum class LoggedKind : std::uint8_t {
  kData,      // classic data frame, 11-bit id: `frame` holds it
  kRemote,    // classic remote request, 11-bit id: `frame` holds id and the requested dlc
  kExtended,  // 29-bit id (data or remote)
  kFd,        // CAN FD, 11- or 29-bit id
  kError,     // error frame (CAN_ERR_FLAG)
};

inline constexpr std::size_t kMaxFdLength = 64;

struct LoggedFrame {
  std::string timestamp;  // without the parentheses; empty when the line has none
  std::string interface;
  LoggedKind kind = LoggedKind::kData;
  std::uint32_t id = 0;  // as logged: 11 or 29 bits, an error frame's class bits with bit 29
  std::vector<std::uint8_t> data;  // the payload as logged (none for a remote frame)
  can::Frame frame{};              // kData, kRemote
  std::string raw;  // the frame in candump -l notation, upper case: 181#0000100000000000
};

enum class LineKind : std::uint8_t { kFrame, kBlank, kMalformed };

namespace candump_detail {

constexpr int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

constexpr bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

inline std::vector<std::string_view> split_words(std::string_view s) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_space(s[i])) ++i;
    const std::size_t start = i;
    while (i < s.size() && !is_space(s[i])) ++i;
    if (i > start) words.push_back(s.substr(start, i - start));
  }
  return words;
}

// An identifier as candump prints it: 3 hex digits (11-bit) or 8 (29-bit, or an error frame).
inline bool parse_id(std::string_view text, LoggedFrame& f, std::string& error) {
  if (text.size() != 3 && text.size() != 8) {
    error = "identifier '" + std::string(text) + "' is not 3 or 8 hex digits";
    return false;
  }
  std::uint32_t v = 0;
  for (const char c : text) {
    const int d = hex_value(c);
    if (d < 0) {
      error = "identifier '" + std::string(text) + "' is not hexadecimal";
      return false;
    }
    v = (v << 4) | static_cast<std::uint32_t>(d);
  }
  if (text.size() == 3) {
    if (v > can::kMaxStandardId) {
      error = "identifier '" + std::string(text) + "' above 0x7FF";
      return false;
    }
    f.kind = LoggedKind::kData;
  } else if (v & 0x20000000u) {  // CAN_ERR_FLAG
    f.kind = LoggedKind::kError;
  } else if (v > 0x1FFFFFFFu) {
    error = "identifier '" + std::string(text) + "' above 0x1FFFFFFF";
    return false;
  } else {
    f.kind = LoggedKind::kExtended;
  }
  f.id = v;
  return true;
}

// Hex byte pairs, optionally separated by '.' (as cansend accepts), at most `max` bytes.
inline bool parse_hex_bytes(std::string_view text, std::size_t max, std::vector<std::uint8_t>& out,
                            std::string& error) {
  out.clear();
  std::size_t i = 0;
  while (i < text.size()) {
    if (text[i] == '.') {
      ++i;
      continue;
    }
    const int hi = hex_value(text[i]);
    const int lo = i + 1 < text.size() ? hex_value(text[i + 1]) : -1;
    if (hi < 0 || lo < 0) {
      error = "data '" + std::string(text) + "' is not pairs of hex digits";
      return false;
    }
    if (out.size() == max) {
      error = "data '" + std::string(text) + "' longer than " + std::to_string(max) + " bytes";
      return false;
    }
    out.push_back(static_cast<std::uint8_t>(hi * 16 + lo));
    i += 2;
  }
  return true;
}

constexpr bool valid_fd_length(std::size_t n) {
  return n <= 8 || n == 12 || n == 16 || n == 20 || n == 24 || n == 32 || n == 48 || n == 64;
}

inline void append_hex(std::string& s, std::uint32_t v, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%0*X", digits, static_cast<unsigned>(v));
  s += buf;
}

// `frame` and `raw` from kind, id and data (the requested dlc of a remote frame in remote_dlc).
inline void finish(LoggedFrame& f, std::uint8_t remote_dlc, unsigned fd_flags) {
  const bool short_id = f.id <= can::kMaxStandardId && f.kind != LoggedKind::kError &&
                        f.kind != LoggedKind::kExtended;
  f.raw.clear();
  append_hex(f.raw, f.id, short_id ? 3 : 8);
  f.raw += '#';
  if (f.kind == LoggedKind::kFd) {
    f.raw += '#';
    append_hex(f.raw, fd_flags, 1);
  }
  if (f.kind == LoggedKind::kRemote || (f.kind == LoggedKind::kExtended && remote_dlc != 0xFF)) {
    f.raw += 'R';
    if (remote_dlc != 0xFF && remote_dlc != 0) append_hex(f.raw, remote_dlc, 1);
  } else {
    for (const std::uint8_t b : f.data) append_hex(f.raw, b, 2);
  }
  f.frame = can::Frame{};
  if (f.kind == LoggedKind::kData || f.kind == LoggedKind::kRemote) {
    f.frame.id = f.id;
    f.frame.dlc =
        f.kind == LoggedKind::kRemote ? remote_dlc : static_cast<std::uint8_t>(f.data.size());
    for (std::size_t i = 0; i < f.data.size() && i < can::kMaxDlc; ++i) f.frame.data[i] = f.data[i];
  }
}

// candump -l: ID#DATA, ID#R[len], ID##<flags><data>, ID#DATA_<len8_dlc>.
inline bool parse_log_frame(std::string_view text, LoggedFrame& f, std::string& error) {
  const std::size_t hash = text.find('#');
  if (!parse_id(text.substr(0, hash), f, error)) return false;
  std::string_view rest = text.substr(hash + 1);
  f.data.clear();
  if (!rest.empty() && rest[0] == '#') {  // CAN FD
    if (f.kind == LoggedKind::kError) {
      error = "an error frame cannot be CAN FD";
      return false;
    }
    if (rest.size() < 2 || hex_value(rest[1]) < 0) {
      error = "CAN FD frame '" + std::string(text) + "' without its flags digit";
      return false;
    }
    const unsigned flags = static_cast<unsigned>(hex_value(rest[1]));
    if (!parse_hex_bytes(rest.substr(2), kMaxFdLength, f.data, error)) return false;
    if (!valid_fd_length(f.data.size())) {
      error = "CAN FD frame of " + std::to_string(f.data.size()) + " bytes (not a CAN FD length)";
      return false;
    }
    f.kind = LoggedKind::kFd;
    finish(f, 0xFF, flags);
    return true;
  }
  if (!rest.empty() && (rest[0] == 'R' || rest[0] == 'r')) {
    std::uint8_t dlc = 0;
    if (rest.size() > 2 || (rest.size() == 2 && (rest[1] < '0' || rest[1] > '8'))) {
      error = "remote frame '" + std::string(text) + "' with a length other than 0..8";
      return false;
    }
    if (rest.size() == 2) dlc = static_cast<std::uint8_t>(rest[1] - '0');
    if (f.kind == LoggedKind::kError) {
      error = "an error frame cannot be a remote frame";
      return false;
    }
    if (f.kind == LoggedKind::kData) f.kind = LoggedKind::kRemote;
    finish(f, dlc, 0);
    return true;
  }
  // len8_dlc: a classic 8-byte frame whose DLC field is 9..15 (candump -8).
  if (const std::size_t u = rest.find('_'); u != std::string_view::npos) {
    const std::string_view dlc = rest.substr(u + 1);
    if (dlc.size() != 1 || hex_value(dlc[0]) < 9) {
      error = "data '" + std::string(rest) + "' with a bad len8_dlc suffix";
      return false;
    }
    rest = rest.substr(0, u);
  }
  if (!parse_hex_bytes(rest, can::kMaxDlc, f.data, error)) return false;
  finish(f, 0xFF, 0);
  return true;
}

// candump's default format after the interface: ID [len] bytes... | remote request ['ascii'].
inline bool parse_columns(const std::vector<std::string_view>& w, std::size_t at, LoggedFrame& f,
                          std::string& error) {
  if (w.size() < at + 2) {
    error = "expected 'ID [len] bytes' after the interface";
    return false;
  }
  if (!parse_id(w[at], f, error)) return false;
  const std::string_view len = w[at + 1];
  if (len.size() < 3 || len.front() != '[' || len.back() != ']' || len.size() > 4) {
    error = "length '" + std::string(len) + "' is not [n]";
    return false;
  }
  std::size_t n = 0;
  for (std::size_t i = 1; i + 1 < len.size(); ++i) {
    if (len[i] < '0' || len[i] > '9') {
      error = "length '" + std::string(len) + "' is not [n]";
      return false;
    }
    n = n * 10 + static_cast<std::size_t>(len[i] - '0');
  }
  const bool fd = len.size() == 4;  // candump prints a CAN FD length with two digits, [08]
  if (fd ? !valid_fd_length(n) || n > kMaxFdLength : n > can::kMaxDlc) {
    error = "length '" + std::string(len) + "' out of range";
    return false;
  }
  std::size_t i = at + 2;
  f.data.clear();
  if (i + 1 < w.size() && w[i] == "remote" && w[i + 1] == "request") {
    if (fd || f.kind == LoggedKind::kError) {
      error = "a remote request cannot be CAN FD or an error frame";
      return false;
    }
    if (f.kind == LoggedKind::kData) f.kind = LoggedKind::kRemote;
    i += 2;
    if (i < w.size() && w[i].front() != '\'') {
      error = "unexpected '" + std::string(w[i]) + "' after the frame";
      return false;
    }
    finish(f, static_cast<std::uint8_t>(n), 0);
    return true;
  }
  for (std::size_t k = 0; k < n; ++k, ++i) {
    if (i >= w.size() || w[i].size() != 2 || hex_value(w[i][0]) < 0 || hex_value(w[i][1]) < 0) {
      error = std::to_string(n) + " data bytes announced, " + std::to_string(k) + " found";
      return false;
    }
    f.data.push_back(static_cast<std::uint8_t>(hex_value(w[i][0]) * 16 + hex_value(w[i][1])));
  }
  // What may follow: the -a ascii column, or an error frame's explanation (-e).
  if (i < w.size() && w[i].front() != '\'' && f.kind != LoggedKind::kError) {
    error = "unexpected '" + std::string(w[i]) + "' after " + std::to_string(n) + " data bytes";
    return false;
  }
  if (fd) f.kind = LoggedKind::kFd;
  finish(f, 0xFF, 0);
  return true;
}

}  // namespace candump_detail

// Parses one line of a candump log. kFrame: out holds the frame; kBlank: an empty line (out
// untouched); kMalformed: error says why (out untouched).
inline LineKind parse_candump_line(std::string_view line, LoggedFrame& out, std::string& error) {
  using namespace candump_detail;
  std::size_t i = 0;
  while (i < line.size() && is_space(line[i])) ++i;
  if (i == line.size()) return LineKind::kBlank;
  LoggedFrame f;
  if (line[i] == '(') {
    const std::size_t close = line.find(')', i);
    if (close == std::string_view::npos) {
      error = "timestamp without its ')'";
      return LineKind::kMalformed;
    }
    f.timestamp = std::string(line.substr(i + 1, close - i - 1));
    if (f.timestamp.empty()) {
      error = "empty timestamp";
      return LineKind::kMalformed;
    }
    i = close + 1;
  }
  const std::vector<std::string_view> w = split_words(line.substr(i));
  if (w.empty()) {
    error = "no interface after the timestamp";
    return LineKind::kMalformed;
  }
  f.interface = std::string(w[0]);
  bool ok = false;
  if (w.size() >= 2 && w[1].find('#') != std::string_view::npos) {
    // candump -l -x appends the direction, R or T.
    if (w.size() > 3 || (w.size() == 3 && w[2] != "R" && w[2] != "T")) {
      error = "unexpected '" + std::string(w[2]) + "' after the frame";
      return LineKind::kMalformed;
    }
    ok = parse_log_frame(w[1], f, error);
  } else {
    ok = parse_columns(w, 1, f, error);
  }
  if (!ok) return LineKind::kMalformed;
  out = std::move(f);
  return LineKind::kFrame;
}

}  // namespace minorctl::tools
