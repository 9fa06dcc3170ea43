// minorctl-impair: a lossy, late bus between two CAN interfaces, for hardware-in-the-loop tests.
// Every frame from the controller's side (--ctrl-iface) goes to the drives' side (--plant-iface)
// and back, through an impairment stage per direction (minorctl/can/impairment.hpp): drop,
// duplicate, reorder, corrupt, or delay by whole cycles, each at its rate, from a seed; and the
// frames of --silence identifiers are all lost (a node whose feedback stops). A cycle is
// a frame with --cycle-id (default 0x080, the CANopen SYNC) from the controller's side.
//
// Why a bridge program rather than the kernel's can-gw and netem: netem delays by time, not by
// cycles, so its effect on a lockstep run depends on how fast the run goes; can-gw has no rates;
// and a program works the same on a native kernel and inside the user-mode Linux of with-vcan,
// with the counts of what it did printed at the end.
//
// Exit status: 0 stopped by SIGINT/SIGTERM or --run-for, 1 CAN error, 2 bad flags.
#include <poll.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include "minorctl/can/impairment.hpp"
#include "minorctl/canopen/cob_id.hpp"
#include "minorctl/platform/socketcan.hpp"
#include "minorctl/tools/command_line.hpp"
#include "minorctl/tools/cycle_timing.hpp"

namespace {

using namespace minorctl;

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

struct Direction {
  const char* name;
  platform::SocketCan* from;
  platform::SocketCan* to;
  can::Impairment<256> impairment;
  std::uint64_t send_failures = 0;
  std::uint64_t silenced = 0;  // frames of a --silence identifier, lost
  void send(const can::Frame& f) {
    if (to->send(f) != can::IoStatus::kOk) ++send_failures;
  }
};

void report(const Direction& d) {
  const can::ImpairmentCounts& n = d.impairment.counts();
  std::fprintf(
      stderr,
      "minorctl-impair: %s: frames %llu, passed %llu, dropped %llu, duplicated %llu, reordered "
      "%llu, "
      "corrupted %llu, delayed %llu (queue full %llu, still held %zu), silenced %llu, send "
      "failures %llu\n",
      d.name, static_cast<unsigned long long>(n.frames), static_cast<unsigned long long>(n.passed),
      static_cast<unsigned long long>(n.dropped), static_cast<unsigned long long>(n.duplicated),
      static_cast<unsigned long long>(n.reordered), static_cast<unsigned long long>(n.corrupted),
      static_cast<unsigned long long>(n.delayed), static_cast<unsigned long long>(n.overflowed),
      d.impairment.delayed_pending(), static_cast<unsigned long long>(d.silenced),
      static_cast<unsigned long long>(d.send_failures));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "minorctl-impair: drop, duplicate, reorder, corrupt and delay CAN frames between two "
      "interfaces",
      "minorctl-impair"};
  std::string ctrl_iface = "vcan4";
  std::string plant_iface = "vcan3";
  std::string direction = "both";
  can::ImpairmentConfig cfg;
  unsigned cycle_id = static_cast<unsigned>(canopen::FunctionCode::kSync);
  double run_for_s = 0;
  std::uint64_t start_after_cycles = 0;
  std::vector<unsigned> silenced_ids;
  app.add_option("--ctrl-iface", ctrl_iface, "the controller's interface")->capture_default_str();
  app.add_option("--plant-iface", plant_iface, "the drives' interface")->capture_default_str();
  app.add_option("--direction", direction, "which way frames are impaired: both|to-plant|to-ctrl")
      ->capture_default_str();
  app.add_option("--drop", cfg.drop, "probability that a frame is lost")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--duplicate", cfg.duplicate, "probability that a frame arrives twice")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--reorder", cfg.reorder, "probability that a frame arrives after the next one")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--corrupt", cfg.corrupt, "probability that one bit of a frame's payload flips")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--delay", cfg.delay,
                 "probability that a frame is held back --delay-cycles cycles")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--delay-cycles", cfg.delay_cycles, "cycles a delayed frame is held back")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  app.add_option("--silence", silenced_ids,
                 "identifiers whose every frame is lost (a broken node or cable), comma separated")
      ->delimiter(',')
      ->check(CLI::Range(0u, 0x7FFu));
  app.add_option("--seed", cfg.seed, "seed of the impairment draws")->capture_default_str();
  app.add_option("--cycle-id", cycle_id,
                 "identifier of the frame that marks a cycle, from the controller")
      ->capture_default_str()
      ->check(CLI::Range(0u, 0x7FFu));
  app.add_option("--start-after-cycles", start_after_cycles,
                 "forward unimpaired until this many cycles have passed (the start-up and enabling "
                 "stay clean)")
      ->capture_default_str();
  app.add_option("--run-for", run_for_s,
                 "exit after this many wall-clock seconds (0: until SIGINT/SIGTERM)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e6));
  if (const auto status = tools::parse_command_line(app, argc, argv, "minorctl-impair"))
    return *status;
  if (!can::valid(cfg)) {
    std::fprintf(stderr, "minorctl-impair: error: the rates must add up to at most 1\n");
    return 2;
  }
  if (direction != "both" && direction != "to-plant" && direction != "to-ctrl") {
    std::fprintf(stderr,
                 "minorctl-impair: error: --direction: '%s' is not both, to-plant or to-ctrl\n",
                 direction.c_str());
    return 2;
  }
  if (ctrl_iface == plant_iface) {
    std::fprintf(stderr, "minorctl-impair: error: --ctrl-iface and --plant-iface are both '%s'\n",
                 ctrl_iface.c_str());
    return 2;
  }
  platform::SocketCan ctrl = platform::SocketCan::open(ctrl_iface);
  platform::SocketCan plant = platform::SocketCan::open(plant_iface);
  for (const platform::SocketCan* s : {&ctrl, &plant}) {
    if (!s->is_open()) {
      std::fprintf(stderr, "minorctl-impair: error: %s\n", s->error_message());
      return 1;
    }
  }
  const can::ImpairmentConfig none{};
  can::ImpairmentConfig to_ctrl_cfg = cfg;
  to_ctrl_cfg.seed = cfg.seed ^ 0x5DEECE66Dull;  // the two directions draw from their own streams
  Direction to_plant{"to plant", &ctrl, &plant,
                     can::Impairment<256>(direction == "to-ctrl" ? none : cfg)};
  Direction to_ctrl{"to ctrl", &plant, &ctrl,
                    can::Impairment<256>(direction == "to-plant" ? none : to_ctrl_cfg)};
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::fprintf(stderr,
               "minorctl-impair: %s <-> %s (drop %g, duplicate %g, reorder %g, corrupt %g, delay "
               "%g x %u cycles, %s, "
               "from cycle %llu)\n",
               ctrl_iface.c_str(), plant_iface.c_str(), cfg.drop, cfg.duplicate, cfg.reorder,
               cfg.corrupt, cfg.delay, cfg.delay_cycles, direction.c_str(),
               static_cast<unsigned long long>(start_after_cycles + 1));

  const std::int64_t start_ns = tools::monotonic_ns();
  int status = 0;
  std::uint64_t cycles = 0;
  while (!g_stop) {
    if (run_for_s > 0 && static_cast<double>(tools::monotonic_ns() - start_ns) > run_for_s * 1e9)
      break;
    pollfd fds[2] = {{ctrl.native_handle(), POLLIN, 0}, {plant.native_handle(), POLLIN, 0}};
    if (::poll(fds, 2, 100) < 0) continue;  // EINTR: the signal is seen at the loop's head
    for (Direction* d : {&to_plant, &to_ctrl}) {
      can::Received rx;
      can::IoStatus st;
      while ((st = d->from->receive(rx, 0)) == can::IoStatus::kOk) {
        if (rx.event != can::BusEvent::kNone) continue;  // error frames stay on their own bus
        if (d == &to_plant && rx.frame.id == cycle_id) {
          // The cycle boundary comes first: what is due goes out before the frame that marks it.
          ++cycles;
          to_plant.impairment.tick([&](const can::Frame& f) { to_plant.send(f); });
          to_ctrl.impairment.tick([&](const can::Frame& f) { to_ctrl.send(f); });
        }
        if (cycles <= start_after_cycles) {
          d->send(rx.frame);
        } else if (std::find(silenced_ids.begin(), silenced_ids.end(), rx.frame.id) !=
                   silenced_ids.end()) {
          ++d->silenced;
        } else {
          d->impairment.on_frame(rx.frame, [&](const can::Frame& f) { d->send(f); });
        }
      }
      if (st != can::IoStatus::kTimeout) {
        std::fprintf(stderr, "minorctl-impair: error: receive on %s failed: %s\n",
                     d->from->interface_name(), d->from->error_message());
        status = 1;
        g_stop = 1;
      }
    }
  }
  std::fprintf(stderr, "minorctl-impair: stopped after %llu cycles\n",
               static_cast<unsigned long long>(cycles));
  report(to_plant);
  report(to_ctrl);
  return status;
}
