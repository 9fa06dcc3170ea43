#pragma once
// The command line of every minorctl program (CLI11, GNU style): --help prints the help and exits
// 0; a bad flag is one line on stderr, "PROGRAM: error: WHAT (see --help)", and exit status 2.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <optional>

namespace minorctl::tools {

// Parses argv into app. Returns the exit status when the program should stop here (help shown or
// a bad flag), nothing when it should go on.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv,
                                             const char* program) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::printf("%s", app.help().c_str());
    return 0;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: error: %s (see --help)\n", program, e.what());
    return 2;
  }
  return std::nullopt;
}

}  // namespace minorctl::tools
