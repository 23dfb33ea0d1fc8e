#include "recordings/json/detail/urban_json.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/check.hpp"
#include "recordings/json/detail/params_json.hpp"
#include "recordings/scenario/polygon.hpp"
#include "recordings/scenario/traffic_path.hpp"

namespace pav::recordings::detail {
namespace {

using nlohmann::json;

// An array of n numbers under key (a 2-vector, a [from, to] pair, a route point).
template <int N>
Eigen::Matrix<double, N, 1> numbers(ObjectReader& r, const json& v, const std::string& field) {
  if (!v.is_array() || v.size() != static_cast<std::size_t>(N))
    throw ConfigError(r.file(), field, excerpt(v), "must be an array of " + std::to_string(N) + " numbers");
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) {
    if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
      throw ConfigError(r.file(), field + "[" + std::to_string(i) + "]", excerpt(v[i]),
                        "must be a finite number");
    out[i] = v[i].get<double>();
  }
  return out;
}

template <int N>
void fixed(ObjectReader& r, const char* key, Eigen::Matrix<double, N, 1>& out) {
  if (r.has(key)) out = numbers<N>(r, r.at(key), r.fieldName(key));
}

std::vector<Eigen::Vector2d> points2(ObjectReader& r, const char* key) {
  const json& list = r.at(key);
  if (!list.is_array()) r.fail(key, list, "must be an array of [x, y] points");
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i < list.size(); ++i)
    out.push_back(numbers<2>(r, list[i], r.fieldName(key) + "[" + std::to_string(i) + "]"));
  return out;
}

template <class F>
void eachObject(ObjectReader& r, const char* key, F&& f) {
  if (!r.has(key)) return;
  const json& list = r.at(key);
  if (!list.is_array()) r.fail(key, list, "must be an array of objects");
  for (std::size_t i = 0; i < list.size(); ++i) {
    ObjectReader o(list[i], r.file(), r.fieldName(std::string(key) + "[" + std::to_string(i) + "]"));
    f(o, i);
    o.finish();
  }
}

json vec2Json(const Eigen::Vector2d& v) {
  return json::array({v.x(), v.y()});
}

json pointsJson(const std::vector<Eigen::Vector2d>& ps) {
  json a = json::array();
  for (const auto& p : ps) a.push_back(vec2Json(p));
  return a;
}

// The one thrower (core/check.hpp), the value as its JSON text.
[[noreturn]] void bad(const std::string& field, const json& value, const std::string& rule) {
  core::rejectField(field, value.dump(), rule);
}

json shown(double v) {
  return std::isfinite(v) ? json(v) : json(std::to_string(v));
}

void inRange(const std::string& field, double v, double lo, double hi, const char* unit) {
  if (std::isfinite(v) && v >= lo && v <= hi) return;
  std::ostringstream rule;
  rule << "must be in [" << lo << ", " << hi << "] " << unit;
  bad(field, shown(v), rule.str());
}

void positive(const std::string& field, double v, double hi, const char* unit) {
  if (std::isfinite(v) && v > 0.0 && v <= hi) return;
  std::ostringstream rule;
  rule << "must be in (0, " << hi << "] " << unit;
  bad(field, shown(v), rule.str());
}

constexpr double kMaxCoordinate_m = 1e6;
constexpr double kMaxAltitude_m = 1e5;
constexpr int kMaxId = 1000000;

std::string at(const char* list, std::size_t i) {
  return std::string(list) + "[" + std::to_string(i) + "]";
}

}  // namespace

void readCity(ObjectReader& r, CitySpec& c) {
  if (r.has("texture")) {
    std::string t;
    r.string("texture", t);
    if (t != "textured" && t != "plain") r.fail("texture", t, "must be one of \"textured\", \"plain\"");
    c.textured = t == "textured";
  }
  r.number("albedo", c.albedo, ">=0");
  if (r.has("points")) {
    auto p = r.child("points");
    p.number("spacing", c.point_spacing_m, ">0");
    p.number("range", c.point_range_m, ">0");
    p.finish();
  }
  eachObject(r, "buildings", [&](ObjectReader& o, std::size_t i) {
    BuildingSpec b;
    b.id = 1000 + static_cast<int>(i);
    o.integer("id", b.id, 1, kMaxId);
    if (o.has("footprint")) {
      if (o.has("center") || o.has("size"))
        o.fail("footprint", o.at("footprint"), "a building has a footprint or center and size, not both");
      b.footprint_W = points2(o, "footprint");
      const std::string problem = polygonProblem(b.footprint_W);
      if (!problem.empty()) o.fail("footprint", o.at("footprint"), problem);
      Eigen::Vector2d lo = b.footprint_W.front(), hi = lo;
      for (const auto& q : b.footprint_W) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
      b.center_W = 0.5 * (lo + hi);
      b.size_m = hi - lo;
    } else {
      if (!o.has("center") || !o.has("size"))
        o.fail("center", json(nullptr), "a building needs center and size, or a footprint");
      fixed<2>(o, "center", b.center_W);
      fixed<2>(o, "size", b.size_m);
    }
    o.number("base", b.base_m, ">=0");
    o.number("top", b.top_m, ">0");
    c.buildings.push_back(b);
  });
  if (r.has("grid")) {
    auto g = r.child("grid");
    Eigen::Vector2d blocks(c.grid.blocks_x, c.grid.blocks_y);
    if (g.has("blocks")) {
      const json& v = g.at("blocks");
      if (!v.is_array() || v.size() != 2 || !v[0].is_number_integer() || !v[1].is_number_integer() ||
          v[0].get<long long>() < 1 || v[1].get<long long>() < 1 || v[0].get<long long>() > 1000 ||
          v[1].get<long long>() > 1000) {
        g.fail("blocks", v, "must be [nx, ny], integers in [1, 1000]");
      }
      c.grid.blocks_x = v[0].get<int>();
      c.grid.blocks_y = v[1].get<int>();
    } else {
      g.fail("blocks", json(nullptr), "is required: [nx, ny] blocks");
    }
    fixed<2>(g, "origin", c.grid.origin_W);
    fixed<2>(g, "block", c.grid.block_m);
    g.number("street", c.grid.street_m, ">0");
    g.unsignedInteger("seed", c.grid.seed);
    g.number("vacancy", c.grid.vacancy, ">=0");
    g.integer("first_id", c.grid.first_id, 1, kMaxId);
    if (g.has("height")) {
      auto h = g.child("height");
      std::string kind = "uniform";
      h.string("distribution", kind);
      if (kind != "uniform" && kind != "lognormal")
        h.fail("distribution", kind, "must be one of \"uniform\", \"lognormal\"");
      c.grid.height.kind =
          kind == "uniform" ? HeightDistribution::Kind::kUniform : HeightDistribution::Kind::kLognormal;
      h.number("min", c.grid.height.min_m, ">0");
      h.number("max", c.grid.height.max_m, ">0");
      h.number("median", c.grid.height.median_m, ">0");
      h.number("sigma", c.grid.height.sigma, ">=0");
      h.finish();
    }
    g.finish();
  }
}

json cityJson(const CitySpec& c) {
  json buildings = json::array();
  for (const auto& b : c.buildings) {
    if (b.prism()) {
      buildings.push_back(
          {{"id", b.id}, {"footprint", pointsJson(b.footprint_W)}, {"base", b.base_m}, {"top", b.top_m}});
      continue;
    }
    buildings.push_back({{"id", b.id},
                         {"center", vec2Json(b.center_W)},
                         {"size", vec2Json(b.size_m)},
                         {"base", b.base_m},
                         {"top", b.top_m}});
  }
  json j = {{"texture", c.textured ? "textured" : "plain"},
            {"albedo", c.albedo},
            {"points", {{"spacing", c.point_spacing_m}, {"range", c.point_range_m}}},
            {"buildings", buildings}};
  if (c.grid.enabled()) {
    const auto& g = c.grid;
    j["grid"] = {
        {"blocks", {g.blocks_x, g.blocks_y}},
        {"origin", vec2Json(g.origin_W)},
        {"block", vec2Json(g.block_m)},
        {"street", g.street_m},
        {"seed", g.seed},
        {"vacancy", g.vacancy},
        {"first_id", g.first_id},
        {"height",
         {{"distribution", g.height.kind == HeightDistribution::Kind::kUniform ? "uniform" : "lognormal"},
          {"min", g.height.min_m},
          {"max", g.height.max_m},
          {"median", g.height.median_m},
          {"sigma", g.height.sigma}}}};
  }
  return j;
}

void readWind(ObjectReader& r, WindSpec& w) {
  r.vec3("mean", w.mean_W);
  if (r.has("gusts")) {
    auto g = r.child("gusts");
    w.gusts = true;
    g.number("w20", w.w20_mps, ">=0");
    g.number("altitude", w.altitude_m, ">0");
    g.vec3("sigma", w.sigma_mps, ">=0");
    g.vec3("length", w.length_m, ">0");
    g.unsignedInteger("seed", w.seed);
    g.finish();
  }
}

json windJson(const WindSpec& w) {
  json j = {{"mean", vec3Json(w.mean_W)}};
  if (w.gusts) {
    j["gusts"] = {{"w20", w.w20_mps}, {"altitude", w.altitude_m}, {"seed", w.seed}};
    if (w.sigma_mps.minCoeff() >= 0.0) j["gusts"]["sigma"] = vec3Json(w.sigma_mps);
    if (w.length_m.minCoeff() > 0.0) j["gusts"]["length"] = vec3Json(w.length_m);
  }
  return j;
}

namespace {

// A column of airspace: its floor and ceiling above the ground, in metres.
void readFloorCeiling(ObjectReader& o, double& floor_m, double& ceiling_m) {
  o.number("floor", floor_m, ">=0");
  o.number("ceiling", ceiling_m, ">0");
}

// A [from, until] pair, each member keeping its default when the key is absent.
void readPair(ObjectReader& o, const char* key, double& from, double& until) {
  Eigen::Vector2d pair(from, until);
  fixed<2>(o, key, pair);
  from = pair.x();
  until = pair.y();
}

// The airways and the altitude layers by heading.
void readCorridors(ObjectReader& r, AirspaceSpec& a) {
  eachObject(r, "airways", [&](ObjectReader& o, std::size_t i) {
    AirwaySpec w;
    w.name = "airway" + std::to_string(i + 1);
    o.string("name", w.name);
    w.polyline_W = points2(o, "polyline");
    o.number("half_width", w.half_width_m, ">0");
    readFloorCeiling(o, w.floor_m, w.ceiling_m);
    o.boolean("two_way", w.two_way);
    o.number("speed_limit", w.speed_limit_mps, ">=0");
    a.airways.push_back(w);
  });
  eachObject(r, "layers", [&](ObjectReader& o, std::size_t) {
    AltitudeLayer l;
    readPair(o, "headings", l.heading_from_deg, l.heading_to_deg);
    readFloorCeiling(o, l.floor_m, l.ceiling_m);
    a.layers.push_back(l);
  });
}

// The gates, in their order (1, 2, ... unless given).
void readGates(ObjectReader& r, AirspaceSpec& a) {
  eachObject(r, "gates", [&](ObjectReader& o, std::size_t i) {
    GateSpec g;
    g.order = static_cast<int>(i) + 1;
    if (!o.has("center")) o.fail("center", json(nullptr), "a gate needs a center");
    o.vec3("center", g.center_W);
    fixed<2>(o, "size", g.size_m);
    o.number("heading", g.heading_deg);
    o.integer("order", g.order, 1, 100000);
    a.gates.push_back(g);
  });
}

void readGeofences(ObjectReader& r, AirspaceSpec& a) {
  eachObject(r, "geofences", [&](ObjectReader& o, std::size_t i) {
    GeofenceSpec g;
    g.name = "geofence" + std::to_string(i + 1);
    o.string("name", g.name);
    g.polygon_W = points2(o, "polygon");
    readFloorCeiling(o, g.floor_m, g.ceiling_m);
    readPair(o, "active", g.active_from_s, g.active_until_s);
    a.geofences.push_back(g);
  });
}

// The route: [x, y, z] points.
void readRoute(ObjectReader& r, AirspaceSpec& a) {
  if (r.has("route")) {
    const json& list = r.at("route");
    if (!list.is_array()) r.fail("route", list, "must be an array of [x, y, z] points");
    for (std::size_t i = 0; i < list.size(); ++i)
      a.route_W.push_back(numbers<3>(r, list[i], r.fieldName("route[" + std::to_string(i) + "]")));
  }
}

// The vertiports, the origin and destination pads and the landing rules.
void readVertiports(ObjectReader& r, AirspaceSpec& a) {
  eachObject(r, "vertiports", [&](ObjectReader& o, std::size_t i) {
    VertiportSpec v;
    v.name = "pad" + std::to_string(i + 1);
    o.string("name", v.name);
    if (!o.has("center")) o.fail("center", json(nullptr), "a vertiport needs a center");
    o.vec3("center", v.center_W);
    fixed<2>(o, "size", v.size_m);
    o.number("heading", v.heading_deg);
    a.vertiports.push_back(v);
  });
  r.string("origin", a.origin);
  r.string("destination", a.destination);
  if (r.has("landing")) {
    auto l = r.child("landing");
    l.number("rest_height", a.landing.rest_height_m, ">0");
    l.number("rest_speed", a.landing.rest_speed_mps, ">0");
    l.number("rest_time", a.landing.rest_time_s, ">=0");
    l.number("approach_height", a.landing.approach_height_m, ">0");
    l.number("max_touchdown_speed", a.landing.max_touchdown_mps, ">0");
    l.finish();
  }
}

void readSeparation(ObjectReader& r, AirspaceSpec& a) {
  if (r.has("separation")) {
    auto s = r.child("separation");
    s.number("horizontal", a.separation.horizontal_m, ">0");
    s.number("vertical", a.separation.vertical_m, ">0");
    s.number("lookahead", a.separation.lookahead_s, ">=0");
    s.finish();
  }
}

}  // namespace

void readAirspace(ObjectReader& r, AirspaceSpec& a) {
  readCorridors(r, a);
  readGates(r, a);
  readGeofences(r, a);
  readRoute(r, a);
  readVertiports(r, a);
  readSeparation(r, a);
}

json airspaceJson(const AirspaceSpec& a) {
  json airways = json::array(), layers = json::array(), gates = json::array(), fences = json::array();
  for (const auto& w : a.airways) {
    airways.push_back({{"name", w.name},
                       {"polyline", pointsJson(w.polyline_W)},
                       {"half_width", w.half_width_m},
                       {"floor", w.floor_m},
                       {"ceiling", w.ceiling_m},
                       {"two_way", w.two_way},
                       {"speed_limit", w.speed_limit_mps}});
  }
  for (const auto& l : a.layers) {
    layers.push_back({{"headings", {l.heading_from_deg, l.heading_to_deg}},
                      {"floor", l.floor_m},
                      {"ceiling", l.ceiling_m}});
  }
  for (const auto& g : a.gates) {
    gates.push_back({{"center", vec3Json(g.center_W)},
                     {"size", vec2Json(g.size_m)},
                     {"heading", g.heading_deg},
                     {"order", g.order}});
  }
  for (const auto& g : a.geofences) {
    fences.push_back({{"name", g.name},
                      {"polygon", pointsJson(g.polygon_W)},
                      {"floor", g.floor_m},
                      {"ceiling", g.ceiling_m},
                      {"active", {g.active_from_s, g.active_until_s}}});
  }
  json route = json::array();
  for (const auto& p : a.route_W) route.push_back(vec3Json(p));
  json j = {{"airways", airways},
            {"route", route},
            {"layers", layers},
            {"gates", gates},
            {"geofences", fences},
            {"separation",
             {{"horizontal", a.separation.horizontal_m},
              {"vertical", a.separation.vertical_m},
              {"lookahead", a.separation.lookahead_s}}}};
  // Only when there are pads: the headers of scenarios without them keep their bytes.
  if (!a.vertiports.empty()) {
    json pads = json::array();
    for (const auto& v : a.vertiports) {
      pads.push_back({{"name", v.name},
                      {"center", vec3Json(v.center_W)},
                      {"size", vec2Json(v.size_m)},
                      {"heading", v.heading_deg}});
    }
    j["vertiports"] = pads;
    j["origin"] = a.origin;
    j["destination"] = a.destination;
    j["landing"] = {{"rest_height", a.landing.rest_height_m},
                    {"rest_speed", a.landing.rest_speed_mps},
                    {"rest_time", a.landing.rest_time_s},
                    {"approach_height", a.landing.approach_height_m},
                    {"max_touchdown_speed", a.landing.max_touchdown_mps}};
  }
  return j;
}

namespace {

const char* turnText(Turn t) {
  return t == Turn::kFlyBy ? "fly-by" : t == Turn::kFlyOver ? "fly-over" : "sharp";
}

void readTurn(ObjectReader& r, const char* key, Turn& out) {
  if (!r.has(key)) return;
  std::string v;
  r.string(key, v);
  if (v == "sharp") {
    out = Turn::kSharp;
  } else if (v == "fly-by") {
    out = Turn::kFlyBy;
  } else if (v == "fly-over") {
    out = Turn::kFlyOver;
  } else {
    r.fail(key, json(v), "must be \"sharp\", \"fly-by\" or \"fly-over\"");
  }
}

}  // namespace

void readTraffic(ObjectReader& r, TrafficSpec& t) {
  r.unsignedInteger("seed", t.seed);
  eachObject(r, "pavs", [&](ObjectReader& o, std::size_t i) {
    TrafficPavSpec p;
    p.id = 50000 + static_cast<int>(i);
    o.integer("id", p.id, 1, kMaxId);
    o.number("spawn", p.spawn_t_s);
    // The PAV's default turn first: a point given as [x, y, z, speed] takes it.
    Turn turn = Turn::kSharp;
    readTurn(o, "turn", turn);
    o.number("max_bank", p.max_bank_deg);
    o.number("max_turn_rate", p.max_turn_rate_deg_s);
    const json& route = o.at("route");
    if (!route.is_array())
      o.fail("route", route, "must be an array of [x, y, z, speed] or {\"at\", \"speed\", \"turn\"}");
    for (std::size_t k = 0; k < route.size(); ++k) {
      const std::string field = o.fieldName("route[" + std::to_string(k) + "]");
      if (route[k].is_object()) {
        ObjectReader q(route[k], o.file(), field);
        RoutePoint rp;
        rp.turn = turn;
        if (!q.has("at") || !q.has("speed"))
          q.fail("at", json(nullptr), "a route point object needs at [x, y, z] and speed");
        rp.p_W = numbers<3>(q, q.at("at"), q.fieldName("at"));
        q.number("speed", rp.speed_mps);
        readTurn(q, "turn", rp.turn);
        q.finish();
        p.route.push_back(rp);
        continue;
      }
      const Eigen::Vector4d v = numbers<4>(o, route[k], field);
      p.route.push_back({v.head<3>(), v[3], turn});
    }
    o.vec3("size", p.size_m, ">0");
    o.integer("points", p.points, 0, 100000);
    t.pavs.push_back(p);
  });
  eachObject(r, "flows", [&](ObjectReader& o, std::size_t i) {
    TrafficFlowSpec f;
    f.first_id = 60000 + 1000 * static_cast<int>(i);
    if (!o.has("airway")) o.fail("airway", json(nullptr), "a flow names its airway");
    o.string("airway", f.airway);
    o.boolean("reverse", f.reverse);
    o.integer("count", f.count, 0, 10000);
    o.number("first", f.first_t_s);
    o.number("interval", f.interval_s, ">0");
    o.number("jitter", f.jitter_s, ">=0");
    o.number("speed", f.speed_mps, ">0");
    o.number("speed_jitter", f.speed_jitter_mps, ">=0");
    o.integer("first_id", f.first_id, 1, kMaxId);
    readTurn(o, "turn", f.turn);
    t.flows.push_back(f);
  });
}

json trafficJson(const TrafficSpec& t) {
  json pavs = json::array(), flows = json::array();
  for (const auto& p : t.pavs) {
    // A sharp point as [x, y, z, speed] (the older sessions' bytes), a turning one as an object; the turn
    // radius's limits only for a route that turns.
    json route = json::array();
    for (const auto& q : p.route) {
      if (q.turn == Turn::kSharp) {
        route.push_back({q.p_W.x(), q.p_W.y(), q.p_W.z(), q.speed_mps});
      } else {
        route.push_back({{"at", vec3Json(q.p_W)}, {"speed", q.speed_mps}, {"turn", turnText(q.turn)}});
      }
    }
    json entry = {{"id", p.id},
                  {"spawn", p.spawn_t_s},
                  {"route", route},
                  {"size", vec3Json(p.size_m)},
                  {"points", p.points}};
    if (hasTurns(p)) {
      entry["max_bank"] = p.max_bank_deg;
      entry["max_turn_rate"] = p.max_turn_rate_deg_s;
    }
    pavs.push_back(entry);
  }
  for (const auto& f : t.flows) {
    flows.push_back({{"airway", f.airway},
                     {"reverse", f.reverse},
                     {"count", f.count},
                     {"first", f.first_t_s},
                     {"interval", f.interval_s},
                     {"jitter", f.jitter_s},
                     {"speed", f.speed_mps},
                     {"speed_jitter", f.speed_jitter_mps},
                     {"first_id", f.first_id}});
    if (f.turn != Turn::kSharp) flows.back()["turn"] = turnText(f.turn);
  }
  return {{"seed", t.seed}, {"pavs", pavs}, {"flows", flows}};
}

namespace {

// Ids are shared by obstacles, buildings and traffic: contacts name them.
class IdClaims {
 public:
  explicit IdClaims(const std::vector<ObstacleSpec>& obstacles) {
    for (const auto& o : obstacles) ids_.insert(o.id);
  }
  void claim(const std::string& field, int id) {
    if (!ids_.insert(id).second) bad(field, id, "is used by another obstacle, building or traffic PAV");
  }
  const std::set<int>& ids() const { return ids_; }

 private:
  std::set<int> ids_;
};

void validateCityPoints(const CitySpec& c, const avoidance::FieldParams& field) {
  if (!c.empty()) {
    inRange("city.albedo", c.albedo, 0.0, 1.0, "");
    positive("city.points.spacing", c.point_spacing_m, 1000.0, "m");
    positive("city.points.range", c.point_range_m, 10000.0, "m");
    // A face beyond the range is invisible to the points sensor: inside the SOI it must be seen.
    if (c.point_range_m < field.r_soi_m) {
      bad("city.points.range", c.point_range_m,
          "must be at least field.r_soi (" + json(field.r_soi_m).dump() +
              " m): faces inside the sphere of "
              "influence would be unseen");
    }
    // The lattice of one face within range: bounded, or one tick could claim gigabytes.
    if (c.point_range_m / c.point_spacing_m > 2000.0) {
      bad("city.points.spacing", c.point_spacing_m, "must be at least city.points.range / 2000");
    }
  }
}

void validateBuildings(const CitySpec& c, IdClaims& ids) {
  for (std::size_t i = 0; i < c.buildings.size(); ++i) {
    const BuildingSpec& b = c.buildings[i];
    const std::string f = at("city.buildings", i);
    if (b.prism()) {
      for (std::size_t k = 0; k < b.footprint_W.size(); ++k)
        for (int d = 0; d < 2; ++d)
          inRange(f + ".footprint[" + std::to_string(k) + "][" + std::to_string(d) + "]", b.footprint_W[k][d],
                  -kMaxCoordinate_m, kMaxCoordinate_m, "m");
      if (const std::string problem = polygonProblem(b.footprint_W); !problem.empty())
        bad(f + ".footprint", pointsJson(b.footprint_W), problem);
      if (b.footprint_W.size() > 256)
        bad(f + ".footprint", static_cast<int>(b.footprint_W.size()), "at most 256 vertices");
    }
    inRange(f + ".center[0]", b.center_W.x(), -kMaxCoordinate_m, kMaxCoordinate_m, "m");
    inRange(f + ".center[1]", b.center_W.y(), -kMaxCoordinate_m, kMaxCoordinate_m, "m");
    positive(f + ".size[0]", b.size_m.x(), 1e4, "m");
    positive(f + ".size[1]", b.size_m.y(), 1e4, "m");
    inRange(f + ".base", b.base_m, 0.0, kMaxAltitude_m, "m");
    positive(f + ".top", b.top_m, kMaxAltitude_m, "m");
    if (b.top_m <= b.base_m) bad(f + ".top", b.top_m, "must be above base (" + json(b.base_m).dump() + " m)");
    ids.claim(f + ".id", b.id);
  }
}

void validateGrid(const CitySpec& c) {
  if (c.grid.enabled()) {
    const CityGridSpec& g = c.grid;
    inRange("city.grid.origin[0]", g.origin_W.x(), -kMaxCoordinate_m, kMaxCoordinate_m, "m");
    inRange("city.grid.origin[1]", g.origin_W.y(), -kMaxCoordinate_m, kMaxCoordinate_m, "m");
    positive("city.grid.block[0]", g.block_m.x(), 1e4, "m");
    positive("city.grid.block[1]", g.block_m.y(), 1e4, "m");
    positive("city.grid.street", g.street_m, 1e4, "m");
    inRange("city.grid.vacancy", g.vacancy, 0.0, 1.0, "");
    const auto& h = g.height;
    positive("city.grid.height.min", h.min_m, kMaxAltitude_m, "m");
    positive("city.grid.height.max", h.max_m, kMaxAltitude_m, "m");
    if (h.max_m < h.min_m)
      bad("city.grid.height.max", h.max_m, "must be at least min (" + json(h.min_m).dump() + " m)");
    positive("city.grid.height.median", h.median_m, kMaxAltitude_m, "m");
    inRange("city.grid.height.sigma", h.sigma, 0.0, 5.0, "");
    const long long n = static_cast<long long>(g.blocks_x) * g.blocks_y;
    // Render labels are 16 bit: every obstacle, building and PAV needs one.
    if (n > 60000) bad("city.grid.blocks", json::array({g.blocks_x, g.blocks_y}), "at most 60000 blocks");
    if (g.first_id + n - 1 > kMaxId)
      bad("city.grid.first_id", g.first_id, "leaves no room for the grid's ids");
  }
}

void validateWind(const WindSpec& w) {
  for (int i = 0; i < 3; ++i)
    inRange("wind.mean[" + std::to_string(i) + "]", w.mean_W[i], -100.0, 100.0, "m/s");
  if (w.gusts) {
    inRange("wind.gusts.w20", w.w20_mps, 0.0, 100.0, "m/s");
    inRange("wind.gusts.altitude", w.altitude_m, 0.1, 1000.0, "m (MIL-F-8785C low altitude: below 1000 ft)");
    for (int i = 0; i < 3; ++i) {
      if (w.sigma_mps[i] >= 0.0)
        inRange("wind.gusts.sigma[" + std::to_string(i) + "]", w.sigma_mps[i], 0.0, 50.0, "m/s");
      if (w.length_m[i] > 0.0)
        inRange("wind.gusts.length[" + std::to_string(i) + "]", w.length_m[i], 0.1, 1e5, "m");
    }
  }
}

void validateAirways(const AirspaceSpec& a) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < a.airways.size(); ++i) {
    const AirwaySpec& w2 = a.airways[i];
    const std::string f = at("airspace.airways", i);
    if (w2.name.empty() || !names.insert(w2.name).second)
      bad(f + ".name", w2.name, "must be a unique, non-empty name");
    if (w2.polyline_W.size() < 2)
      bad(f + ".polyline", static_cast<int>(w2.polyline_W.size()), "needs at least two points");
    for (std::size_t k = 0; k < w2.polyline_W.size(); ++k) {
      for (int d = 0; d < 2; ++d)
        inRange(f + ".polyline[" + std::to_string(k) + "][" + std::to_string(d) + "]", w2.polyline_W[k][d],
                -kMaxCoordinate_m, kMaxCoordinate_m, "m");
      if (k > 0 && (w2.polyline_W[k] - w2.polyline_W[k - 1]).norm() < 1e-6)
        bad(f + ".polyline[" + std::to_string(k) + "]", vec2Json(w2.polyline_W[k]),
            "repeats the previous point");
    }
    positive(f + ".half_width", w2.half_width_m, 1e4, "m");
    inRange(f + ".floor", w2.floor_m, 0.0, kMaxAltitude_m, "m");
    positive(f + ".ceiling", w2.ceiling_m, kMaxAltitude_m, "m");
    if (w2.ceiling_m <= w2.floor_m)
      bad(f + ".ceiling", w2.ceiling_m, "must be above floor (" + json(w2.floor_m).dump() + " m)");
    inRange(f + ".speed_limit", w2.speed_limit_mps, 0.0, 1000.0, "m/s (0: none)");
  }
}

void validateLayers(const AirspaceSpec& a) {
  for (std::size_t i = 0; i < a.layers.size(); ++i) {
    const AltitudeLayer& l = a.layers[i];
    const std::string f = at("airspace.layers", i);
    inRange(f + ".headings[0]", l.heading_from_deg, 0.0, 360.0, "deg");
    inRange(f + ".headings[1]", l.heading_to_deg, 0.0, 360.0, "deg");
    if (l.heading_from_deg == l.heading_to_deg) bad(f + ".headings", l.heading_to_deg, "is an empty band");
    inRange(f + ".floor", l.floor_m, 0.0, kMaxAltitude_m, "m");
    positive(f + ".ceiling", l.ceiling_m, kMaxAltitude_m, "m");
    if (l.ceiling_m <= l.floor_m)
      bad(f + ".ceiling", l.ceiling_m, "must be above floor (" + json(l.floor_m).dump() + " m)");
  }
}

void validateGates(const AirspaceSpec& a) {
  std::set<int> orders;
  for (std::size_t i = 0; i < a.gates.size(); ++i) {
    const GateSpec& g = a.gates[i];
    const std::string f = at("airspace.gates", i);
    for (int d = 0; d < 3; ++d)
      inRange(f + ".center[" + std::to_string(d) + "]", g.center_W[d], -kMaxCoordinate_m, kMaxCoordinate_m,
              "m");
    positive(f + ".size[0]", g.size_m.x(), 1e4, "m");
    positive(f + ".size[1]", g.size_m.y(), 1e4, "m");
    inRange(f + ".heading", g.heading_deg, -360.0, 360.0, "deg");
    if (!orders.insert(g.order).second) bad(f + ".order", g.order, "is used by another gate");
  }
}

void validateGeofences(const AirspaceSpec& a) {
  for (std::size_t i = 0; i < a.geofences.size(); ++i) {
    const GeofenceSpec& g = a.geofences[i];
    const std::string f = at("airspace.geofences", i);
    if (g.polygon_W.size() < 3)
      bad(f + ".polygon", static_cast<int>(g.polygon_W.size()), "needs at least three vertices");
    for (std::size_t k = 0; k < g.polygon_W.size(); ++k)
      for (int d = 0; d < 2; ++d)
        inRange(f + ".polygon[" + std::to_string(k) + "][" + std::to_string(d) + "]", g.polygon_W[k][d],
                -kMaxCoordinate_m, kMaxCoordinate_m, "m");
    if (std::abs(signedArea2(g.polygon_W)) < 1e-9)
      bad(f + ".polygon", pointsJson(g.polygon_W), "has no area");
    // A bow tie or a pentagram has no one inside: the monitor and the report would each decide their own.
    if (const std::string problem = polygonProblem(g.polygon_W); !problem.empty())
      bad(f + ".polygon", pointsJson(g.polygon_W), "must be a simple polygon: " + problem);
    inRange(f + ".floor", g.floor_m, 0.0, kMaxAltitude_m, "m");
    positive(f + ".ceiling", g.ceiling_m, kMaxAltitude_m, "m");
    if (g.ceiling_m <= g.floor_m)
      bad(f + ".ceiling", g.ceiling_m, "must be above floor (" + json(g.floor_m).dump() + " m)");
    if (!(g.active_until_s > g.active_from_s))
      bad(f + ".active", json::array({g.active_from_s, g.active_until_s}),
          "must be [from, until] with until > from");
  }
}

void validateRoute(const AirspaceSpec& a) {
  if (a.route_W.size() == 1) bad("airspace.route", 1, "needs at least two points (or none)");
  for (std::size_t k = 0; k < a.route_W.size(); ++k)
    for (int d = 0; d < 3; ++d)
      inRange("airspace.route[" + std::to_string(k) + "][" + std::to_string(d) + "]", a.route_W[k][d],
              -kMaxCoordinate_m, kMaxCoordinate_m, "m");
}

void validateVertiports(const AirspaceSpec& a) {
  std::set<std::string> pads;
  for (std::size_t i = 0; i < a.vertiports.size(); ++i) {
    const VertiportSpec& v = a.vertiports[i];
    const std::string f = at("airspace.vertiports", i);
    if (v.name.empty() || !pads.insert(v.name).second)
      bad(f + ".name", v.name, "must be a unique, non-empty name");
    for (int d = 0; d < 2; ++d)
      inRange(f + ".center[" + std::to_string(d) + "]", v.center_W[d], -kMaxCoordinate_m, kMaxCoordinate_m,
              "m");
    inRange(f + ".center[2]", v.center_W.z(), 0.0, kMaxAltitude_m, "m (the pad's surface)");
    positive(f + ".size[0]", v.size_m.x(), 1e3, "m");
    positive(f + ".size[1]", v.size_m.y(), 1e3, "m");
    inRange(f + ".heading", v.heading_deg, -360.0, 360.0, "deg");
  }
  for (const auto& [key, name] :
       {std::pair<const char*, const std::string&>{"airspace.origin", a.origin},
        std::pair<const char*, const std::string&>{"airspace.destination", a.destination}}) {
    if (!name.empty() && !pads.count(name)) bad(key, name, "names no vertiport of airspace.vertiports");
  }
}

void validateLanding(const AirspaceSpec& a) {
  const LandingSpec& l = a.landing;
  positive("airspace.landing.rest_height", l.rest_height_m, 100.0, "m");
  positive("airspace.landing.rest_speed", l.rest_speed_mps, 100.0, "m/s");
  inRange("airspace.landing.rest_time", l.rest_time_s, 0.0, 3600.0, "s");
  positive("airspace.landing.approach_height", l.approach_height_m, 1000.0, "m");
  if (l.approach_height_m < l.rest_height_m)
    bad("airspace.landing.approach_height", l.approach_height_m,
        "must be at least rest_height (" + json(l.rest_height_m).dump() + " m)");
  positive("airspace.landing.max_touchdown_speed", l.max_touchdown_mps, 100.0, "m/s");
  positive("airspace.separation.horizontal", a.separation.horizontal_m, 1e4, "m");
  positive("airspace.separation.vertical", a.separation.vertical_m, 1e4, "m");
  inRange("airspace.separation.lookahead", a.separation.lookahead_s, 0.0, 3600.0, "s");
}

void validateTrafficPavs(const TrafficSpec& t, IdClaims& ids) {
  for (std::size_t i = 0; i < t.pavs.size(); ++i) {
    const TrafficPavSpec& p = t.pavs[i];
    const std::string f = at("traffic.pavs", i);
    ids.claim(f + ".id", p.id);
    inRange(f + ".spawn", p.spawn_t_s, -1e6, 1e6, "s");
    if (p.route.size() < 2) bad(f + ".route", static_cast<int>(p.route.size()), "needs at least two points");
    for (std::size_t k = 0; k < p.route.size(); ++k) {
      const std::string q = f + ".route[" + std::to_string(k) + "]";
      for (int d = 0; d < 3; ++d)
        inRange(q + "[" + std::to_string(d) + "]", p.route[k].p_W[d], -kMaxCoordinate_m, kMaxCoordinate_m,
                "m");
      positive(q + "[3]", p.route[k].speed_mps, 1000.0, "m/s");
      if (k > 0 && (p.route[k].p_W - p.route[k - 1].p_W).norm() < 1e-6)
        bad(q, p.route[k].p_W.x(), "repeats the previous point");
    }
    for (int d = 0; d < 3; ++d) positive(f + ".size[" + std::to_string(d) + "]", p.size_m[d], 100.0, "m");
    inRange(f + ".max_bank", p.max_bank_deg, 1.0, 80.0, "deg");
    inRange(f + ".max_turn_rate", p.max_turn_rate_deg_s, 0.1, 360.0, "deg/s");
    if (hasTurns(p)) trafficPath(p, f);  // the turns fit their legs
  }
}

void validateFlows(const TrafficSpec& t, const AirspaceSpec& a, IdClaims& ids) {
  for (std::size_t i = 0; i < t.flows.size(); ++i) {
    const TrafficFlowSpec& fl = t.flows[i];
    const std::string f = at("traffic.flows", i);
    const AirwaySpec* way = nullptr;
    for (const auto& w2 : a.airways)
      if (w2.name == fl.airway) way = &w2;
    if (!way) bad(f + ".airway", fl.airway, "names no airway of airspace.airways");
    if (fl.reverse && !way->two_way) bad(f + ".reverse", true, "airway " + fl.airway + " is one-way");
    inRange(f + ".first", fl.first_t_s, -1e6, 1e6, "s");
    positive(f + ".interval", fl.interval_s, 1e6, "s");
    inRange(f + ".jitter", fl.jitter_s, 0.0, 0.5 * fl.interval_s,
            "s (at most half the interval: spawns keep their order)");
    positive(f + ".speed", fl.speed_mps, 1000.0, "m/s");
    inRange(f + ".speed_jitter", fl.speed_jitter_mps, 0.0, 0.5 * fl.speed_mps,
            "m/s (at most half the speed)");
    if (fl.first_id + fl.count - 1 > kMaxId)
      bad(f + ".first_id", fl.first_id, "leaves no room for the flow's ids");
    for (int k = 0; k < fl.count; ++k) ids.claim(f + ".first_id", fl.first_id + k);
    if (fl.turn != Turn::kSharp && fl.count > 0) {
      // The turns at the fastest PAV's speed (the largest radius) fit the airway's legs: then every PAV's do.
      TrafficPavSpec probe;
      for (const auto& v : way->polyline_W)
        probe.route.push_back(
            {Eigen::Vector3d(v.x(), v.y(), 0.0), fl.speed_mps + fl.speed_jitter_mps, fl.turn});
      if (fl.reverse) std::reverse(probe.route.begin(), probe.route.end());
      try {
        trafficPath(probe, f);
      } catch (const std::invalid_argument& e) {
        bad(f + ".turn", turnText(fl.turn), std::string("on airway ") + fl.airway + ": " + e.what());
      }
    }
  }
}

void validateGridIds(const CitySpec& c, const IdClaims& ids) {
  if (!c.grid.enabled()) return;
  // Ranges, not each id: a 10 000-block grid claims first_id .. first_id + n - 1.
  const long long first = c.grid.first_id, n = static_cast<long long>(c.grid.blocks_x) * c.grid.blocks_y;
  for (const int id : ids.ids()) {
    if (id >= first && id < first + n)
      bad("city.grid.first_id", c.grid.first_id,
          "the grid's ids [" + std::to_string(first) + ", " + std::to_string(first + n - 1) +
              "] include id " + std::to_string(id) + " of another obstacle, building or traffic PAV");
  }
}

// The traffic PAVs a scenario flies: its own and every flow's.
std::size_t trafficCount(const TrafficSpec& t) {
  std::size_t n = t.pavs.size();
  for (const auto& fl : t.flows) n += static_cast<std::size_t>(fl.count);
  return n;
}

}  // namespace

// The checks in the order their errors are reported (the first broken rule is the message).
void validateUrban(const Scenario& s) {
  IdClaims ids(s.obstacles);
  validateCityPoints(s.city, s.field);
  validateBuildings(s.city, ids);
  validateGrid(s.city);
  validateWind(s.wind);
  const AirspaceSpec& a = s.airspace;
  validateAirways(a);
  validateLayers(a);
  validateGates(a);
  validateGeofences(a);
  validateRoute(a);
  validateVertiports(a);
  validateLanding(a);
  validateTrafficPavs(s.traffic, ids);
  validateFlows(s.traffic, a, ids);
  const std::size_t movers = trafficCount(s.traffic);
  if (movers > 10000) bad("traffic", static_cast<int>(movers), "at most 10000 traffic PAVs");
  validateGridIds(s.city, ids);
}

}  // namespace pav::recordings::detail
