// pavtrainer scenarios: the built-in scenarios, one line each: name, what it trains, duration, and the pilot
// CI flies it with (its route through the gates when it has one, else its own scripted pilot).
#include <cstdio>

#include "recordings/json/scenario_file.hpp"
#include "trainer/cli/common.hpp"
#include "trainer/session/assets.hpp"

namespace pav::cli {
namespace {

// What a scenario trains: its own line, else its description's first sentence.
std::string trains(const recordings::Scenario& sc) {
  if (!sc.trains.empty()) return sc.trains;
  const auto dot = sc.description.find(". ");
  return dot == std::string::npos ? sc.description : sc.description.substr(0, dot + 1);
}

int list() {
  const auto& data = trainer::dataDir();
  std::printf("%-28s %9s  %-16s %s\n", "name", "duration", "pilot", "what it trains");
  for (const auto& name : trainer::builtinNames(data, "scenarios")) {
    const auto sc = recordings::loadScenario(trainer::resolveDataFile("--scenario", name, "scenarios", data));
    const bool route = !sc.airspace.route_W.empty() || !sc.airspace.gates.empty();
    const bool experiment = name.rfind("experiment-", 0) == 0;
    std::printf("%-28s %7.0f s  %-16s %s\n", name.c_str(), sc.duration_s,
                experiment ? "(experiment)"
                : route    ? "airway-autopilot"
                           : "cruise",
                trains(sc).c_str());
  }
  return 0;
}

}  // namespace

Command addScenariosCommand(CLI::App& app) {
  auto* c =
      app.add_subcommand("scenarios", "the built-in scenarios: name, duration, pilot, what each trains");
  return {c, [] { return list(); }};
}

}  // namespace pav::cli
