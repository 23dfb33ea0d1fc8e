#include "recordings/json/detail/sagat_json.hpp"

#include <vector>

#include "core/text.hpp"
#include "recordings/json/detail/json_read.hpp"

namespace pav::recordings::detail {
namespace {

using nlohmann::json;

constexpr const char* kQueries[] = {"obstacle", "traffic", "gate", "altitude"};

std::string times(ObjectReader& r) {
  const json& t = r.at("times_s");
  if (!t.is_array() || t.empty() || t.size() > 100)
    r.fail("times_s", t, "must be a list of 1 to 100 probe times [s]");
  std::string out;
  double last = -1.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const std::string key = "times_s[" + std::to_string(i) + "]";
    if (!t[i].is_number() || !numberOk(t[i].get<double>(), ">=0")) r.fail(key, t[i], "must be a time >= 0 s");
    const double v = t[i].get<double>();
    if (v <= last) r.fail(key, t[i], "must be after the time before it (the times ascending)");
    last = v;
    out += (out.empty() ? "" : ",") + core::exactText(v);
  }
  return out;
}

std::string draws(ObjectReader& r) {
  auto k = r.child("random");
  int count = 0;
  double lo = -1.0, hi = -1.0;
  for (const char* key : {"count", "min_s", "max_s"})
    if (!k.has(key)) k.fail(key, json(), "is required (random: count times in [min_s, max_s])");
  k.integer("count", count, 1, 100);
  k.number("min_s", lo, ">=0");
  k.number("max_s", hi, ">=0");
  if (hi < lo) k.fail("max_s", json(hi), "must be >= min_s = " + core::exactText(lo));
  k.finish();
  return "random:" + std::to_string(count) + ":" + core::exactText(lo) + ":" + core::exactText(hi);
}

std::string queries(ObjectReader& r) {
  const json& q = r.at("queries");
  if (!q.is_array() || q.empty())
    r.fail("queries", q, "must be a list of queries (obstacle, traffic, gate, altitude)");
  std::string out;
  std::vector<std::string> seen;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const std::string key = "queries[" + std::to_string(i) + "]";
    const std::string name = q[i].is_string() ? q[i].get<std::string>() : std::string();
    bool known = false;
    for (const char* k : kQueries) known = known || name == k;
    if (!known) r.fail(key, q[i], "must be obstacle, traffic, gate or altitude");
    for (const auto& s : seen)
      if (s == name) r.fail(key, q[i], "is listed twice");
    seen.push_back(name);
    out += (out.empty() ? "" : ",") + name;
  }
  return out;
}

}  // namespace

std::pair<std::string, std::string> sagatBlockOptions(const json& block, const std::string& file,
                                                      const std::string& where) {
  if (!block.is_object()) throw ConfigError(file, where, excerpt(block), "must be an object");
  ObjectReader r(block, file, where);
  if (r.has("times_s") == r.has("random"))
    throw ConfigError(
        file, where, excerpt(block),
        "must give either times_s (the probe times) or random (count times drawn in [min_s, max_s])");
  std::pair<std::string, std::string> out;
  out.first = r.has("times_s") ? times(r) : draws(r);
  if (r.has("queries")) out.second = queries(r);
  r.finish();
  return out;
}

}  // namespace pav::recordings::detail
