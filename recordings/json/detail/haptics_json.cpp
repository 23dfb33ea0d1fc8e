// The scenario's `haptics` section, read and written from haptics::visitParams (keys, units, ranges) like the
// field's and the vehicle's sections.
#include "haptics/law.hpp"
#include "recordings/json/detail/params_json.hpp"

namespace pav::recordings::detail {
namespace {

class HapticsReader {
 public:
  explicit HapticsReader(ObjectReader& r) : r_(r) {}
  void operator()(const avoidance::ParamInfo& i, double& v) {
    if (!r_.has(i.key)) return;
    const auto& j = r_.at(i.key);
    if (!j.is_number() || !i.range.contains(j.get<double>())) {
      r_.fail(i.key, j, i.range.rule() + (*i.unit ? std::string(" [") + i.unit + "]" : std::string()));
    }
    v = j.get<double>();
  }

 private:
  ObjectReader& r_;
};

struct HapticsWriter {
  nlohmann::json& j;
  void operator()(const avoidance::ParamInfo& i, double v) { j[i.key] = v; }
};

}  // namespace

void readHaptics(ObjectReader& r, haptics::HapticsParams& p) {
  std::string law = haptics::lawName(p.law);
  r.string("law", law);
  if (!haptics::lawFromName(law, p.law))
    r.fail("law", law, "must be force, stiffness, vibration, filter or off");
  std::string source = haptics::vibrationSourceName(p.vibration_source);
  r.string("vibration_source", source);
  if (!haptics::vibrationSourceFromName(source, p.vibration_source))
    r.fail("vibration_source", source, "must be ttc or potential");
  HapticsReader reader(r);
  haptics::visitParams(p, reader);
  validated(r.file(), "", [&] { haptics::validate(p); });
}

nlohmann::json hapticsJson(const haptics::HapticsParams& p) {
  nlohmann::json j = {{"law", haptics::lawName(p.law)},
                      {"vibration_source", haptics::vibrationSourceName(p.vibration_source)}};
  HapticsWriter writer{j};
  haptics::visitParams(p, writer);
  return j;
}

}  // namespace pav::recordings::detail
