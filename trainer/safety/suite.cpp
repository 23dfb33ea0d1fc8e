#include "trainer/safety/suite.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "core/random.hpp"
#include "recordings/analysis/metrics.hpp"
#include "recordings/json/scenario_file.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/world/world.hpp"

namespace pav::safety {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Sign changes of one axis of the capped force, counting only values beyond +-eps (a force too small to tilt
// the vehicle by more than about 2 deg is no oscillation of the assist).
int reversals(const std::vector<recordings::Frame>& frames, int axis, double eps) {
  int count = 0, last = 0;
  for (const auto& f : frames) {
    const double v = f.F_capped_B[axis];
    const int sign = v > eps ? 1 : (v < -eps ? -1 : 0);
    if (sign != 0 && last != 0 && sign != last) ++count;
    if (sign != 0) last = sign;
  }
  return count;
}

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// A window of window_s, ending before `until`, over which the distance to the target fell by less than
// progress_m (the vehicle held in a pocket, or at a wall, or circling).
bool stuckFor(const std::vector<Eigen::Vector3d>& p, const std::vector<double>& t,
              const Eigen::Vector3d& target, double until, double window_s, double progress_m) {
  std::size_t j = 0;
  for (std::size_t i = 0; i < p.size() && t[i] <= until; ++i) {
    while (j < i && t[i] - t[j] > window_s) ++j;
    if (t[i] - t[j] < window_s - 1e-9 || t[i] > until) continue;
    if ((p[j] - target).norm() - (p[i] - target).norm() < progress_m) return true;
  }
  return false;
}

std::string num(double v, int precision = 17) {
  if (std::isnan(v)) return "nan";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  return buf;
}

std::string jsonNum(double v) {
  return std::isfinite(v) ? num(v) : "null";
}

// For the table: fixed decimals, "-" for undefined.
std::string fixed(double v, int decimals) {
  if (std::isnan(v)) return "-";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

std::vector<Condition> conditions(const std::string& mode, bool ablation, const std::string& pilot) {
  if (mode != "paper" && mode != "improved" && mode != "filter" && mode != "both" && mode != "all")
    throw std::invalid_argument("--mode = " + mode + ": must be paper, improved, filter, both or all");
  if (pilot != "careless" && pilot != "participants" && pilot != "both")
    throw std::invalid_argument("--pilot = " + pilot + ": must be careless, participants or both");
  std::vector<Condition> out;
  Condition off;
  off.name = "off";
  off.assist = false;
  out.push_back(off);
  if (mode == "paper" || mode == "both" || mode == "all")
    out.push_back({"paper", true, avoidance::AssistMode::kPaper, {}, {}});
  if (mode == "improved" || mode == "both" || mode == "all")
    out.push_back({"improved", true, avoidance::AssistMode::kImproved, {}, {}});
  if (mode == "filter" || mode == "all") {
    Condition f{"filter", true, avoidance::AssistMode::kFilter, {}, {}};
    out.push_back(f);
  }
  if (ablation) {
    // Each change alone, on the paper's field.
    using P = avoidance::ImprovedParams;
    const std::vector<std::pair<const char*, avoidance::Switch P::*>> changes = {
        {"memory", &P::memory},     {"level_fov", &P::level_fov}, {"no_dilution", &P::no_dilution},
        {"standoff", &P::standoff}, {"damping", &P::damping},     {"authority", &P::authority},
        {"deflect", &P::deflect},   {"slew", &P::slew},           {"omni", &P::omni},
        {"ramp", &P::ramp},         {"ground", &P::ground}};
    for (const auto& [name, member] : changes) {
      std::string label = "only:";
      label.append(name);  // appended, not +: GCC 12's false -Wrestrict (bug 105329)
      Condition c{label, true, avoidance::AssistMode::kImproved, {}, {}};
      for (const auto& [other, m] : changes) (c.improved.*m).on = m == member;
      // Damping acts on the stand-off spring: alone it is the spring with the damper.
      if (member == &P::damping) c.improved.standoff.on = true;
      // Deflection turns what the authority rule removes: alone it is both.
      if (member == &P::deflect) c.improved.authority.on = true;
      out.push_back(c);
    }
  }
  if (pilot == "careless") return out;
  std::vector<Condition> ops = out;
  for (auto& c : ops) {
    c.name.insert(0, "op:");
    c.participants = true;
  }
  if (pilot == "participants") return ops;
  out.insert(out.end(), ops.begin(), ops.end());
  return out;
}

input::OperatorParams participantFor(const Encounter& e,
                                     const std::vector<input::OperatorParams>& participants) {
  const std::size_t k = e.index % participants.size();
  input::OperatorParams p = participants[k];
  p.seed = core::mixSeed(e.scenario.seed ^ 0x09e7a7025ull, k);
  return p;
}

recordings::Scenario scenarioFor(const Encounter& e, const Condition& c,
                                 const std::vector<std::string>& overrides) {
  recordings::Scenario sc = e.scenario;
  sc.assist = c.assist;
  sc.assist_mode = c.mode;
  sc.improved = c.improved;
  sc.filter = c.filter;
  if (!overrides.empty()) sc = recordings::applyOverrides(sc, overrides);
  recordings::validate(sc);
  return sc;
}

recordings::Session fly(const Encounter& e, const recordings::Scenario& sc,
                        const input::OperatorParams* participant) {
  const trainer::World world = trainer::buildWorld(sc);
  const auto sensor = trainer::makeSensor(sc, world);
  if (participant == nullptr) {
    input::CarelessPilot pilot(e.pilot, sc.vehicle);
    return trainer::runSession(sc, world, pilot, *sensor);
  }
  input::HumanOperatorPilot pilot(std::make_unique<input::CarelessPilot>(e.pilot, sc.vehicle), *participant,
                                  sc.vehicle);
  auto session = trainer::runSession(sc, world, pilot, *sensor);
  session.participant = participant->id;
  session.participant_model = *participant;
  return session;
}

RunResult measure(const Encounter& e, std::size_t condition, const recordings::Session& s) {
  RunResult r;
  r.index = e.index;
  r.condition = condition;
  r.family = static_cast<int>(e.family);
  r.collisions = s.summary.collisions;
  r.ground_contacts = s.summary.ground_contacts;
  r.min_clearance_m = s.summary.min_clearance_m.value_or(kNaN);
  r.standoff_m = s.summary.metrics.standoff_m.value_or(kNaN);
  const double eps = 0.05 * std::min(s.scenario.converter.f_max.x(), s.scenario.converter.f_max.y());
  r.reversals = reversals(s.frames, 0, eps) + reversals(s.frames, 1, eps);
  r.reversals_any = s.summary.metrics.force_sign_reversals;
  r.bounces = s.summary.metrics.bounces;
  const Eigen::Vector3d& range = s.scenario.converter.pilot_range;  // pitch, roll, thrust
  std::size_t changed = 0;
  double change = 0.0;
  for (const auto& f : s.frames) {
    const double d = std::sqrt(std::pow(f.avoidance.roll_rad / range.y(), 2) +
                               std::pow(f.avoidance.pitch_rad / range.x(), 2) +
                               std::pow(f.avoidance.thrust_n / range.z(), 2));
    change += d;
    changed += d > 0.0;
  }
  const double n_frames = std::max<double>(1.0, static_cast<double>(s.frames.size()));
  r.change_mean = change / n_frames;
  r.changed_share = static_cast<double>(changed) / n_frames;
  for (const auto& ev : s.events) r.breaches += ev.type == recordings::events::kFilterBreach;
  std::vector<Eigen::Vector3d> p;
  std::vector<double> t;
  p.reserve(s.frames.size());
  t.reserve(s.frames.size());
  for (const auto& f : s.frames) p.push_back(f.p_WB), t.push_back(f.t_s);
  const Task task{e.scenario.initial_position_W, e.pilot.target_W};
  const double at = task.reachedAt(p, t);
  r.reached = at >= 0.0;
  r.reach_s = r.reached ? at : kNaN;
  r.stuck =
      stuckFor(p, t, e.pilot.target_W, r.reached ? at : std::numeric_limits<double>::infinity(), 5.0, 0.5);
  r.nominal_s = e.nominal_s;
  r.speed_mps = e.speed_mps;
  return r;
}

std::string resultLine(const RunResult& r) {
  std::ostringstream o;
  o << r.index << ' ' << r.condition << ' ' << r.family << ' ' << r.collisions << ' ' << r.ground_contacts
    << ' ' << num(r.min_clearance_m) << ' ' << num(r.standoff_m) << ' ' << r.reversals << ' '
    << r.reversals_any << ' ' << r.bounces << ' ' << (r.reached ? 1 : 0) << ' ' << num(r.reach_s) << ' '
    << num(r.nominal_s) << ' ' << num(r.speed_mps) << ' ' << num(r.change_mean) << ' ' << num(r.changed_share)
    << ' ' << (r.stuck ? 1 : 0) << ' ' << r.breaches;
  return o.str();
}

RunResult parseResultLine(const std::string& line) {
  std::istringstream in(line);
  RunResult r;
  std::string cl, so, rs, nom, sp, cm, cs;
  int reached = 0, stuck = 0;
  in >> r.index >> r.condition >> r.family >> r.collisions >> r.ground_contacts >> cl >> so >> r.reversals >>
      r.reversals_any >> r.bounces >> reached >> rs >> nom >> sp >> cm >> cs >> stuck >> r.breaches;
  if (!in) throw std::runtime_error("safety worker: unreadable result line: " + line.substr(0, 80));
  const auto d = [](const std::string& x) { return x == "nan" ? kNaN : std::strtod(x.c_str(), nullptr); };
  r.min_clearance_m = d(cl);
  r.standoff_m = d(so);
  r.reached = reached != 0;
  r.reach_s = d(rs);
  r.nominal_s = d(nom);
  r.speed_mps = d(sp);
  r.change_mean = d(cm);
  r.changed_share = d(cs);
  r.stuck = stuck != 0;
  return r;
}

std::vector<RunResult> runRange(std::uint64_t seed, std::size_t first, std::size_t count,
                                const input::CarelessParams& careless, const std::vector<Condition>& conds,
                                const std::vector<std::string>& overrides, const std::string& record_dir,
                                const std::vector<input::OperatorParams>& participants,
                                const std::string& record_ext) {
  std::vector<RunResult> out;
  out.reserve(count * conds.size());
  for (std::size_t i = first; i < first + count; ++i) {
    const Encounter e = makeEncounter(seed, i, careless);
    for (std::size_t c = 0; c < conds.size(); ++c) {
      if (conds[c].participants && participants.empty())
        throw std::invalid_argument("safety: a participants' condition without participants");
      const input::OperatorParams op =
          conds[c].participants ? participantFor(e, participants) : input::OperatorParams{};
      const auto session = fly(e, scenarioFor(e, conds[c], overrides), conds[c].participants ? &op : nullptr);
      out.push_back(measure(e, c, session));
      if (!record_dir.empty()) {
        std::string name = conds[c].name;
        std::replace(name.begin(), name.end(), ':', '-');
        recordings::writeSession(session, record_dir + "/" + e.scenario.name + "-" + name + record_ext);
      }
    }
  }
  return out;
}

Interval wilson(std::size_t k, std::size_t n) {
  if (n == 0) return {0.0, 1.0};
  const double z = 1.959963984540054, nn = static_cast<double>(n), p = static_cast<double>(k) / nn;
  const double denom = 1.0 + z * z / nn;
  const double centre = (p + z * z / (2.0 * nn)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / nn + z * z / (4.0 * nn * nn)) / denom;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

std::vector<Stats> summarise(const std::vector<RunResult>& results, const std::vector<Condition>& conds) {
  std::vector<Stats> out;
  for (int fam = 0; fam <= kFamilyCount; ++fam) {  // kFamilyCount: all
    for (std::size_t c = 0; c < conds.size(); ++c) {
      Stats s;
      s.family = fam == kFamilyCount ? "all" : familyName(static_cast<Family>(fam));
      s.condition = conds[c].name;
      std::vector<double> clear, stand, ratio;
      double contacts = 0, ground = 0, rev = 0, rev_any = 0, bounces = 0, reached = 0, change = 0, share = 0,
             stuck = 0, breaches = 0;
      s.clearance_min_m = kNaN;
      for (const auto& r : results) {
        if (r.condition != c || (fam != kFamilyCount && r.family != fam)) continue;
        ++s.n;
        s.collided += r.collisions > 0;
        contacts += r.collisions;
        ground += r.ground_contacts;
        clear.push_back(r.min_clearance_m);
        if (!std::isnan(r.min_clearance_m))
          s.clearance_min_m = std::isnan(s.clearance_min_m) ? r.min_clearance_m
                                                            : std::min(s.clearance_min_m, r.min_clearance_m);
        stand.push_back(r.standoff_m);
        rev += r.reversals;
        rev_any += r.reversals_any;
        bounces += r.bounces;
        change += r.change_mean;
        share += r.changed_share;
        stuck += r.stuck;
        breaches += r.breaches;
        reached += r.reached;
        if (r.reached) ratio.push_back(r.reach_s / r.nominal_s);
      }
      const double n = std::max<double>(1.0, static_cast<double>(s.n));
      s.collision_rate = static_cast<double>(s.collided) / n;
      s.collision_ci = wilson(s.collided, s.n);
      s.contacts_mean = contacts / n;
      s.ground_mean = ground / n;
      s.clearance_median_m = median(clear);
      s.standoff_median_m = median(stand);
      s.reversals_mean = rev / n;
      s.reversals_any_mean = rev_any / n;
      s.bounces_mean = bounces / n;
      s.change_mean = change / n;
      s.changed_share = share / n;
      s.stuck_rate = stuck / n;
      s.breaches_mean = breaches / n;
      s.reached_rate = reached / n;
      s.time_ratio_median = median(ratio);
      out.push_back(s);
    }
  }
  return out;
}

std::vector<PairedCollisions> pairedCollisions(const std::vector<RunResult>& results,
                                               const std::vector<Condition>& conds) {
  // collided[condition][encounter index]: -1 not flown, else 0/1.
  std::size_t encounters = 0;
  for (const auto& r : results) encounters = std::max(encounters, r.index + 1);
  std::vector<std::vector<int>> collided(conds.size(), std::vector<int>(encounters, -1));
  std::vector<int> family(encounters, -1);
  for (const auto& r : results) {
    collided[r.condition][r.index] = r.collisions > 0 ? 1 : 0;
    family[r.index] = r.family;
  }
  std::vector<PairedCollisions> out;
  for (int fam = 0; fam <= kFamilyCount; ++fam) {  // kFamilyCount: all
    for (std::size_t a = 0; a < conds.size(); ++a) {
      for (std::size_t b = a + 1; b < conds.size(); ++b) {
        PairedCollisions pc;
        pc.family = fam == kFamilyCount ? "all" : familyName(static_cast<Family>(fam));
        pc.a = conds[a].name;
        pc.b = conds[b].name;
        for (std::size_t i = 0; i < encounters; ++i) {
          if ((fam != kFamilyCount && family[i] != fam) || collided[a][i] < 0 || collided[b][i] < 0) continue;
          const bool ca = collided[a][i] == 1, cb = collided[b][i] == 1;
          ++(ca && cb ? pc.counts.both : ca ? pc.counts.only_a : cb ? pc.counts.only_b : pc.counts.neither);
        }
        pc.p = recordings::mcnemarExactP(pc.counts.only_a, pc.counts.only_b);
        out.push_back(pc);
      }
    }
  }
  return out;
}

std::string pairedTableText(const std::vector<PairedCollisions>& paired) {
  std::ostringstream o;
  o << "\npaired over the same encounters (all families): McNemar's exact test of equal collision rates\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-18s %-18s %6s %6s %6s %8s %10s\n", "A", "B", "both", "A only", "B only",
                "neither", "p (exact)");
  o << line;
  for (const auto& pc : paired) {
    if (pc.family != "all") continue;
    std::snprintf(line, sizeof line, "%-18s %-18s %6zu %6zu %6zu %8zu %10.3g\n", pc.a.c_str(), pc.b.c_str(),
                  pc.counts.both, pc.counts.only_a, pc.counts.only_b, pc.counts.neither, pc.p);
    o << line;
  }
  o << "A only / B only: encounters that collided under one condition and not the other (the test uses only "
       "these);\nper family in --json (\"paired\").\n";
  return o.str();
}

std::string tableText(const std::vector<Stats>& stats, std::size_t count, std::uint64_t seed) {
  std::ostringstream o;
  o << "safety suite: " << count << " encounters, seed " << seed
    << " (careless pilot, points sensor; docs/safety.md)\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-12s %-18s %5s %9s %-15s %8s %7s %7s %7s %6s %6s %6s %6s %6s %7s %6s\n",
                "family", "assist", "n", "collided", "95% CI", "contacts", "clr_med", "clr_min", "standoff",
                "revers", "bounce", "|dcmd|", "chg%", "stuck", "reached", "t/nom");
  o << line;
  std::string last;
  for (const auto& s : stats) {
    if (!last.empty() && s.family != last) o << '\n';
    last = s.family;
    std::ostringstream ci_text;
    ci_text << '[' << fixed(100.0 * s.collision_ci.lo, 1) << ", " << fixed(100.0 * s.collision_ci.hi, 1)
            << "]%";
    const std::string ci = ci_text.str();
    std::snprintf(
        line, sizeof line,
        "%-12s %-18s %5zu %8.1f%% %-15s %8.2f %7s %7s %7s %6.2f %6.2f %6.3f %5.1f%% %5.1f%% %6.1f%% %6s\n",
        s.family.c_str(), s.condition.c_str(), s.n, 100.0 * s.collision_rate, ci.c_str(), s.contacts_mean,
        fixed(s.clearance_median_m, 2).c_str(), fixed(s.clearance_min_m, 2).c_str(),
        fixed(s.standoff_median_m, 2).c_str(), s.reversals_mean, s.bounces_mean, s.change_mean,
        100.0 * s.changed_share, 100.0 * s.stuck_rate, 100.0 * s.reached_rate,
        fixed(s.time_ratio_median, 2).c_str());
    o << line;
  }
  o << "collided: encounters with an obstacle contact (95 % Wilson interval); contacts: episodes per "
       "encounter;\n"
       "clr: closest approach, hull to surface [m] (median, min); standoff: median clearance while stopped "
       "[m];\n"
       "revers: force sign reversals per encounter (x or y, beyond 5 % of F_max); bounce: clearance minima "
       "after\n"
       "the first; |dcmd|: mean change of the pilot's command (roll, pitch, thrust over their full range);\n"
       "chg%: share of ticks changed; stuck: a 5 s window with < 0.5 m progress before the target;\n"
       "reached: the pilot's target; t/nom: time to it over the straight path's (median).\n";
  return o.str();
}

std::string csvText(const std::vector<Stats>& stats) {
  std::ostringstream o;
  o << "family,condition,n,collided,collision_rate,collision_ci_lo,collision_ci_hi,contacts_mean,ground_mean,"
       "clearance_median_m,clearance_min_m,standoff_median_m,reversals_mean,reversals_any_mean,bounces_mean,"
       "change_mean,changed_share,stuck_rate,breaches_mean,reached_rate,time_ratio_median\n";
  for (const auto& s : stats) {
    o << s.family << ',' << s.condition << ',' << s.n << ',' << s.collided << ',' << num(s.collision_rate)
      << ',' << num(s.collision_ci.lo) << ',' << num(s.collision_ci.hi) << ',' << num(s.contacts_mean) << ','
      << num(s.ground_mean) << ',' << num(s.clearance_median_m) << ',' << num(s.clearance_min_m) << ','
      << num(s.standoff_median_m) << ',' << num(s.reversals_mean) << ',' << num(s.reversals_any_mean) << ','
      << num(s.bounces_mean) << ',' << num(s.change_mean) << ',' << num(s.changed_share) << ','
      << num(s.stuck_rate) << ',' << num(s.breaches_mean) << ',' << num(s.reached_rate) << ','
      << num(s.time_ratio_median) << '\n';
  }
  return o.str();
}

std::string jsonText(const std::vector<Stats>& stats, const std::vector<RunResult>& results,
                     const std::vector<Condition>& conds, std::size_t count, std::uint64_t seed) {
  std::ostringstream o;
  o << "{\n  \"format\": \"pavtrainer-safety\",\n  \"version\": 1,\n  \"count\": " << count
    << ",\n  \"seed\": " << seed << ",\n  \"conditions\": [";
  for (std::size_t c = 0; c < conds.size(); ++c) o << (c ? ", " : "") << '"' << conds[c].name << '"';
  o << "],\n  \"stats\": [\n";
  for (std::size_t i = 0; i < stats.size(); ++i) {
    const auto& s = stats[i];
    o << "    {\"family\": \"" << s.family << "\", \"condition\": \"" << s.condition << "\", \"n\": " << s.n
      << ", \"collided\": " << s.collided << ", \"collision_rate\": " << jsonNum(s.collision_rate)
      << ", \"collision_ci\": [" << jsonNum(s.collision_ci.lo) << ", " << jsonNum(s.collision_ci.hi)
      << "], \"contacts_mean\": " << jsonNum(s.contacts_mean)
      << ", \"ground_mean\": " << jsonNum(s.ground_mean)
      << ", \"clearance_median_m\": " << jsonNum(s.clearance_median_m)
      << ", \"clearance_min_m\": " << jsonNum(s.clearance_min_m)
      << ", \"standoff_median_m\": " << jsonNum(s.standoff_median_m)
      << ", \"reversals_mean\": " << jsonNum(s.reversals_mean)
      << ", \"reversals_any_mean\": " << jsonNum(s.reversals_any_mean)
      << ", \"bounces_mean\": " << jsonNum(s.bounces_mean) << ", \"change_mean\": " << jsonNum(s.change_mean)
      << ", \"changed_share\": " << jsonNum(s.changed_share) << ", \"stuck_rate\": " << jsonNum(s.stuck_rate)
      << ", \"breaches_mean\": " << jsonNum(s.breaches_mean)
      << ", \"reached_rate\": " << jsonNum(s.reached_rate)
      << ", \"time_ratio_median\": " << jsonNum(s.time_ratio_median) << "}"
      << (i + 1 < stats.size() ? "," : "") << "\n";
  }
  o << "  ],\n  \"paired\": [\n";
  const auto paired = pairedCollisions(results, conds);
  for (std::size_t i = 0; i < paired.size(); ++i) {
    const auto& pc = paired[i];
    o << "    {\"family\": \"" << pc.family << "\", \"a\": \"" << pc.a << "\", \"b\": \"" << pc.b
      << "\", \"both\": " << pc.counts.both << ", \"only_a\": " << pc.counts.only_a
      << ", \"only_b\": " << pc.counts.only_b << ", \"neither\": " << pc.counts.neither
      << ", \"mcnemar_p\": " << jsonNum(pc.p) << "}" << (i + 1 < paired.size() ? "," : "") << "\n";
  }
  o << "  ],\n  \"runs\": [\n";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    o << "    {\"index\": " << r.index << ", \"family\": \"" << familyName(static_cast<Family>(r.family))
      << "\", \"condition\": \"" << conds[r.condition].name << "\", \"collisions\": " << r.collisions
      << ", \"ground_contacts\": " << r.ground_contacts
      << ", \"min_clearance_m\": " << jsonNum(r.min_clearance_m)
      << ", \"standoff_m\": " << jsonNum(r.standoff_m) << ", \"reversals\": " << r.reversals
      << ", \"reversals_any\": " << r.reversals_any << ", \"bounces\": " << r.bounces
      << ", \"change_mean\": " << jsonNum(r.change_mean)
      << ", \"changed_share\": " << jsonNum(r.changed_share)
      << ", \"stuck\": " << (r.stuck ? "true" : "false") << ", \"breaches\": " << r.breaches
      << ", \"reached\": " << (r.reached ? "true" : "false") << ", \"reach_s\": " << jsonNum(r.reach_s)
      << ", \"nominal_s\": " << jsonNum(r.nominal_s) << ", \"speed_mps\": " << jsonNum(r.speed_mps) << "}"
      << (i + 1 < results.size() ? "," : "") << "\n";
  }
  o << "  ]\n}\n";
  return o.str();
}

}  // namespace pav::safety
