// pavtrainer haptics listen: the reference receiver of the haptic UDP stream (haptics/README.md).
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "haptics/receiver.hpp"
#include "haptics/udp.hpp"
#include "recordings/scenario/config_error.hpp"
#include "trainer/cli/common.hpp"

namespace pav::cli {
namespace {

using recordings::ConfigError;

struct ListenOptions {
  std::string port;  // text: parsed strictly (CLI11 would take "-1" for an option, "1e3" for 1000)
  long long count = 0;
  bool json = false;
  std::string bind = "127.0.0.1";
  int fade_periods = 10;
  double max_age_s = 0.25;
  std::optional<double> timeout_s;
};

std::string flagNames(std::uint16_t f) {
  std::string s;
  const auto add = [&](std::uint16_t bit, const char* name) {
    if (f & bit) s += (s.empty() ? "" : ",") + std::string(name);
  };
  add(haptics::kFlagValid, "valid");
  add(haptics::kFlagSaturated, "saturated");
  add(haptics::kFlagActive, "active");
  add(haptics::kFlagSessionEnd, "session_end");
  return s.empty() ? "none" : s;
}

void report(const haptics::Receiver& r, double t_s, bool json, const char* ended) {
  const auto& st = r.stats();
  const auto out = r.output(haptics::monotonicS());
  const auto& p = out.packet;
  const auto lat = r.latency_s();
  if (json) {
    std::printf(
        "{\"t_s\": %.3f, \"rate_hz\": %.2f, \"loss\": %.6f, \"latency_s\": %s, \"datagrams\": %lld, "
        "\"accepted\": %lld, \"lost\": %lld, \"bad_checksum\": %lld, \"malformed\": %lld, \"stale\": %lld, "
        "\"future\": %lld, \"out_of_order\": %lld, \"resyncs\": %lld, \"sequence\": %u, \"sim_time_s\": "
        "%.9g, \"fade\": %.4f, \"force_n\": [%.6g, "
        "%.6g, %.6g], \"torque_nm\": [%.6g, %.6g, %.6g], \"stiffness_npm\": %.6g, \"damping_nspm\": %.6g, "
        "\"vibration\": %.6g, \"flags\": %u, \"session_end\": %s%s%s%s}\n",
        t_s, r.rate_hz(), r.loss(), lat ? std::to_string(*lat).c_str() : "null",
        static_cast<long long>(st.datagrams), static_cast<long long>(st.accepted),
        static_cast<long long>(st.lost), static_cast<long long>(st.bad_checksum),
        static_cast<long long>(st.malformed), static_cast<long long>(st.stale),
        static_cast<long long>(st.future), static_cast<long long>(st.out_of_order),
        static_cast<long long>(st.resyncs), p.sequence, p.sim_time_s, out.fade, p.force_n[0], p.force_n[1],
        p.force_n[2], p.torque_nm[0], p.torque_nm[1], p.torque_nm[2], p.stiffness_npm, p.damping_nspm,
        p.vibration, p.flags, st.session_end ? "true" : "false", ended ? ", \"ended_by\": \"" : "",
        ended ? ended : "", ended ? "\"" : "");
  } else {
    std::printf(
        "t %7.2f s  rate %7.1f Hz  loss %6.2f %%  latency %s  rejected: checksum %lld, malformed %lld, stale "
        "%lld, future %lld, out-of-order %lld | seq %u  sim %.6g s  force [%.3f %.3f %.3f] N  torque [%.3f "
        "%.3f %.3f] N m "
        " "
        "stiffness %.1f N/m  damping %.2f N s/m  vibration %.3f  fade %.2f  %s\n",
        t_s, r.rate_hz(), 100.0 * r.loss(), lat ? (std::to_string(*lat * 1e3) + " ms").c_str() : "n/a",
        static_cast<long long>(st.bad_checksum), static_cast<long long>(st.malformed),
        static_cast<long long>(st.stale), static_cast<long long>(st.future),
        static_cast<long long>(st.out_of_order), p.sequence, p.sim_time_s, p.force_n[0], p.force_n[1],
        p.force_n[2], p.torque_nm[0], p.torque_nm[1], p.torque_nm[2], p.stiffness_npm, p.damping_nspm,
        p.vibration, out.fade, flagNames(p.flags).c_str());
    if (ended) {
      std::printf(
          "ended by %s: %lld datagrams, %lld accepted, %lld lost, %lld bad checksum, %lld malformed, "
          "%lld stale, %lld from the future, %lld out of order\n",
          ended, static_cast<long long>(st.datagrams), static_cast<long long>(st.accepted),
          static_cast<long long>(st.lost), static_cast<long long>(st.bad_checksum),
          static_cast<long long>(st.malformed), static_cast<long long>(st.stale),
          static_cast<long long>(st.future), static_cast<long long>(st.out_of_order));
    }
  }
  std::fflush(stdout);
}

int listen(const ListenOptions& o) {
  const auto bad = [](const char* option, const std::string& value, const char* rule) {
    return ConfigError("(command line)", option, value.substr(0, 40), rule);
  };
  int port = 0;
  {
    const auto* end = o.port.data() + o.port.size();
    const auto [p, ec] = std::from_chars(o.port.data(), end, port);
    if (o.port.empty() || ec != std::errc() || p != end || port < 1 || port > 65535)
      throw bad("--port", o.port, "must be an integer in [1, 65535]");
  }
  if (o.count < 0) throw bad("--count", std::to_string(o.count), "must be >= 0 (0: until the session ends)");
  if (o.fade_periods < 1 || o.fade_periods > 1000000)
    throw bad("--fade-periods", std::to_string(o.fade_periods), "must be in [1, 1000000]");
  if (!(std::isfinite(o.max_age_s) && o.max_age_s > 0))
    throw bad("--max-age", std::to_string(o.max_age_s), "must be a finite number > 0 s");
  if (o.timeout_s && !(std::isfinite(*o.timeout_s) && *o.timeout_s > 0))
    throw bad("--timeout", std::to_string(*o.timeout_s), "must be a finite number > 0 s");

  haptics::UdpReceiver rx(o.bind, port, "--port");  // taken, unresolvable: std::invalid_argument, exit 2
  haptics::Receiver r({o.fade_periods, o.max_age_s});
  std::vector<std::uint8_t> buf(2048);
  const double start = haptics::monotonicS();
  double next_report = start + 1.0;
  if (!o.json) std::printf("listening on %s:%d\n", o.bind.c_str(), port);
  std::fflush(stdout);
  for (;;) {
    const double now = haptics::monotonicS();
    double wait = std::min(next_report - now, 0.05);
    if (o.timeout_s) wait = std::min(wait, start + *o.timeout_s - now);
    if (const auto n = rx.receive(buf, wait)) {
      const auto verdict = r.offer(std::span(buf.data(), std::min(*n, buf.size())), haptics::monotonicS(),
                                   haptics::realtimeNs());
      if (verdict == haptics::Receiver::Verdict::kAccepted) {
        if (r.stats().session_end) {
          report(r, haptics::monotonicS() - start, o.json, "session end");
          return 0;
        }
        if (o.count > 0 && r.stats().accepted >= o.count) {
          report(r, haptics::monotonicS() - start, o.json, "count");
          return 0;
        }
      }
    }
    const double t = haptics::monotonicS();
    if (t >= next_report) {
      report(r, t - start, o.json, nullptr);
      next_report += 1.0;
    }
    if (o.timeout_s && t - start >= *o.timeout_s) {
      report(r, t - start, o.json, "timeout");
      std::fprintf(stderr, "pavtrainer: haptics listen: no session end%s within %g s\n",
                   o.count > 0 ? " or --count packets" : "", *o.timeout_s);
      return 1;
    }
  }
}

}  // namespace

Command addHapticsCommand(CLI::App& app) {
  auto o = std::make_shared<ListenOptions>();
  auto* c = app.add_subcommand("haptics", "the haptic cue stream (haptics/README.md)");
  c->require_subcommand(1);
  auto* l = c->add_subcommand("listen", "the reference receiver: decode, check and print the UDP stream");
  l->add_option("--port", o->port, "UDP port to listen on, 1..65535")->required();
  l->add_option("--count", o->count, "exit 0 after this many accepted packets (default: at the session end)");
  l->add_flag("--json", o->json, "one JSON object per report line");
  l->add_option("--bind", o->bind, "address to bind (default 127.0.0.1)");
  l->add_option("--fade-periods", o->fade_periods,
                "fade the output to zero over this many missed periods (10)");
  l->add_option("--max-age", o->max_age_s, "a packet older than this at arrival is stale [s] (0.25)");
  l->add_option("--timeout", o->timeout_s, "exit 1 if nothing ends the stream within this many seconds");
  return {c, [o] { return listen(*o); }};
}

}  // namespace pav::cli
