#include "trainer/study/study.hpp"

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "input/human_operator.hpp"
#include "recordings/analysis/lesson.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/scenario/scenario.hpp"
#include "trainer/session/assets.hpp"
#include "trainer/session/lesson.hpp"
#include "trainer/session/pilots.hpp"

namespace pav::study {
namespace fs = std::filesystem;
using recordings::ConfigError;

namespace {

// A built-in name (no '/', no .json) from the data folder; else a path relative to the experiment's folder.
std::string resolve(const std::string& file, const std::string& field, const std::string& arg,
                    const std::string& subfolder) {
  const bool name = arg.find('/') == std::string::npos && !(arg.size() > 5 && arg.ends_with(".json"));
  std::string path;
  if (name) {
    try {
      path = trainer::resolveDataFile(field, arg, subfolder);
    } catch (const ConfigError& e) {
      throw ConfigError(file, field, arg, std::string("is not a built-in name (") + e.what() + ")");
    }
  } else {
    const fs::path p(arg);
    path = p.is_absolute() ? p.string() : (fs::absolute(file).parent_path() / p).lexically_normal().string();
  }
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw ConfigError(file, field, arg, "no such file (" + path + ")");
  return fs::absolute(path).lexically_normal().string();
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

}  // namespace

std::vector<std::vector<std::size_t>> conditionOrders(std::size_t n, const std::string& design) {
  std::vector<std::vector<std::size_t>> rows;
  if (design == "fixed" || n == 1) {
    rows.emplace_back();
    for (std::size_t j = 0; j < n; ++j) rows.back().push_back(j);
    return rows;
  }
  if (design == "latin") {
    for (std::size_t i = 0; i < n; ++i) {
      rows.emplace_back();
      for (std::size_t j = 0; j < n; ++j) rows.back().push_back((i + j) % n);
    }
    return rows;
  }
  // Williams (1949): the first row 0, 1, n-1, 2, n-2, ...; row i adds i (mod n). For an even n every
  // condition follows every other exactly once; for an odd n the mirrored rows complete the balance.
  std::vector<std::size_t> first;
  for (std::size_t j = 0; j < n; ++j) first.push_back(j == 0 ? 0 : j % 2 == 1 ? (j + 1) / 2 : n - j / 2);
  for (std::size_t i = 0; i < n; ++i) {
    rows.emplace_back();
    for (const auto f : first) rows.back().push_back((f + i) % n);
  }
  if (n % 2 == 1) {
    for (std::size_t i = 0; i < n; ++i) rows.emplace_back(rows[i].rbegin(), rows[i].rend());
  }
  return rows;
}

std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::uint64_t parseUnsigned(const std::string& option, const std::string& text) {
  std::uint64_t v = 0;
  const auto* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || text[0] == '-' || text[0] == '+' || ec != std::errc() || p != end)
    throw ConfigError("(command line)", option, text.substr(0, 40),
                      "must be an integer in [0, 18446744073709551615]");
  return v;
}

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q.push_back(c);
    }
  }
  return q + "'";
}

std::optional<std::string> sbatchQuote(const std::string& s) {
  std::string q = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    // sbatch would end the line at a newline, end the quotes at a quote; a backslash turns its filename
    // patterns (%a) off: none of them can be written into the line as they are.
    if (u < 0x20 || u == 0x7f || c == '"' || c == '\\') return std::nullopt;
    q.push_back(c);
    if (c == '%') q.push_back('%');
  }
  return q + "\"";
}

std::string cellPath(StudyKind kind, std::size_t index, CellFormat format) {
  char b[64];
  if (kind == StudyKind::kSafety)
    std::snprintf(b, sizeof b, "safety/cell-%06zu.txt", index);
  else
    std::snprintf(b, sizeof b, "sessions/cell-%06zu.json%s", index,
                  format == CellFormat::kZstd ? ".zst" : "");
  return b;
}

std::string existingCellPath(const std::string& dir, StudyKind kind, std::size_t index, CellFormat format) {
  const std::string asked = cellPath(kind, index, format);
  if (kind == StudyKind::kSafety) return asked;
  std::error_code ec;
  const auto there = [&](const std::string& rel) {
    return fs::exists(fs::path(dir) / rel, ec) || fs::is_symlink(fs::path(dir) / rel, ec);
  };
  if (there(asked)) return asked;
  const std::string other =
      cellPath(kind, index, format == CellFormat::kZstd ? CellFormat::kPlain : CellFormat::kZstd);
  return there(other) ? other : asked;
}

namespace {

// Bounded before anything is planned: 10^9 cells would plan for hours (and the index hold a row each).
void checkCellCount(const std::string& file, const recordings::Experiment& x) {
  const double cells = static_cast<double>(x.participants.size()) * static_cast<double>(x.conditions.size()) *
                       static_cast<double>(x.scenarios.size() + x.lessons.size()) *
                       static_cast<double>(x.seeds.size());
  if (cells > static_cast<double>(kMaxCells))
    throw ConfigError(file, "participants x conditions x (scenarios + lessons) x seeds", num(cells),
                      "must be at most " + std::to_string(kMaxCells) + " cells: split the study");
}

// Lessons: the file, read and validated (its own errors name it), and its scenario resolved as fly --lesson
// resolves it (a built-in name, or a path relative to the lesson's folder). Returns the lessons read.
std::vector<recordings::LessonSpec> resolveLessons(const std::string& file, Study& s) {
  const auto& x = s.experiment;
  std::vector<recordings::LessonSpec> lessons;
  for (std::size_t i = 0; i < x.lessons.size(); ++i) {
    const std::string field = "lessons[" + std::to_string(i) + "]";
    s.lesson_paths.push_back(resolve(file, field, x.lessons[i], "lessons"));
    try {
      lessons.push_back(recordings::loadLesson(s.lesson_paths.back()));
    } catch (const ConfigError& e) {
      throw ConfigError(file, field, x.lessons[i], std::string("is not a valid lesson: ") + e.what());
    }
    const auto& spec = lessons.back();
    std::string ref = spec.scenario;
    if (ref.find('/') != std::string::npos && !fs::path(ref).is_absolute())
      ref = (fs::path(spec.file).parent_path() / ref).lexically_normal().string();
    std::string scenario_path;
    try {
      scenario_path = trainer::resolveDataFile("scenario", ref, "scenarios");
    } catch (const ConfigError& e) {
      throw ConfigError(file, field, x.lessons[i],
                        std::string("names a scenario that is not found: ") + e.what());
    }
    s.lesson_scenarios.push_back(spec.scenario);
    s.lesson_scenario_paths.push_back(fs::absolute(scenario_path).lexically_normal().string());
  }
  return lessons;
}

// The model's own ranges (input::validate), checked here and named in this file: else every cell would fail
// at flight time naming the pilot script generated from it.
void checkParticipantParams(const std::string& file, const std::string& field,
                            const recordings::ExperimentParticipant& p) {
  for (const auto& [key, value] : p.params) {
    input::OperatorParams q;
    q.id = p.id;
    if (key == "reaction_delay") q.reaction_delay_s = value;
    if (key == "neuromuscular_lag") q.neuromuscular_lag_s = value;
    if (key == "gain") q.gain = value;
    if (key == "remnant") q.remnant_std = value;
    if (key == "remnant_lag") q.remnant_lag_s = value;
    if (key == "haptic_yield") q.haptic_yield = value;
    try {
      input::validate(q);
    } catch (const std::invalid_argument& e) {
      const std::string m = e.what();
      const auto rule = m.find(": ", m.find(" = "));
      throw ConfigError(file, field + ".params." + key, num(value),
                        rule == std::string::npos ? m : m.substr(rule + 2));
    }
  }
}

// The condition's overrides against every scenario.
void checkOverridesOnScenarios(const std::string& file, const Study& s, const std::string& field,
                               const std::vector<std::string>& sets) {
  for (std::size_t j = 0; j < s.scenario_paths.size(); ++j) {
    const auto scenario = recordings::loadScenario(s.scenario_paths[j]);
    try {
      (void)recordings::applyOverrides(scenario, sets);
    } catch (const ConfigError& e) {
      throw ConfigError(file, field + ".set", s.experiment.scenarios[j],
                        std::string("cannot be applied: ") + e.what());
    }
  }
}

// A lesson that forces the assist on or off cannot be flown in a condition that says otherwise (fly would fly
// a condition other than its label, or fail the lesson's own criterion); the overrides must apply to its
// scenario and the lesson to the result.
void checkConditionOnLessons(const std::string& file, const Study& s, std::size_t k,
                             const std::vector<recordings::LessonSpec>& lessons,
                             const std::vector<std::string>& sets) {
  const auto& x = s.experiment;
  const auto& c = x.conditions[k];
  const std::string field = "conditions[" + std::to_string(k) + "]";
  for (std::size_t j = 0; j < lessons.size(); ++j) {
    const auto& spec = lessons[j];
    const std::string lf = "lessons[" + std::to_string(j) + "]";
    if (spec.assist == recordings::LessonAssist::kOn && !c.assist)
      throw ConfigError(file, field + ".assist", "false",
                        "condition " + c.name + " flies without the assist, but " + lf + " (" + x.lessons[j] +
                            ") forces it on: remove the lesson or the condition");
    if (spec.assist == recordings::LessonAssist::kOff && c.assist)
      throw ConfigError(file, field + ".assist", "true",
                        "condition " + c.name + " flies with the assist, but " + lf + " (" + x.lessons[j] +
                            ") forces it off: remove the lesson or the condition");
    auto scenario = recordings::loadScenario(s.lesson_scenario_paths[j]);
    try {
      scenario = recordings::applyOverrides(scenario, sets);
    } catch (const ConfigError& e) {
      throw ConfigError(file, field + ".set", x.lessons[j], std::string("cannot be applied: ") + e.what());
    }
    try {
      trainer::applyLesson(spec, scenario);
    } catch (const ConfigError& e) {
      throw ConfigError(file, lf, x.lessons[j], std::string("cannot be flown: ") + e.what());
    }
  }
}

// Every condition's label and overrides against every scenario and lesson, before any cell flies.
void checkConditions(const std::string& file, const Study& s,
                     const std::vector<recordings::LessonSpec>& lessons) {
  const auto& x = s.experiment;
  for (std::size_t k = 0; k < x.conditions.size(); ++k) {
    const auto& c = x.conditions[k];
    const std::string field = "conditions[" + std::to_string(k) + "]";
    try {
      trainer::checkCondition(c.name, c.assist, c.haptics == "off" ? "none" : c.haptics);
    } catch (const ConfigError& e) {
      throw ConfigError(file, field + ".name", c.name,
                        std::string("disagrees with the condition (") + e.what() + ")");
    }
    std::vector<std::string> sets = x.set;
    sets.insert(sets.end(), c.set.begin(), c.set.end());
    checkOverridesOnScenarios(file, s, field, sets);
    checkConditionOnLessons(file, s, k, lessons, sets);
  }
}

}  // namespace

Study loadStudy(const std::string& experiment_path, const std::string& schema_path) {
  Study s;
  s.experiment = recordings::loadExperiment(experiment_path, schema_path);
  const auto& x = s.experiment;
  const std::string& file = experiment_path;
  checkCellCount(file, x);
  for (std::size_t i = 0; i < x.scenarios.size(); ++i)
    s.scenario_paths.push_back(
        resolve(file, "scenarios[" + std::to_string(i) + "]", x.scenarios[i], "scenarios"));
  const auto lessons = resolveLessons(file, s);
  for (std::size_t i = 0; i < x.participants.size(); ++i) {
    const auto& p = x.participants[i];
    const std::string field = "participants[" + std::to_string(i) + "]";
    checkParticipantParams(file, field, p);
    const std::string script = resolve(file, field + ".script", p.script, "pilots");
    s.pilot_scripts.push_back(
        recordings::participantScript(script, p.model, p.id, p.params, file + ": " + field));
  }
  checkConditions(file, s, lessons);
  s.orders = conditionOrders(x.conditions.size(), x.order);
  return s;
}

std::size_t Study::cellCount() const {
  const auto& x = experiment;
  return x.participants.size() * x.conditions.size() * tasks() * x.seeds.size();
}

Cell Study::cell(std::size_t index) const {
  const auto& x = experiment;
  Cell c;
  c.index = index;
  std::size_t rest = index;
  c.seed_index = rest % x.seeds.size();
  rest /= x.seeds.size();
  c.scenario = rest % tasks();
  rest /= tasks();
  c.position = rest % x.conditions.size();
  c.participant = rest / x.conditions.size();
  c.condition = orders[c.participant % orders.size()][c.position];
  c.seed = x.seeds[c.seed_index];
  const auto& p = x.participants[c.participant];
  const auto& k = x.conditions[c.condition];
  c.participant_seed = p.seed + c.seed;  // wraps mod 2^64: defined for unsigned
  c.participant_id = p.id;
  c.condition_name = k.name;
  const bool lesson = c.scenario >= x.scenarios.size();
  if (lesson) {
    const std::size_t l = c.scenario - x.scenarios.size();
    c.lesson = x.lessons[l];
    c.lesson_path = lesson_paths[l];
    c.scenario_name = lesson_scenarios[l];
    c.scenario_path = lesson_scenario_paths[l];
  } else {
    c.scenario_name = x.scenarios[c.scenario];
    c.scenario_path = scenario_paths[c.scenario];
  }
  c.pilot_file = "pilots/" + p.id + ".json";
  c.pilot_script = pilot_scripts[c.participant];
  c.session = cellPath(StudyKind::kExperiment, index, format);
  auto& a = c.fly_args;
  a = {"fly",
       lesson ? "--lesson" : "--scenario",
       lesson ? c.lesson_path : c.scenario_path,
       "--pilot",
       "script:" + c.pilot_file,
       "--participant",
       p.id,
       "--participant-seed",
       std::to_string(c.participant_seed),
       "--condition",
       k.name,
       "--seed",
       std::to_string(c.seed)};
  // A lesson's duration is its own (fly --lesson refuses --duration).
  if (x.duration_s && !lesson) a.insert(a.end(), {"--duration", num(*x.duration_s)});
  if (!x.sensor.empty()) a.insert(a.end(), {"--sensor", x.sensor});
  if (!k.assist) a.push_back("--no-assist");
  if (k.haptics != "off") a.insert(a.end(), {"--haptics", k.haptics});
  for (const auto& v : x.set) a.insert(a.end(), {"--set", v});
  for (const auto& v : k.set) a.insert(a.end(), {"--set", v});
  const bool block_end = c.scenario + 1 == tasks() && c.seed_index + 1 == x.seeds.size();
  if (!x.tlx.empty() && (x.tlx_after == "session" || block_end)) a.insert(a.end(), {"--tlx", x.tlx});
  if (!x.sagat.empty()) a.insert(a.end(), {"--sagat", x.sagat});
  if (!x.sagat_queries.empty()) a.insert(a.end(), {"--sagat-queries", x.sagat_queries});
  std::string h;
  for (const auto& v : a) h.append(v).push_back('\0');
  h.append(fileBytes(c.scenario_path)).push_back('\0');
  h.append(c.pilot_script);
  if (lesson) h.append(std::string(1, '\0')).append(fileBytes(c.lesson_path));
  c.config_hash = recordings::fnv1a64Hex(h);
  return c;
}

std::vector<std::string> flyCommandLine(const Study& study, const Cell& cell) {
  auto a = cell.fly_args;
  a.insert(a.end(), {"--record", cell.session, "--study",
                     study.experiment.name + ":" + study.experiment.hash + ":" + std::to_string(cell.index) +
                         ":" + cell.config_hash + ":" + std::to_string(cell.position)});
  return a;
}

namespace {

// A JSON string: control characters as \u00XX, quote and backslash escaped.
std::string jsonString(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    if (static_cast<unsigned char>(ch) < 0x20) {
      char u[8];
      std::snprintf(u, sizeof u, "\\u%04x", static_cast<unsigned>(ch));
      out += u;
      continue;
    }
    if (ch == '"' || ch == '\\') out.push_back('\\');
    out.push_back(ch);
  }
  return out + "\"";
}

}  // namespace

std::string SafetyStudy::canonical() const {
  std::string set = "[";
  for (std::size_t i = 0; i < overrides.size(); ++i) set += (i ? "," : "") + jsonString(overrides[i]);
  set += "]";
  std::string who;
  if (pilot != "careless")
    who = ",\"participants\":" + jsonString(participants) + ",\"pilot\":" + jsonString(pilot);
  return "{\"ablation\":" + std::string(ablation ? "true" : "false") + ",\"count\":" + std::to_string(count) +
         ",\"mode\":\"" + mode + "\"" + who + ",\"seed\":" + std::to_string(seed) + ",\"set\":" + set + "}";
}

std::string SafetyStudy::hash() const {
  return recordings::fnv1a64Hex(canonical());
}

}  // namespace pav::study
