#include "recordings/json/study_file.hpp"

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>

#include "recordings/json/detail/json_read.hpp"
#include "recordings/json/detail/sagat_json.hpp"
#include "recordings/scenario/config_error.hpp"

namespace pav::recordings {
namespace {

using nlohmann::json;

// valijson's context ("<root>", "[conditions]", "[0]", "[assist]") as a field name (conditions[0].assist)
// and a JSON pointer to the value.
void contextField(const std::vector<std::string>& context, std::string& field, json::json_pointer& pointer) {
  for (const auto& c : context) {
    if (c == "<root>" || c.size() < 2 || c.front() != '[' || c.back() != ']') continue;
    const std::string k = c.substr(1, c.size() - 2);
    const bool index = !k.empty() && k.find_first_not_of("0123456789") == std::string::npos;
    field += index ? "[" + k + "]" : (field.empty() ? k : "." + k);
    pointer /= k;
  }
}

std::string valueAt(const json& doc, const json::json_pointer& pointer) {
  try {
    return detail::excerpt(doc.at(pointer));
  } catch (const json::exception&) {
    return "(missing)";
  }
}

void validateSchema(const json& doc, const std::string& path, const std::string& schema_path) {
  const json schema_doc = detail::parseFile(schema_path);
  valijson::Schema schema;
  valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
  parser.populateSchema(valijson::adapters::NlohmannJsonAdapter(schema_doc), schema);
  valijson::Validator validator;
  valijson::ValidationResults results;
  if (validator.validate(schema, valijson::adapters::NlohmannJsonAdapter(doc), &results)) return;
  // The deepest error is the most specific (valijson reports the enclosing oneOf/items too).
  valijson::ValidationResults::Error e, best;
  std::size_t depth = 0;
  bool any = false;
  while (results.popError(e)) {
    if (!any || e.context.size() > depth) {
      best = e;
      depth = e.context.size();
      any = true;
    }
  }
  std::string field;
  json::json_pointer pointer;
  contextField(best.context, field, pointer);
  throw ConfigError(path, field.empty() ? "(the file)" : field, valueAt(doc, pointer),
                    best.description + " (" + std::filesystem::path(schema_path).filename().string() + ")");
}

}  // namespace

std::uint64_t fnv1a64(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string fnv1a64Hex(const std::string& bytes) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(fnv1a64(bytes)));
  return b;
}

namespace {

std::vector<ExperimentCondition> readConditions(const json& doc, const std::string& path) {
  std::vector<ExperimentCondition> out;
  std::set<std::string> names;
  for (std::size_t i = 0; i < doc["conditions"].size(); ++i) {
    const json& c = doc["conditions"][i];
    ExperimentCondition k;
    k.name = c["name"].get<std::string>();
    k.assist = c.value("assist", true);
    k.haptics = c.value("haptics", std::string("off"));
    if (c.contains("set")) k.set = c["set"].get<std::vector<std::string>>();
    if (!names.insert(k.name).second)
      throw ConfigError(path, "conditions[" + std::to_string(i) + "].name", k.name,
                        "is used by another condition");
    if (k.haptics != "off" && !k.assist)
      throw ConfigError(
          path, "conditions[" + std::to_string(i) + "].haptics", k.haptics,
          "a haptic cue needs the assist's field: set \"assist\": true, or \"haptics\": \"off\"");
    out.push_back(std::move(k));
  }
  return out;
}

std::vector<ExperimentParticipant> readParticipants(const json& doc, const std::string& path) {
  std::vector<ExperimentParticipant> out;
  std::set<std::string> ids;
  for (std::size_t i = 0; i < doc["participants"].size(); ++i) {
    const json& p = doc["participants"][i];
    ExperimentParticipant q;
    q.id = p["id"].get<std::string>();
    q.script = p["script"].get<std::string>();
    q.model = p.value("model", std::string());
    q.seed = p.contains("seed") ? p["seed"].get<std::uint64_t>() : fnv1a64(q.id);
    if (p.contains("params"))
      for (const auto& [k, v] : p["params"].items()) q.params[k] = v.get<double>();
    if (!ids.insert(q.id).second)
      throw ConfigError(path, "participants[" + std::to_string(i) + "].id", q.id,
                        "is used by another participant");
    out.push_back(std::move(q));
  }
  return out;
}

// A counterbalanced order is balanced only over whole squares: say so rather than silently unbalance.
void warnUnbalanced(const Experiment& x) {
  if (x.order == "latin" || x.order == "williams") {
    const std::size_t n = x.conditions.size();
    const std::size_t rows = x.order == "williams" && n % 2 == 1 ? 2 * n : n;
    if (x.participants.size() % rows != 0) {
      std::fprintf(stderr,
                   "pavtrainer: warning: %s: %zu participants is not a multiple of the %zu orders of the %s "
                   "square: the conditions' order is not fully counterbalanced\n",
                   x.path.c_str(), x.participants.size(), rows, x.order.c_str());
    }
  }
}

}  // namespace

Experiment loadExperiment(const std::string& path, const std::string& schema_path) {
  const json doc = detail::parseFile(path);
  validateSchema(doc, path, schema_path);
  Experiment x;
  x.path = path;
  x.canonical = doc.dump();
  x.hash = fnv1a64Hex(x.canonical);
  x.name = doc.at("name").get<std::string>();
  x.description = doc.value("description", std::string());
  if (doc.contains("duration")) x.duration_s = doc["duration"].get<double>();
  x.sensor = doc.value("sensor", std::string());
  if (doc.contains("set")) x.set = doc["set"].get<std::vector<std::string>>();
  x.order = doc.value("order", std::string("williams"));
  if (doc.contains("tlx")) {
    x.tlx = doc["tlx"]["ask"].get<std::string>();
    x.tlx_after = doc["tlx"].value("after", std::string("session"));
  }
  if (doc.contains("sagat"))
    std::tie(x.sagat, x.sagat_queries) = detail::sagatBlockOptions(doc["sagat"], path, "sagat");
  x.conditions = readConditions(doc, path);
  const auto names_list = [&](const char* key, std::vector<std::string>& out) {
    if (doc.contains(key)) out = doc[key].get<std::vector<std::string>>();
    for (std::size_t i = 0; i < out.size(); ++i) {
      for (std::size_t k = 0; k < i; ++k) {
        if (out[k] == out[i])
          throw ConfigError(path, std::string(key) + "[" + std::to_string(i) + "]", out[i],
                            "is listed twice");
      }
    }
  };
  names_list("scenarios", x.scenarios);
  names_list("lessons", x.lessons);
  x.participants = readParticipants(doc, path);
  if (doc.contains("seeds")) {
    x.seeds = doc["seeds"].get<std::vector<std::uint64_t>>();
    std::set<std::uint64_t> seen;
    for (std::size_t i = 0; i < x.seeds.size(); ++i) {
      if (!seen.insert(x.seeds[i]).second)
        throw ConfigError(path, "seeds[" + std::to_string(i) + "]", std::to_string(x.seeds[i]),
                          "is listed twice");
    }
  }
  warnUnbalanced(x);
  return x;
}

std::string participantScript(const std::string& script_path, const std::string& model, const std::string& id,
                              const std::map<std::string, double>& params, const std::string& where) {
  json doc = detail::parseFile(script_path);
  if (!doc.is_object() || doc.value("type", std::string()) != "operator" || !doc.contains("participants") ||
      !doc["participants"].is_array() || doc["participants"].empty()) {
    throw ConfigError(where, "script", script_path,
                      "must be an operator pilot script (\"type\": \"operator\", with participants)");
  }
  const json& list = doc["participants"];
  const json* chosen = nullptr;
  if (model.empty()) {
    if (list.size() != 1)
      throw ConfigError(
          where, "model", "(missing)",
          "is required: " + script_path + " has " + std::to_string(list.size()) + " participants");
    chosen = &list[0];
  }
  std::string known;
  for (const auto& p : list) {
    const std::string pid = p.is_object() ? p.value("id", std::string()) : std::string();
    known += (known.empty() ? "" : ", ") + pid;
    if (!chosen && pid == model) chosen = &p;
  }
  if (!chosen)
    throw ConfigError(where, "model", model, "is not a participant of " + script_path + " (" + known + ")");
  json one = *chosen;
  one["id"] = id;
  for (const auto& [k, v] : params) one[k] = v;
  doc["participants"] = json::array({one});
  doc["name"] = doc.value("name", std::string("operators")) + "/" + id;
  return doc.dump(1) + "\n";
}

std::string studyFileJson(const StudyFileContent& c) {
  json j;
  j["cells"] = c.cells;
  j["created_utc"] = c.created_utc;
  try {
    j["experiment"] = json::parse(c.experiment_canonical);
  } catch (const json::parse_error&) {  // a --set value that is not UTF-8
    throw ConfigError("(command line)", "--set", "(one of them)",
                      "is not UTF-8: it cannot be written into the results folder's study.json");
  }
  j["experiment_hash"] = c.experiment_hash;
  j["experiment_path"] = c.experiment_path;
  j["format"] = "pavtrainer-study";
  j["format_version"] = 1;
  j["kind"] = c.kind;
  j["name"] = c.name;
  try {
    return j.dump(1) + "\n";
  } catch (const json::type_error&) {
    throw ConfigError("(command line)", "EXPERIMENT", c.experiment_path,
                      "is not UTF-8: it cannot be written into the results folder's study.json (rename it)");
  }
}

bool isStudyFolder(const std::string& dir) {
  std::error_code ec;
  return std::filesystem::is_directory(dir, ec) &&
         std::filesystem::is_regular_file(std::filesystem::path(dir) / "study.json", ec);
}

StudyFolder readStudyFolder(const std::string& dir) {
  const std::string path = (std::filesystem::path(dir) / "study.json").string();
  if (!isStudyFolder(dir))
    throw ConfigError(dir, "study.json", "(missing)", "is not a results folder of pavtrainer batch");
  const json j = detail::parseFile(path);
  if (!j.is_object() || j.value("format", std::string()) != "pavtrainer-study")
    throw ConfigError(path, "format", j.is_object() ? detail::excerpt(j.value("format", json())) : "",
                      "is not a pavtrainer study file");
  StudyFolder f;
  try {
    f.kind = j.at("kind").get<std::string>();
    f.name = j.at("name").get<std::string>();
    f.experiment_hash = j.at("experiment_hash").get<std::string>();
    f.cells = j.at("cells").get<std::size_t>();
    f.experiment_path = j.value("experiment_path", std::string());
    if (f.kind == "safety") {
      const json& x = j.at("experiment");
      f.count = x.at("count").get<std::size_t>();
      f.seed = x.at("seed").get<std::uint64_t>();
      f.mode = x.at("mode").get<std::string>();
      f.ablation = x.at("ablation").get<bool>();
      f.set = x.at("set").get<std::vector<std::string>>();
      f.pilot = x.value("pilot", std::string("careless"));
      f.participants = x.value("participants", std::string());
    } else if (j.contains("experiment") && j["experiment"].contains("conditions")) {
      for (const auto& c : j["experiment"]["conditions"])
        f.conditions.push_back(c.at("name").get<std::string>());
    }
  } catch (const json::exception& e) {
    throw ConfigError(path, "", "", std::string("is not a complete study file: ") + e.what());
  }
  return f;
}

}  // namespace pav::recordings
