#include "input/human_operator.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "input/scripted_pilot.hpp"

using namespace pav::input;

namespace {

// A task pilot whose wish steps: level hover until t_step, then a pitch of 0.2 rad.
class StepTask : public Pilot {
 public:
  explicit StepTask(double t_step) : t_step_(t_step) {}
  PilotSample sample(std::int64_t, double t, const pav::vehicle::VehicleState&) override {
    PilotSample s;
    s.command = {0.0, t >= t_step_ ? 0.2 : 0.0, 0.0, 4.0 * 9.80665};
    return s;
  }
  PilotInfo info() const override { return {"step", "", "", ""}; }

 private:
  double t_step_;
};

// An operator without remnant, with this reaction delay and neuromuscular lag [s].
OperatorParams noiseless(double reaction_delay_s, double neuromuscular_lag_s) {
  OperatorParams p;
  p.reaction_delay_s = reaction_delay_s;
  p.neuromuscular_lag_s = neuromuscular_lag_s;
  p.remnant_std = 0.0;
  return p;
}

std::vector<PilotSample> run(const OperatorParams& p, double seconds, double t_step = 1.0) {
  HumanOperatorPilot op(std::make_unique<StepTask>(t_step), p, {});
  std::vector<PilotSample> out;
  const pav::vehicle::VehicleState s;
  for (std::int64_t k = 0; k * 5 <= static_cast<std::int64_t>(seconds * 1000); ++k) {
    out.push_back(op.sample(k * 5, static_cast<double>(k * 5) * 0.001, s));
  }
  return out;
}

}  // namespace

TEST_CASE("operator step response: nothing until the reaction delay, then the neuromuscular lag", "[unit]") {
  const OperatorParams p = noiseless(0.25, 0.1);
  const auto out = run(p, 3.0);
  // Control ticks every 5 ms: index i is t = i * 5 ms. The step is at t = 1 s (index 200).
  for (std::size_t i = 0; i <= 250; ++i) REQUIRE(out[i].command.pitch_rad == 0.0);  // up to t = 1.25 s
  CHECK(out[251].command.pitch_rad > 0.0);                                          // then it reacts
  // One lag constant after the reaction: 1 - e^-1 of the step (first order, exact for held input).
  CHECK(out[270].command.pitch_rad == Approx(0.2 * (1.0 - std::exp(-1.0))).epsilon(1e-9));
  // The reaction delay read back from the response: the last tick still at zero.
  std::size_t last_zero = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (out[i].command.pitch_rad == 0.0) last_zero = i;
  }
  CHECK(static_cast<double>(last_zero) * 0.005 - 1.0 == Approx(p.reaction_delay_s));
  CHECK(out.back().command.pitch_rad == Approx(0.2).epsilon(1e-6));
  CHECK(out.back().command.thrust_n == Approx(4.0 * 9.80665));  // trim passes through untouched
}

TEST_CASE("operator gain scales the response, and without delay it reacts in the same tick", "[unit]") {
  OperatorParams p = noiseless(0.0, 0.0);
  p.gain = 0.5;
  const auto out = run(p, 1.5);
  CHECK(out[199].command.pitch_rad == 0.0);
  CHECK(out[200].command.pitch_rad == Approx(0.1));
}

TEST_CASE("remnant: seeded, reproducible, with the stationary spread asked for", "[unit]") {
  OperatorParams p;
  p.reaction_delay_s = 0.2;
  p.remnant_std = 0.05;
  p.remnant_lag_s = 0.2;
  p.seed = 42;
  const auto a = run(p, 120.0, 1e9);  // the task never moves: the output is remnant alone (through no lag)
  const auto b = run(p, 120.0, 1e9);
  p.seed = 43;
  const auto c = run(p, 120.0, 1e9);
  double sum2 = 0.0;
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    REQUIRE(a[i].command.roll_rad == b[i].command.roll_rad);
    differs = differs || a[i].command.roll_rad != c[i].command.roll_rad;
    const double stick = a[i].command.roll_rad / pav::vehicle::CommandLimits{}.max_tilt_rad;
    sum2 += stick * stick;
  }
  CHECK(differs);
  // 120 s over a 0.2 s correlation time is ~300 independent samples: the spread is within ~15 %.
  CHECK(std::sqrt(sum2 / static_cast<double>(a.size())) == Approx(0.05).epsilon(0.2));
}

TEST_CASE("participants: picked by id or index, seeds derived from the session seed", "[unit]") {
  ScriptSpec spec;
  spec.name = "study";
  spec.task = ScriptTask::kCareless;
  spec.human = true;
  OperatorParams a, b;
  a.id = "novice";
  a.seed = 0;
  b.id = "expert";
  b.seed = 0;
  spec.participants = {a, b};
  const pav::vehicle::VehicleModel model;
  CHECK(makeScriptedPilot(spec, model, "expert", 1)->info().mapping.find("participant expert") !=
        std::string::npos);
  CHECK(makeScriptedPilot(spec, model, "1", 1)->info().mapping.find("participant expert") !=
        std::string::npos);
  CHECK(makeScriptedPilot(spec, model, "", 1)->info().mapping.find("participant novice") !=
        std::string::npos);
  CHECK(makeScriptedPilot(spec, model, "", 1)->info().type == "operator(careless)");
  CHECK_THROWS_WITH(makeScriptedPilot(spec, model, "nobody", 1), Catch::Contains("novice, expert"));
  CHECK_THROWS_WITH(makeScriptedPilot(spec, model, "2", 1), Catch::Contains("no such participant"));
  const auto seed_of = [&](const std::string& who, std::uint64_t session) {
    const auto info = makeScriptedPilot(spec, model, who, session)->info().mapping;
    return info.substr(info.find("seed "));
  };
  CHECK(seed_of("novice", 1) != seed_of("expert", 1));
  CHECK(seed_of("novice", 1) != seed_of("novice", 2));
  CHECK(seed_of("novice", 1) == seed_of("novice", 1));
  spec.human = false;
  CHECK_THROWS_WITH(makeScriptedPilot(spec, model, "novice", 1), Catch::Contains("no participants"));
}

TEST_CASE("operator parameters are validated with the participant's id", "[unit]") {
  OperatorParams p;
  p.id = "p7";
  p.reaction_delay_s = -0.1;
  CHECK_THROWS_WITH(validate(p), Catch::Contains("participant p7: reaction_delay = -0.1"));
}
