#include "recordings/analysis/lesson.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <regex>
#include <sstream>
#include <tuple>
#include <utility>

#include "recordings/analysis/debrief.hpp"
#include "recordings/json/detail/json_read.hpp"
#include "recordings/json/detail/sagat_json.hpp"
#include "recordings/scenario/airspace_geometry.hpp"
#include "recordings/scenario/scenario.hpp"
#include "recordings/session/extra_fields.hpp"

namespace pav::recordings {
namespace {

using nlohmann::json;

constexpr double kMaxPoints = 1e6;

std::string fmt(const char* pattern, double a, double b = 0.0, double c = 0.0) {
  char buf[200];
  std::snprintf(buf, sizeof buf, pattern, a, b, c);
  return buf;
}

std::string at(double t_s) {
  return fmt(" at t = %.2f s", t_s);
}

void optionalPositive(detail::ObjectReader& r, const char* key, std::optional<double>& out,
                      const char* rule) {
  if (!r.has(key)) return;
  double v = 0.0;
  r.number(key, v, rule);
  out = v;
}

// What the lesson is: its name, task, place in the course, scenario and the pilot that passes it.
void readIdentity(detail::ObjectReader& r, const json& j, LessonSpec& s) {
  std::string format;
  r.string("format", format);
  if (format != kLessonFormat)
    r.fail("format", r.has("format") ? j.at("format") : json("(missing)"),
           std::string("must be \"") + kLessonFormat + "\"");
  r.at("name");
  r.string("name", s.name);
  if (!std::regex_match(s.name, std::regex("[a-z0-9][a-z0-9-]{0,63}")))
    r.fail("name", j.at("name"), "must be 1-64 characters of a-z, 0-9 and '-', not starting with '-'");
  r.string("title", s.title);
  r.string("trains", s.trains);
  r.at("task");
  r.string("task", s.task);
  if (s.task.empty()) r.fail("task", j.at("task"), "must say what to do");
  r.integer("order", s.order, 0, 1000);
  r.at("scenario");
  r.string("scenario", s.scenario);
  if (s.scenario.empty()) r.fail("scenario", j.at("scenario"), "must name a built-in scenario or a file");
  r.string("pilot", s.pilot);
  if (!s.pilot.empty() && s.pilot != "cruise" && s.pilot.rfind("script:", 0) != 0)
    r.fail("pilot", j.at("pilot"), "must be cruise or script:FILE|NAME (the scripted pilot that passes it)");
}

// How long it flies and the time limit.
void readTiming(detail::ObjectReader& r, const json& j, LessonSpec& s) {
  optionalPositive(r, "duration", s.duration_s, ">0");
  // The bounds of fly --duration and a scenario's duration: a lesson must not fly (and journal) for weeks.
  const std::string day = fmt("%g", kMaxDuration_s);
  if (s.duration_s && !(*s.duration_s > 0.0 && *s.duration_s <= kMaxDuration_s))
    r.fail("duration", j.at("duration"), "must be in (0, " + day + "] s (a day at most)");
  r.at("time_limit");
  r.number("time_limit", s.time_limit_s, ">0");
  if (!(s.time_limit_s > 0.0 && s.time_limit_s <= kMaxDuration_s))
    r.fail("time_limit", j.at("time_limit"), "must be in (0, " + day + "] s (a day at most)");
  if (s.duration_s && *s.duration_s < s.time_limit_s)
    r.fail("duration", j.at("duration"),
           "must be >= time_limit = " + fmt("%g", s.time_limit_s) + " (the flight must last the limit)");
}

void readAssist(detail::ObjectReader& r, const json& j, LessonSpec& s) {
  std::string assist = "any";
  r.string("assist", assist);
  if (assist == "on")
    s.assist = LessonAssist::kOn;
  else if (assist == "off")
    s.assist = LessonAssist::kOff;
  else if (assist != "any")
    r.fail("assist", j.at("assist"), "must be \"any\", \"on\" or \"off\"");
  r.string("flight_mode", s.flight_mode);
  if (r.has("flight_mode") && s.flight_mode != "manual" && s.flight_mode != "altitude" &&
      s.flight_mode != "position")
    r.fail("flight_mode", j.at("flight_mode"), "must be \"manual\", \"altitude\" or \"position\"");
  if (r.has("sagat"))
    std::tie(s.sagat, s.sagat_queries) =
        detail::sagatBlockOptions(r.at("sagat"), r.file(), r.fieldName("sagat"));
}

void readCriteria(detail::ObjectReader& c, LessonSpec& s) {
  c.boolean("gates", s.gates);
  c.boolean("gates_in_order", s.gates_in_order);
  if (c.has("corridor")) {
    auto k = c.child("corridor");
    k.at("max_deviation");
    optionalPositive(k, "max_deviation", s.corridor_max_deviation_m, ">=0");
    double outside = 0.0;
    k.number("max_time_outside", outside, ">=0");
    s.corridor_max_time_outside_s = outside;
    k.finish();
  }
  optionalPositive(c, "min_clearance", s.min_clearance_m, ">=0");
  c.boolean("separation", s.separation);
  c.finish();
}

constexpr std::pair<const char*, double LessonScore::*> kScoreKeys[] = {
    {"gate", &LessonScore::gate},
    {"criterion", &LessonScore::criterion},
    {"per_s_outside", &LessonScore::per_s_outside},
    {"per_los", &LessonScore::per_los},
    {"per_collision", &LessonScore::per_collision},
    {"per_geofence", &LessonScore::per_geofence}};

void readScore(detail::ObjectReader& k, const json& score, LessonScore& s) {
  for (const auto& [key, member] : kScoreKeys) k.number(key, s.*member, ">=0");
  // Points are counted in thousands at most: 1e308 a gate would sum to infinity (a score of inf of inf).
  for (const auto& [key, member] : kScoreKeys)
    if (score.contains(key) && !(s.*member <= kMaxPoints))
      k.fail(key, score.at(key), "must be in [0, 1000000] points");
  k.finish();
}

LessonSpec fromJson(const json& j, const std::string& file) {
  detail::ObjectReader r(j, file, "");
  LessonSpec s;
  readIdentity(r, j, s);
  readTiming(r, j, s);
  readAssist(r, j, s);
  if (r.has("criteria")) {
    auto c = r.child("criteria");
    readCriteria(c, s);
  }
  if (r.has("score")) {
    auto k = r.child("score");
    readScore(k, j.at("score"), s.score);
  }
  r.finish();
  s.file = file;
  s.json = j.dump();
  return s;
}

}  // namespace

LessonSpec loadLesson(const std::string& path) {
  return fromJson(detail::parseFile(path), path);
}

LessonSpec lessonFromJson(const std::string& text, const std::string& file) {
  json j;
  try {
    j = json::parse(text, detail::ParseGuard(file, "lesson"));
  } catch (const json::parse_error& e) {
    throw ConfigError(file, "lesson", "", std::string("malformed JSON: ") + e.what());
  }
  return fromJson(j, file);
}

LessonSpec lessonFromSession(const std::string& text, const std::string& file) {
  // The copy in a session is what is wrong, not the lesson file it was once read from (which may be fine).
  LessonSpec spec = lessonFromJson(text, "the session's header.lesson.content (a copy of " + file + ")");
  spec.file = file;
  return spec;
}

LessonEvaluator::LessonEvaluator(const LessonSpec& spec, const Scenario& sc)
    : spec_(spec),
      scenario_assist_(sc.assist),
      has_traffic_(!sc.traffic.empty()),
      has_airways_(!sc.airspace.airways.empty()),
      dt_(1.0 / sc.control_hz) {
  for (const auto& g : gatesInOrder(sc.airspace)) gate_orders_.push_back(g.order);
}

void LessonEvaluator::frame(const Frame& f) {
  t_ = f.t_s;
  any_frame_ = true;
  if (spec_.corridor_max_deviation_m && has_airways_) {
    if (const auto dev = frameExtra(f, airspace_fields::kAirwayDeviation)) {
      if (*dev == 0.0) entered_ = true;
      if (entered_ && *dev > 0.0) {
        outside_s_ += dt_;  // each frame stands for one control period
        if (*dev > max_dev_) max_dev_ = *dev, max_dev_t_ = f.t_s;
      }
    }
  }
  if (f.clearance_m && (!min_clearance_ || *f.clearance_m < *min_clearance_))
    min_clearance_ = *f.clearance_m, min_clearance_t_ = f.t_s;
  const double a = std::abs(f.avoidance.roll_rad) + std::abs(f.avoidance.pitch_rad) +
                   std::abs(f.avoidance.yaw_rate_radps) + std::abs(f.avoidance.thrust_n);
  if (a > 0.0 && !assist_acted_) assist_acted_ = true, assist_acted_t_ = f.t_s;
}

void LessonEvaluator::event(const Event& e) {
  namespace ev = events;
  if (e.type == ev::kGate) {
    int order = 0;
    if (std::sscanf(e.detail.c_str(), "gate %d", &order) != 1) return;
    passed_.push_back(order);
    last_gate_t_ = std::max(last_gate_t_.value_or(e.t_s), e.t_s);
    if (e.detail.find("out of order") != std::string::npos)
      gate_faults_.push_back("gate " + std::to_string(order) + " passed out of order" + at(e.t_s));
  } else if (e.type == ev::kGateMissed) {
    gate_faults_.push_back("missed " + e.detail + at(e.t_s));
  } else if (e.type == ev::kLosStart) {
    if (los_++ == 0) first_los_ = "loss of separation with " + e.detail + at(e.t_s);
  } else if (e.type == ev::kCollision || e.type == ev::kGroundContact) {
    ++collisions_;
  } else if (e.type == ev::kGeofence) {
    ++geofences_;
  } else if (e.type == "assist_on" && spec_.assist == LessonAssist::kOff) {
    assist_faults_.push_back("assist switched on" + at(e.t_s));
  } else if (e.type == "assist_off" && spec_.assist == LessonAssist::kOn) {
    assist_faults_.push_back("assist switched off" + at(e.t_s));
  }
}

LessonLive LessonEvaluator::live() const {
  LessonLive l;
  l.task = spec_.task;
  l.elapsed_s = t_;
  l.time_limit_s = spec_.time_limit_s;
  l.gates_total = static_cast<int>(gate_orders_.size());
  const auto r = result("completed");
  l.gates_passed = r.gates_passed;
  // A criterion already lost (the time limit only once passed; an unfinished one is not lost yet).
  std::string lost;
  for (const auto& g : gate_faults_)
    if (lost.empty() && spec_.gates && (spec_.gates_in_order || g.find("out of order") == std::string::npos))
      lost = g;
  if (lost.empty() && los_ > 0 && spec_.separation && has_traffic_) lost = first_los_;
  if (lost.empty() && spec_.min_clearance_m && min_clearance_ && *min_clearance_ < *spec_.min_clearance_m)
    lost = fmt("clearance %.2f m, under %.2f m", *min_clearance_, *spec_.min_clearance_m);
  if (lost.empty() && spec_.corridor_max_deviation_m && has_airways_ &&
      (max_dev_ > *spec_.corridor_max_deviation_m || outside_s_ > *spec_.corridor_max_time_outside_s))
    lost = fmt("outside the corridor: %.2f m, %.1f s", max_dev_, outside_s_);
  if (lost.empty() && !assist_faults_.empty()) lost = assist_faults_.front();
  if (lost.empty() && !gate_orders_.empty() && r.gates_passed < l.gates_total && t_ > spec_.time_limit_s)
    lost = "time limit passed";
  if (!lost.empty())
    l.verdict = "failing: " + lost;
  else if (!gate_orders_.empty() && r.gates_passed == l.gates_total)
    l.verdict = "done";
  return l;
}

namespace {

// A criterion scored: its points when met, its reason when not.
void addCriterion(LessonResult& r, const std::string& name, bool ok, double points, double max_points,
                  const std::string& detail) {
  r.criteria.push_back({name, ok, ok ? points : 0.0, max_points, detail});
  r.max_score += max_points;
  std::string label = name;
  std::replace(label.begin(), label.end(), '_', ' ');
  if (!ok) r.reasons.push_back(label + ": " + detail);
}

}  // namespace

// Gates: each passed in order scores; all of them, in order, with none missed, passes.
void LessonEvaluator::gatesCriterion(LessonResult& r) const {
  std::vector<int> first_pass;
  for (int o : passed_)
    if (std::find(first_pass.begin(), first_pass.end(), o) == first_pass.end()) first_pass.push_back(o);
  r.gates_passed = static_cast<int>(first_pass.size());
  if (r.gates_total > 0 && r.gates_passed == r.gates_total) r.completion_time_s = last_gate_t_;
  if (!spec_.gates || r.gates_total == 0) return;
  int in_order = 0;
  for (std::size_t i = 0; i < first_pass.size() && i < gate_orders_.size(); ++i) {
    if (first_pass[i] != gate_orders_[i]) break;
    ++in_order;
  }
  std::vector<std::string> faults;
  for (int o : gate_orders_)
    if (std::find(first_pass.begin(), first_pass.end(), o) == first_pass.end())
      faults.push_back("gate " + std::to_string(o) + " not passed");
  for (const auto& g : gate_faults_) {
    if (!spec_.gates_in_order && g.find("out of order") != std::string::npos) continue;
    faults.push_back(g);
  }
  std::string detail = std::to_string(r.gates_passed) + " of " + std::to_string(r.gates_total) + " passed, " +
                       std::to_string(in_order) + " in order";
  for (const auto& f : faults) detail += "; " + f;
  const double points = spec_.score.gate * (spec_.gates_in_order ? in_order : r.gates_passed);
  r.criteria.push_back({"gates", faults.empty(), points, spec_.score.gate * r.gates_total, detail});
  r.max_score += spec_.score.gate * r.gates_total;
  if (!faults.empty()) r.reasons.push_back("gates: " + detail);
}

// Time: the last gate by the limit; without gates, the flight held for the limit.
void LessonEvaluator::timeCriterion(LessonResult& r, const std::string& status) const {
  const double pts = spec_.score.criterion;
  if (r.gates_total > 0 && spec_.gates) {
    const bool all_gates = r.gates_passed == r.gates_total;
    const bool ok = all_gates && *last_gate_t_ <= spec_.time_limit_s;
    addCriterion(r, "time_limit", ok, pts, pts,
                 all_gates ? fmt("last gate at %.2f s, limit %.0f s", *last_gate_t_, spec_.time_limit_s)
                           : fmt("not every gate passed (limit %.0f s)", spec_.time_limit_s));
    return;
  }
  const bool ok = any_frame_ && t_ >= spec_.time_limit_s - 1.5 * dt_;  // the last frame may be a period short
  addCriterion(
      r, "time_limit", ok, pts, pts,
      ok ? fmt("held %.1f s of %.0f s", t_, spec_.time_limit_s)
         : fmt("ended at %.2f s, before the %.0f s to hold", t_, spec_.time_limit_s) + " (" + status + ")");
}

void LessonEvaluator::corridorCriterion(LessonResult& r) const {
  if (!spec_.corridor_max_deviation_m) return;
  const double pts = spec_.score.criterion;
  const double max_dev = *spec_.corridor_max_deviation_m, max_out = *spec_.corridor_max_time_outside_s;
  if (!has_airways_) {
    addCriterion(r, "corridor", false, 0.0, pts, "the scenario has no airway to stay in");
  } else if (!entered_) {
    addCriterion(r, "corridor", false, 0.0, pts, "never inside the corridor");
  } else {
    const bool ok = max_dev_ <= max_dev && outside_s_ <= max_out;
    std::string d = fmt("max %.2f m outside (limit %.2f m), %.2f s outside", max_dev_, max_dev, outside_s_) +
                    fmt(" (limit %.2f s)", max_out);
    if (!ok && max_dev_t_ && max_dev_ > max_dev) d += ", worst" + at(*max_dev_t_);
    addCriterion(r, "corridor", ok, pts, pts, d);
  }
}

void LessonEvaluator::otherCriteria(LessonResult& r) const {
  const double pts = spec_.score.criterion;
  if (spec_.min_clearance_m) {
    const double limit = *spec_.min_clearance_m;
    const bool ok = (!min_clearance_ || *min_clearance_ >= limit) && collisions_ == 0;
    std::string d = min_clearance_
                        ? fmt("min %.2f m (limit %.2f m)", *min_clearance_, limit) + at(min_clearance_t_)
                        : std::string("no obstacle");
    if (collisions_ > 0) d += ", " + std::to_string(collisions_) + " contact(s)";
    addCriterion(r, "clearance", ok, pts, pts, d);
  }
  if (spec_.separation && has_traffic_) {
    addCriterion(r, "separation", los_ == 0, pts, pts,
                 los_ == 0 ? std::string("no loss of separation")
                           : std::to_string(los_) + " loss(es) of separation, the first: " + first_los_);
  }
  if (spec_.assist != LessonAssist::kAny) {
    const bool want_on = spec_.assist == LessonAssist::kOn;
    std::vector<std::string> faults = assist_faults_;
    if (scenario_assist_ != want_on)
      faults.insert(faults.begin(), want_on ? "flown with the assist off" : "flown with the assist on");
    if (!want_on && assist_acted_) faults.push_back("the assist corrected the command" + at(assist_acted_t_));
    std::string d = want_on ? "required on" : "required off";
    for (const auto& f : faults) d += "; " + f;
    addCriterion(r, "assist", faults.empty(), pts, pts, d);
  }
}

double LessonEvaluator::penalties(LessonResult& r) const {
  double penalty = 0.0;
  const auto take = [&](const std::string& what, double points) {
    if (points <= 0.0) return;
    r.penalties.emplace_back(what, points);
    penalty += points;
  };
  if (spec_.corridor_max_deviation_m && has_airways_)
    take(fmt("%.2f s outside the corridor", outside_s_), spec_.score.per_s_outside * outside_s_);
  take(std::to_string(los_) + " loss(es) of separation", spec_.score.per_los * los_);
  take(std::to_string(collisions_) + " contact(s)", spec_.score.per_collision * collisions_);
  take(std::to_string(geofences_) + " geofence entr(ies)", spec_.score.per_geofence * geofences_);
  return penalty;
}

LessonResult LessonEvaluator::result(const std::string& status) const {
  LessonResult r;
  r.name = spec_.name;
  r.gates_total = static_cast<int>(gate_orders_.size());
  gatesCriterion(r);
  timeCriterion(r, status);
  corridorCriterion(r);
  otherCriteria(r);
  const double penalty = penalties(r);
  double earned = 0.0;
  for (const auto& c : r.criteria) earned += c.points;
  r.score = std::max(0.0, earned - penalty);
  r.passed = r.reasons.empty();
  return r;
}

std::optional<LessonResult> evaluateLesson(const Session& s) {
  if (s.lesson_json.empty()) return std::nullopt;
  LessonEvaluator e(lessonFromSession(s.lesson_json, s.lesson_path), s.scenario);
  for (const auto& ev : s.events) e.event(ev);
  for (const auto& f : s.frames) e.frame(f);
  return e.result(s.summary.status);
}

}  // namespace pav::recordings
