// analyze's per-session lines: nothing without sessions that have them, a header then a line each, and a path
// of any length kept whole.
#include "recordings/analysis/tables.hpp"

#include <catch2/catch.hpp>
#include <string>

using namespace pav::recordings;

TEST_CASE("analyze's airspace and cue lines: none without rows, the path kept whole", "[unit]") {
  CHECK(airspaceTable({}).empty());
  CHECK(cueStatsTable({}).empty());
  AirspaceMetrics m;
  m.gates = 3;
  m.gates_passed = 2;
  m.airway_deviation_rms_m = 0.25;
  const std::string long_path = std::string(2000, 'd') + "/session.json";
  const auto text = airspaceTable({{long_path, m}, {"b.json", m}});
  CHECK(text.rfind("\nairspace: gates passed", 0) == 0);
  CHECK(text.find(long_path + ": gates 2/0/0 of 3; airway 0.25/- m") != std::string::npos);
  CHECK(text.find("\nb.json: gates 2/0/0 of 3;") != std::string::npos);

  pav::haptics::CueStats st;
  st.mean_abs = {0.5, 0.25, 0.0};
  st.sign_reversals = {1, 2, 3};
  const auto cues = cueStatsTable({{long_path, "force", st}});
  CHECK(cues.rfind("\nhaptic cues (full scale;", 0) == 0);
  CHECK(cues.find("...") == std::string::npos);
  CHECK(cues.find(std::string(31 - 13, 'd') + "/session.json force      0.500/0.250/0.000") !=
        std::string::npos);
  CHECK(cues.find("1/2/3\n") != std::string::npos);
}
