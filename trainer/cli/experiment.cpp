// pavtrainer experiment: the paper's Section VI, a stationary sensor and a moving figure; forces and inputs
// over time, in the session and as a plot.
#include <cstdio>

#include "recordings/json/scenario_file.hpp"
#include "trainer/cli/common.hpp"
#include "trainer/cli/options.hpp"
#include "trainer/session/assets.hpp"
#include "trainer/session/optical_axes.hpp"
#include "trainer/session/recorded.hpp"

namespace pav::cli {
namespace {

struct ExperimentOptions {
  std::string scenario, record, plot, sensor;
  std::optional<double> duration;
  bool overwrite = false;
};

int experiment(ExperimentOptions o) {
  o.scenario = trainer::resolveDataFile("--scenario", o.scenario, "scenarios");  // a path, or a built-in name
  checkFiles({{"--scenario", o.scenario}},
             {{"--record", o.record, recordings::OutputKind::kSessionWithJournal},
              {"--plot", o.plot, recordings::OutputKind::kDerived}},
             o.overwrite);
  auto scenario = recordings::loadScenario(o.scenario);
  applySensor(scenario, o.sensor);
  applyDuration(scenario, o.duration);
  trainer::RecordedRequest rq;
  rq.scenario = scenario;
  rq.record_path = o.record;
  rq.overwrite = o.overwrite;
  rq.keep_frames = true;  // the statistics and the plot read them (an experiment lasts seconds)
  rq.stamp.scenario_path = o.scenario;
  const auto result = trainer::runRecorded(rq);
  const auto& session = result.session;
  if (!o.plot.empty()) trainer::writeOpticalAxesPlot(session, o.plot);
  const auto st = trainer::opticalAxesStats(session);
  std::printf("experiment   %s (%s sensor, %.1f s, %zu frames, %zu with points in the SOI)\n",
              scenario.name.c_str(), session.sensor.c_str(), session.summary.duration_s, st.frames,
              st.frames_in_soi);
  std::printf("nearest      %s to the nearest cloud point\n",
              fmt(session.summary.min_closest_point_m, "m").c_str());
  std::printf("optical axis %10s %10s %10s %10s %10s %10s %9s\n", "F min", "F max", "F mean", "u min",
              "u max", "u mean", "dominant");
  const char* names[3] = {"x (roll)", "y (-thrust)", "z (pitch)"};
  for (int k = 0; k < 3; ++k) {
    const auto& a = st.axis[k];
    std::printf("%-12s %10.3f %10.3f %10.3f %10.3f %10.3f %10.3f %8.0f%%\n", names[k], a.f_min, a.f_max,
                a.f_mean, a.u_min, a.u_max, a.u_mean, 100.0 * a.dominant_share);
  }
  if (!o.record.empty())
    std::printf("recorded     %s (%zu events)\n", o.record.c_str(), session.events.size());
  if (!o.plot.empty()) std::printf("plot         %s\n", o.plot.c_str());
  if (st.frames_in_soi == 0) {
    // A flat-zero result is no finding: say so (a points sensor over figures without sampled points, a
    // figure that never comes within r_soi).
    std::fprintf(stderr,
                 "pavtrainer: warning: no point ever entered the SOI (r_soi %g m): forces and inputs are 0 "
                 "throughout; check the sensor (%s) sees the figure\n",
                 scenario.field.r_soi_m, session.sensor.c_str());
  }
  return result.signal ? 128 + result.signal : 0;
}

}  // namespace

Command addExperimentCommand(CLI::App& app) {
  auto o = std::make_shared<ExperimentOptions>();
  auto* c = app.add_subcommand("experiment", "the paper's stationary-sensor experiments: forces and inputs");
  c->add_option("--scenario", o->scenario, "scenario JSON, or a built-in name (experiment-up-down, ...)")
      ->required();
  addRecordOption(*c, o->record, "write the session JSON here (journal beside it while running)");
  c->add_option("--plot", o->plot, "forces and control inputs over time as a PNG");
  addScenarioChoices(*c, o->duration, o->sensor);
  c->add_flag("--overwrite", o->overwrite,
              "replace an existing --record session and discard its left journal");
  return {c, [o] { return experiment(*o); }};
}

}  // namespace pav::cli
