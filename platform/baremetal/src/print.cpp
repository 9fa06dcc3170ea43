// The "name = value" output lines. Portable (only board::write underneath): the host reference build
// of an image (tests/target/checks) compiles this same file, so both sides print the same way.
#include "minorctl/board/board.hpp"

namespace minorctl::board {

namespace {
using Line = TextBuffer<160>;

void put_name(Line& line, const char* name) noexcept { line.put(name).put(" = "); }
}  // namespace

void print(const char* text) noexcept { write(text); }

void print_line(const char* name, std::int64_t value) noexcept {
  Line line;
  put_name(line, name);
  line.put_int(value).put('\n');
  write(line.c_str());
}

void print_hex(const char* name, std::uint32_t value) noexcept {
  Line line;
  put_name(line, name);
  line.put_hex(value).put('\n');
  write(line.c_str());
}

void print_line(const char* name, float value) noexcept {
  Line line;
  put_name(line, name);
  line.put_real(value).put(' ').put_bits(value).put('\n');
  write(line.c_str());
}

void print_line(const char* name, double value) noexcept {
  Line line;
  put_name(line, name);
  line.put_real(value).put(' ').put_bits(value).put('\n');
  write(line.c_str());
}

}  // namespace minorctl::board
