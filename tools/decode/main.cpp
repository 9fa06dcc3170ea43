// minorctl-decode: a candump log as readable lines, one per frame, decoded by the project's own
// codecs (CiA 402 / CANopen, ODrive CAN Simple 0.6, MIT mode). tshark decodes CANopen only; the
// other two need this. The line format and the decoding are minorctl/tools/candump_line.hpp and
// minorctl/tools/frame_text.hpp.
//
// Every frame gets a line on stdout: decoded, or raw with the codec's reason (malformed), or raw
// as foreign (another node, another protocol's id, 29-bit, CAN FD, error frame). A line of the log
// that is no candump line is reported on stderr with its number and skipped. At the end one
// summary line on stderr.
//
// Exit status: 0 the log was read (whatever its frames), 1 it cannot be read, 2 bad flags.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "minorctl/mit/ranges.hpp"
#include "minorctl/tools/candump_line.hpp"
#include "minorctl/tools/command_line.hpp"
#include "minorctl/tools/frame_text.hpp"

namespace {

using namespace minorctl;

constexpr const char* kProgram = "minorctl-decode";

struct Counts {
  unsigned long long frames = 0, decoded = 0, malformed = 0, foreign = 0, bad_lines = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "minorctl-decode: print a candump log (candump -l, or candump's default format) one readable "
      "line per frame,\n"
      "decoded by minorctl's codecs. --protocol is required: the CAN ids of the protocols overlap "
      "(MIT motor 1's\n"
      "command is id 0x001, next to CANopen's NMT 0x000; ODrive node 0 uses 0x000..0x01F), so a "
      "frame alone does\n"
      "not say which protocol it is.",
      kProgram};
  std::string protocol;
  std::vector<int> nodes;
  std::string preset = "ak80-9";
  unsigned master_id = mit::kDefaultMasterId;
  std::string log;
  const std::map<std::string, tools::Protocol> protocols{{"cia402", tools::Protocol::kCia402},
                                                         {"odrive", tools::Protocol::kODrive},
                                                         {"mit", tools::Protocol::kMit}};
  const std::map<std::string, mit::Ranges> presets{
      {"ak80-9", mit::kAk80_9}, {"ak60-6", mit::kAk60_6}, {"ak70-10", mit::kAk70_10}};
  app.add_option(
         "--protocol", protocol,
         "cia402|odrive|mit: the protocol of the bus (required; ids overlap between protocols)")
      ->required()
      ->check(CLI::IsMember({"cia402", "odrive", "mit"}));
  app.add_option("--nodes", nodes,
                 "node ids to decode, comma separated (CiA 402 node-ids 1..127, ODrive nodes "
                 "0..63, MIT motor ids 1..127); "
                 "frames of others are printed as foreign (default: all)")
      ->delimiter(',');
  CLI::Option* preset_opt =
      app.add_option("--preset", preset,
                     "MIT only: the motor's scaling ranges, ak80-9|ak60-6|ak70-10")
          ->capture_default_str()
          ->check(CLI::IsMember({"ak80-9", "ak60-6", "ak70-10"}));
  CLI::Option* master_opt =
      app.add_option("--master-id", master_id, "MIT only: the CAN id the motors reply to")
          ->capture_default_str()
          ->check(CLI::Range(0u, 0x7FFu));
  app.add_option("log", log, "the candump log file, - for stdin")->required();
  if (const auto status = tools::parse_command_line(app, argc, argv, kProgram)) return *status;

  const tools::Protocol p = protocols.at(protocol);
  if (p != tools::Protocol::kMit && (preset_opt->count() > 0 || master_opt->count() > 0)) {
    std::fprintf(stderr,
                 "%s: error: --preset and --master-id are for --protocol mit only (see --help)\n",
                 kProgram);
    return 2;
  }
  tools::DecodeConfig config;
  std::string error;
  if (!tools::make_decode_config(p, nodes, presets.at(preset), master_id, config, error)) {
    std::fprintf(stderr, "%s: error: %s (see --help)\n", kProgram, error.c_str());
    return 2;
  }

  const bool from_stdin = log == "-";
  std::FILE* in = from_stdin ? stdin : std::fopen(log.c_str(), "r");
  if (in == nullptr) {
    std::fprintf(stderr, "%s: error: cannot read %s: %s\n", kProgram, log.c_str(),
                 std::strerror(errno));
    return 1;
  }
  const std::string name = from_stdin ? "<stdin>" : log;
  Counts n;
  char* buf = nullptr;
  std::size_t cap = 0;
  unsigned long long line_no = 0;
  ssize_t len = 0;
  while ((len = ::getline(&buf, &cap, in)) >= 0) {
    ++line_no;
    tools::LoggedFrame f;
    const tools::LineKind k =
        tools::parse_candump_line(std::string_view(buf, static_cast<std::size_t>(len)), f, error);
    if (k == tools::LineKind::kBlank) continue;
    if (k == tools::LineKind::kMalformed) {
      ++n.bad_lines;
      std::fprintf(stderr, "%s: %s:%llu: not a candump line, skipped: %s\n", kProgram, name.c_str(),
                   line_no, error.c_str());
      continue;
    }
    const tools::FrameText t = tools::describe_frame(f, config);
    ++n.frames;
    switch (t.verdict) {
      case tools::Verdict::kDecoded: ++n.decoded; break;
      case tools::Verdict::kMalformed: ++n.malformed; break;
      case tools::Verdict::kForeign: ++n.foreign; break;
    }
    std::printf("%s\n", tools::format_line(f, t).c_str());
  }
  const bool read_error = std::ferror(in) != 0;
  const int read_errno = errno;
  std::free(buf);
  if (!from_stdin) std::fclose(in);
  if (read_error) {
    std::fprintf(stderr, "%s: error: cannot read %s: %s\n", kProgram, name.c_str(),
                 std::strerror(read_errno));
    return 1;
  }
  std::fflush(stdout);
  std::fprintf(
      stderr,
      "%s: %s: frames %llu, decoded %llu, malformed %llu, foreign %llu; lines skipped %llu\n",
      kProgram, bus::to_string(p), n.frames, n.decoded, n.malformed, n.foreign, n.bad_lines);
  return 0;
}
