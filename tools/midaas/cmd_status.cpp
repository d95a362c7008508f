// `midaas status [--dds-domain N] [--dds-loopback] [--seconds T] [--count N]`: a ground station's
// view of a flight computer's adaptation thread. Subscribes to its status topic (reliable,
// transient-local, in order: the last verdicts arrive on joining) and prints one line per status:
// kind, cycle, set version, identified modes, targets, stage times, excitation, why. Stops after
// T seconds, or after N statuses (exit 1 when fewer arrived); says so when statuses were lost.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "hal/dds/dds_link.hpp"
#include "tools/midaas/command.hpp"

namespace {

struct StatusOptions {
  int domain = 0;
  bool loopback = false;
  double seconds = 60.0;
  int count = 0;
};

void print(const midaas::hal::AdaptationStatus& s) {
  const bool rollback = s.kind == midaas::hal::AdaptationStatus::Kind::rollback;
  std::printf("status %llu: %s cycle %llu (%s, %s %.2f s) set %llu",
              static_cast<unsigned long long>(s.sequence), midaas::hal::kind_name(s.kind),
              static_cast<unsigned long long>(s.cycle), s.trigger.data(), rollback ? "at" : "to",
              s.window_end_s, static_cast<unsigned long long>(s.gain_version));
  if (rollback) {
    std::printf(" | flexible %.3g -> %.3g", s.flexible_level_before, s.flexible_level_now);
  } else {
    std::printf(" | modes");
    for (std::uint32_t i = 0; i < s.mode_count; ++i)
      std::printf(" %.2f Hz/%.4f", s.mode_hz[i], s.mode_damping[i]);
    std::printf(" | targets");
    for (std::uint32_t i = 0; i < s.target_count; ++i) {
      std::printf(" %.2f Hz %.4f->%.4f %s", s.target_hz[i], s.target_open_damping[i],
                  s.target_damping[i], midaas::hal::target_status_name(s.target_status[i]));
    }
    std::printf(" | %u checks | stages", s.checks);
    for (std::uint32_t i = 0; i < s.stage_count; ++i)
      std::printf(" %s %.0f ms", s.stage_name[i].data(), 1e3 * s.stage_seconds[i]);
    std::printf(" | excitation %.4f rad", s.excitation_rms_rad);
  }
  if (s.text[0] != '\0')
    std::printf(" | %s", s.text.data());
  std::printf("\n");
  std::fflush(stdout);
}

void run(const StatusOptions& o) {
  midaas::hal::dds::DdsLinkConfig c;
  c.domain_id = static_cast<std::uint32_t>(o.domain);
  if (o.loopback)
    c.config_xml = midaas::hal::dds::loopback_config_xml();
  auto source = midaas::hal::dds::open_status_subscriber(c);
  if (!source.ok()) {
    std::fprintf(stderr, "midaas status: %s\n", source.error().message.c_str());
    throw midaas::cli::CommandFailed(2);
  }
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.seconds);
  int received = 0;
  midaas::hal::AdaptationStatus s;
  while (std::chrono::steady_clock::now() < end && (o.count == 0 || received < o.count)) {
    if ((*source)->next(s)) {
      ++received;
      print(s);
      continue;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (const auto lost = (*source)->stats().rejected; lost > 0) {
    std::fprintf(stderr, "midaas status: %llu statuses malformed or not taken in time, lost\n",
                 static_cast<unsigned long long>(lost));
  }
  if (o.count > 0 && received < o.count) {
    std::fprintf(stderr, "midaas status: %d of %d statuses in %.0f s\n", received, o.count,
                 o.seconds);
    throw midaas::cli::CommandFailed(1);
  }
}

void setup(CLI::App& root) {
  auto o = std::make_shared<StatusOptions>();
  CLI::App* cmd =
      root.add_subcommand("status", "Print a flight computer's adaptation status (DDS)");
  cmd->add_option("--dds-domain", o->domain, "DDS domain")->check(CLI::Range(0, 232));
  cmd->add_flag("--dds-loopback", o->loopback, "restrict DDS to the loopback interface");
  cmd->add_option("--seconds", o->seconds, "how long to listen")->check(CLI::PositiveNumber);
  cmd->add_option("--count", o->count, "stop after this many statuses (0: listen --seconds)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([o] { run(*o); });
}

const midaas::cli::Registration reg{&setup};

}  // namespace
