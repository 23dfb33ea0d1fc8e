#include "trainer/export/mcap_export.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string_view>

#include "recordings/json/scenario_file.hpp"
#include "recordings/mcap/json_text.hpp"
#include "recordings/session/atomic_file.hpp"
#include "recordings/session/frame_fields.hpp"
#include "recordings/session/session_io.hpp"
#include "trainer/export/foxglove.hpp"
#include "trainer/version/version.hpp"
#include "trainer/world/world.hpp"

namespace pav::trainer {
namespace {

using mcap::JsonText;
using recordings::FieldInfo;
using recordings::Presence;

constexpr std::string_view kHapticsPrefix = "haptics.";

// The frame's fields as one JSON object (the /frame message) or as its jsonschema: one visitor of
// frame_fields.hpp each, so a field added there appears in both.
class FrameMessage {
 public:
  explicit FrameMessage(JsonText& w) : w_(w) {}
  void operator()(const FieldInfo& i, std::int64_t v) { w_.key(i.key).integer(v); }
  void operator()(const FieldInfo& i, std::size_t v) { w_.key(i.key).integer(static_cast<std::int64_t>(v)); }
  void operator()(const FieldInfo& i, double v) { w_.key(i.key).number(v); }
  void operator()(const FieldInfo& i, bool v) { w_.key(i.key).boolean(v); }
  void operator()(const FieldInfo& i, const Eigen::Vector3d& v) {
    w_.key(i.key);
    foxglove::vector3(w_, v);
  }
  void operator()(const FieldInfo& i, const vehicle::Command& c) {
    w_.key(i.key).beginObject().key("roll").number(c.roll_rad).key("pitch").number(c.pitch_rad);
    w_.key("yaw_rate").number(c.yaw_rate_radps).key("thrust").number(c.thrust_n).endObject();
  }
  void operator()(const FieldInfo& i, const std::array<double, 4>& a) {
    w_.key(i.key).beginArray();
    for (const double v : a) w_.number(v);
    w_.endArray();
  }
  template <class T>
  void operator()(const FieldInfo& i, const std::optional<T>& v) {
    if (v) {
      (*this)(i, *v);
    } else if (i.presence == Presence::kAlways) {
      w_.key(i.key).null();
    }
  }
  void operator()(const FieldInfo& i, const std::vector<recordings::FrameExtra>& extra) {
    if (extra.empty()) return;
    w_.key(i.key).beginObject();
    for (const auto& e : extra) {
      w_.key(e.name);
      if (e.value) {
        w_.number(*e.value);
      } else {
        w_.null();
      }
    }
    w_.endObject();
  }

 private:
  JsonText& w_;
};

class FrameSchema {
 public:
  void operator()(const FieldInfo& i, std::int64_t) { add(i, R"({"type":"integer")"); }
  void operator()(const FieldInfo& i, std::size_t) { add(i, R"({"type":"integer","minimum":0)"); }
  void operator()(const FieldInfo& i, double) { add(i, R"({"type":"number")"); }
  void operator()(const FieldInfo& i, bool) { add(i, R"({"type":"boolean")"); }
  void operator()(const FieldInfo& i, const Eigen::Vector3d&) { add(i, object({"x", "y", "z"})); }
  void operator()(const FieldInfo& i, const vehicle::Command&) {
    add(i, object({"roll", "pitch", "yaw_rate", "thrust"}));
  }
  void operator()(const FieldInfo& i, const std::array<double, 4>&) {
    add(i, R"({"type":"array","items":{"type":"number"},"minItems":4,"maxItems":4)");
  }
  template <class T>
  void operator()(const FieldInfo& i, const std::optional<T>&) {
    // null, or the value's own schema
    FrameSchema inner;
    inner(FieldInfo{i.key, "", ""}, T{});
    const std::string& s = inner.props_.front().second;
    add(i, R"({"anyOf":[{"type":"null"},)" + s + "]");
  }
  void operator()(const FieldInfo& i, const std::vector<recordings::FrameExtra>&) {
    add(i, R"({"type":"object","additionalProperties":{"type":["number","null"]})");
  }

  std::string schema() const {
    std::string s =
        R"({"title":"pavtrainer.Frame","description":"One control tick of a session, docs/session-format.md",)"
        R"("type":"object","properties":{"timestamp":)" +
        timeSchema() + ",";
    std::string required = "\"timestamp\"";
    for (std::size_t k = 0; k < props_.size(); ++k) {
      s += (k ? "," : "") + mcap::jsonQuote(props_[k].first) + ":" + props_[k].second;
      if (always_[k]) required += "," + mcap::jsonQuote(props_[k].first);
    }
    return s + "},\"required\":[" + required + "]}";
  }
  static std::string timeSchema() {
    return R"({"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0}},"required":["sec","nsec"]})";
  }

 private:
  static std::string object(std::initializer_list<const char*> keys) {
    std::string p, r;
    for (const char* k : keys) {
      p += (p.empty() ? "" : ",") + mcap::jsonQuote(k) + R"(:{"type":"number"})";
      r += (r.empty() ? "" : ",") + mcap::jsonQuote(k);
    }
    return R"({"type":"object","properties":{)" + p + "},\"required\":[" + r + "]";
  }
  // open: a schema object without its closing brace, so the description can be added.
  void add(const FieldInfo& i, const std::string& open) {
    std::string d = i.meaning;
    if (*i.unit) d += std::string(" [") + i.unit + "]";
    props_.emplace_back(i.key, open + (d.empty() ? "" : ",\"description\":" + mcap::jsonQuote(d)) + "}");
    always_.push_back(i.presence == Presence::kAlways);
  }
  std::vector<std::pair<std::string, std::string>> props_;
  std::vector<bool> always_;
};

std::string commandSchema() {
  return R"({"title":"pavtrainer.Command","description":"A roll/pitch/yaw-rate/thrust command: roll and pitch the )"
         R"(Z-Y-X Euler angles of R_WB (+pitch nose down) [rad], yaw rate [rad/s], thrust [N]","type":"object",)"
         R"("properties":{"timestamp":)" +
         FrameSchema::timeSchema() +
         R"(,"roll":{"type":"number"},"pitch":{"type":"number"},"yaw_rate":{"type":"number"},"thrust":)"
         R"({"type":"number"}},"required":["timestamp","roll","pitch","yaw_rate","thrust"]})";
}

std::string eventSchema() {
  const std::string v3 =
      R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}},"required":["x","y","z"]})";
  return R"({"title":"pavtrainer.Event","description":"A session event, docs/session-format.md#events",)"
         R"("type":"object","properties":{"timestamp":)" +
         FrameSchema::timeSchema() +
         R"(,"tick":{"type":"integer"},"t":{"type":"number"},"type":{"type":"string"},"detail":{"type":"string"},)"
         R"("impact":{"anyOf":[{"type":"null"},{"type":"object","properties":{"obstacle_id":{"type":["integer","null"]},)"
         R"("speed":{"type":"number"},"position":)" +
         v3 + R"(,"normal":)" + v3 +
         R"(},"required":["obstacle_id","speed","position","normal"]}]}},"required":["timestamp","tick","t","type","detail","impact"]})";
}

std::string hapticSchema() {
  return R"({"title":"pavtrainer.HapticCue","description":"The haptic cue of the frame: the frame's haptics.* )"
         R"(fields without the prefix, haptics/README.md","type":"object","properties":{"timestamp":)" +
         FrameSchema::timeSchema() +
         R"(},"additionalProperties":{"type":["number","null"]},"required":["timestamp"]})";
}

std::string commandMessage(std::uint64_t ns, const vehicle::Command& c) {
  JsonText w;
  w.beginObject().key("timestamp");
  foxglove::time(w, ns);
  w.key("roll").number(c.roll_rad).key("pitch").number(c.pitch_rad).key("yaw_rate").number(c.yaw_rate_radps);
  w.key("thrust").number(c.thrust_n);
  return w.endObject().take();
}

Eigen::Quaterniond attitude(const Eigen::Vector3d& rpy) {
  return Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX());
}

Eigen::Quaterniond yaw(double rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitZ()));
}

// Compass degrees (0 north = +y, 90 east = +x) as a direction in the x-y plane.
Eigen::Vector3d compass(double deg) {
  const double r = deg * std::numbers::pi / 180.0;
  return {std::sin(r), std::cos(r), 0.0};
}

constexpr foxglove::Rgba kObstacle{0.59, 0.43, 0.24, 0.85}, kBuilding{0.55, 0.55, 0.58, 0.55},
    kTraffic{0.2, 0.45, 0.95, 0.9}, kGate{0.1, 0.8, 0.25, 1.0}, kAirway{0.27, 0.51, 0.86, 0.12},
    kGeofence{0.85, 0.1, 0.1, 0.8}, kPad{0.95, 0.8, 0.1, 0.8}, kVehicle{0.9, 0.9, 0.95, 1.0},
    kForce{1.0, 0.55, 0.0, 1.0};

// A world object's boxes or prism where its centre is p_W.
void objectShape(const World& world, std::size_t k, const Eigen::Vector3d& p_W, const foxglove::Rgba& color,
                 foxglove::Entity& e) {
  const auto& o = world.objects[k];
  if (o.prism >= 0) {
    const auto& mesh = world.meshes[static_cast<std::size_t>(o.prism)];
    foxglove::Triangles t;
    t.color = color;
    for (const auto& tri : mesh.triangles)
      for (const int v : tri) t.points.push_back(mesh.vertices_W[static_cast<std::size_t>(v)]);
    e.triangles.push_back(std::move(t));
    return;
  }
  for (const auto& part : o.parts)
    e.cubes.push_back({{p_W + part.offset_m, Eigen::Quaterniond::Identity()}, part.size_m, color});
}

std::string number(double v) {
  JsonText w;
  return w.number(v).take();
}

}  // namespace

std::uint64_t tickNs(std::int64_t tick, int physics_hz) {
  const auto t = static_cast<std::uint64_t>(std::max<std::int64_t>(tick, 0));
  const auto hz = static_cast<std::uint64_t>(physics_hz);
  return t / hz * 1000000000u + t % hz * 1000000000u / hz;
}

struct SessionMcap::State {
  mcap::Writer w;
  recordings::Session header;
  World world;
  bool started = false, any_moving = false;
  std::uint16_t tf = 0, pose = 0, scene = 0, moving = 0, force = 0, pilot = 0, assist = 0, total = 0,
                frame = 0, haptics = 0, events = 0, log = 0, cloud = 0;
  bool has_haptics = false, has_cloud = false;

  State(mcap::Writer::Sink sink, const recordings::Session& h, const McapOptions& o)
      : w(std::move(sink),
          mcap::WriterOptions{o.compression, o.chunk_size, 9, "", std::string("pavtrainer ") + kVersion}),
        header(h),
        world(buildWorld(h.scenario)) {}

  std::uint64_t ns(std::int64_t tick) const { return tickNs(tick, header.scenario.physics_hz); }

  std::vector<foxglove::Entity> staticScene() const {
    std::vector<foxglove::Entity> out;
    const std::size_t n_obstacles = world.nObstacles();
    foxglove::Entity buildings{"buildings"};
    for (std::size_t k = 0; k < world.objects.size(); ++k) {
      const auto& o = world.objects[k];
      if (o.moving()) continue;
      if (k < n_obstacles) {
        foxglove::Entity e{"obstacle/" + std::to_string(o.id)};
        objectShape(world, k, o.motion.center_W, kObstacle, e);
        out.push_back(std::move(e));
      } else {
        objectShape(world, k, o.motion.center_W, kBuilding, buildings);
      }
    }
    if (!buildings.cubes.empty() || !buildings.triangles.empty()) out.push_back(std::move(buildings));
    const auto& air = header.scenario.airspace;
    for (const auto& g : air.gates) {
      foxglove::Entity e{"gate/" + std::to_string(g.order)};
      const Eigen::Vector3d n = compass(g.heading_deg), across(n.y(), -n.x(), 0.0),
                            up = Eigen::Vector3d::UnitZ();
      const double hw = 0.5 * g.size_m.x(), hh = 0.5 * g.size_m.y();
      foxglove::Line l{1, {}, 0.2, kGate};
      for (const auto& [a, b] : {std::pair{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}})
        l.points.push_back(g.center_W + a * hw * across + b * hh * up);
      e.lines.push_back(std::move(l));
      out.push_back(std::move(e));
    }
    for (const auto& a : air.airways) {
      foxglove::Entity e{"airway/" + a.name};
      foxglove::Line centre{0, {}, 0.3, {kAirway[0], kAirway[1], kAirway[2], 0.7}};
      const double mid = 0.5 * (a.floor_m + a.ceiling_m), height = a.ceiling_m - a.floor_m;
      for (std::size_t i = 0; i + 1 < a.polyline_W.size(); ++i) {
        const Eigen::Vector2d p0 = a.polyline_W[i], p1 = a.polyline_W[i + 1], d = p1 - p0;
        const Eigen::Vector2d c = 0.5 * (p0 + p1);
        e.cubes.push_back({{{c.x(), c.y(), mid}, yaw(std::atan2(d.y(), d.x()))},
                           {d.norm(), 2.0 * a.half_width_m, height},
                           kAirway});
      }
      for (const auto& p : a.polyline_W) centre.points.emplace_back(p.x(), p.y(), mid);
      e.lines.push_back(std::move(centre));
      out.push_back(std::move(e));
    }
    for (const auto& g : air.geofences) {
      foxglove::Entity e{"geofence/" + g.name};
      const double top = std::min(g.ceiling_m, g.floor_m + 300.0);  // an unbounded ceiling drawn 300 m up
      foxglove::Line floor{1, {}, 0.3, kGeofence}, ceiling{1, {}, 0.3, kGeofence},
          posts{2, {}, 0.3, kGeofence};
      for (const auto& p : g.polygon_W) {
        floor.points.emplace_back(p.x(), p.y(), g.floor_m);
        ceiling.points.emplace_back(p.x(), p.y(), top);
        posts.points.emplace_back(p.x(), p.y(), g.floor_m);
        posts.points.emplace_back(p.x(), p.y(), top);
      }
      e.lines = {floor, ceiling, posts};
      out.push_back(std::move(e));
    }
    for (const auto& v : air.vertiports) {
      foxglove::Entity e{"vertiport/" + v.name};
      const Eigen::Vector3d along = compass(v.heading_deg);
      e.cubes.push_back({{v.center_W + Eigen::Vector3d(0, 0, 0.025), yaw(std::atan2(along.y(), along.x()))},
                         {v.size_m.x(), v.size_m.y(), 0.05},
                         kPad});
      out.push_back(std::move(e));
    }
    // The vehicle, riding on base_link: its arms' span, flat.
    foxglove::Entity vehicle{"vehicle", "base_link", true};
    const double span = 2.0 * header.scenario.vehicle.arm_radius_m;
    vehicle.cubes.push_back({{}, {span, span, 0.08}, kVehicle});
    out.push_back(std::move(vehicle));
    return out;
  }

  std::vector<foxglove::Entity> movingScene(double t_s) const {
    std::vector<foxglove::Entity> out;
    const std::size_t n_obstacles = world.nObstacles();
    for (std::size_t k = 0; k < world.objects.size(); ++k) {
      const auto& o = world.objects[k];
      if (!o.moving()) continue;
      const bool traffic = world.isTraffic(k);
      foxglove::Entity e{(traffic ? "traffic/" + std::to_string(k - world.traffic.first)
                                  : (k < n_obstacles ? "obstacle/" : "building/") + std::to_string(o.id))};
      objectShape(world, k, poseAt(world, k, t_s).p_W, traffic ? kTraffic : kObstacle, e);
      out.push_back(std::move(e));
    }
    return out;
  }
};

SessionMcap::SessionMcap(mcap::Writer::Sink sink, const recordings::Session& header,
                         const McapOptions& options, bool with_clouds)
    : s_(std::make_unique<State>(std::move(sink), header, options)) {
  auto& w = s_->w;
  const auto fox = [&](const char* name) {
    return w.addSchema(std::string("foxglove.") + name, "jsonschema", foxglove::schema(name));
  };
  const auto tf = fox("FrameTransform"), pose = fox("PoseInFrame"), scene = fox("SceneUpdate"),
             log = fox("Log");
  const auto command = w.addSchema("pavtrainer.Command", "jsonschema", commandSchema());
  FrameSchema frame_schema;
  recordings::visitFields(recordings::Frame{}, frame_schema);
  const auto frame = w.addSchema("pavtrainer.Frame", "jsonschema", frame_schema.schema());
  const auto event = w.addSchema("pavtrainer.Event", "jsonschema", eventSchema());
  s_->tf = w.addChannel(tf, "/tf", "json");
  s_->pose = w.addChannel(pose, "/pose", "json");
  s_->scene = w.addChannel(scene, "/scene", "json");
  for (const auto& o : s_->world.objects) s_->any_moving = s_->any_moving || o.moving();
  if (s_->any_moving) s_->moving = w.addChannel(scene, "/scene/moving", "json");
  s_->force = w.addChannel(scene, "/assist/force", "json");
  s_->pilot = w.addChannel(command, "/command/pilot", "json");
  s_->assist = w.addChannel(command, "/command/assist", "json");
  s_->total = w.addChannel(command, "/command/total", "json");
  s_->frame = w.addChannel(frame, "/frame", "json");
  s_->has_haptics = header.haptics != "none";
  if (s_->has_haptics) {
    s_->haptics = w.addChannel(w.addSchema("pavtrainer.HapticCue", "jsonschema", hapticSchema()),
                               "/haptics/cue", "json");
  }
  s_->events = w.addChannel(event, "/events", "json");
  s_->log = w.addChannel(log, "/log", "json");
  s_->has_cloud = with_clouds;
  if (with_clouds) s_->cloud = w.addChannel(fox("PointCloud"), "/cloud", "json");
}

SessionMcap::~SessionMcap() = default;

void SessionMcap::frame(const recordings::Frame& f) {
  auto& s = *s_;
  const std::uint64_t ns = s.ns(f.tick);
  if (!s.started) {
    s.w.addMessage(s.scene, ns, ns, foxglove::sceneUpdate(ns, s.staticScene()));
    s.started = true;
  }
  const foxglove::Pose body{f.p_WB, attitude(f.rpy_rad)};
  s.w.addMessage(s.tf, ns, ns, foxglove::frameTransform(ns, "world", "base_link", body));
  s.w.addMessage(s.pose, ns, ns, foxglove::poseInFrame(ns, "world", body));
  if (s.any_moving) s.w.addMessage(s.moving, ns, ns, foxglove::sceneUpdate(ns, s.movingScene(f.t_s)));

  // The capped force as an arrow from the vehicle, 0.25 m per unit (F_max 10: 2.5 m).
  foxglove::Entity force{"assist_force", "base_link", true};
  const double magnitude = f.F_capped_B.norm();
  force.metadata = {{"f_rep", number(f.F_rep_B.norm())}, {"f_capped", number(magnitude)}};
  if (magnitude > 1e-9) {
    const double length = 0.25 * magnitude, head = std::min(0.3, 0.3 * length);
    foxglove::Arrow a;
    a.pose.q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), f.F_capped_B);
    a.shaft_length = length - head;
    a.head_length = head;
    a.color = kForce;
    force.arrows.push_back(a);
  }
  s.w.addMessage(s.force, ns, ns, foxglove::sceneUpdate(ns, {force}));
  s.w.addMessage(s.pilot, ns, ns, commandMessage(ns, f.pilot));
  s.w.addMessage(s.assist, ns, ns, commandMessage(ns, f.avoidance));
  s.w.addMessage(s.total, ns, ns, commandMessage(ns, f.total));

  JsonText w;
  w.beginObject().key("timestamp");
  foxglove::time(w, ns);
  FrameMessage fm(w);
  recordings::visitFields(f, fm);
  s.w.addMessage(s.frame, ns, ns, w.endObject().take());

  if (s.has_haptics) {
    w.beginObject().key("timestamp");
    foxglove::time(w, ns);
    for (const auto& e : f.extra) {
      if (std::string_view(e.name).substr(0, kHapticsPrefix.size()) != kHapticsPrefix) continue;
      w.key(std::string_view(e.name).substr(kHapticsPrefix.size()));
      if (e.value) {
        w.number(*e.value);
      } else {
        w.null();
      }
    }
    s.w.addMessage(s.haptics, ns, ns, w.endObject().take());
  }
}

void SessionMcap::event(const recordings::Event& e) {
  auto& s = *s_;
  const std::uint64_t ns = s.ns(e.tick);
  JsonText w;
  w.beginObject().key("timestamp");
  foxglove::time(w, ns);
  w.key("tick").integer(e.tick).key("t").number(e.t_s).key("type").string(e.type).key("detail").string(
      e.detail);
  w.key("impact");
  if (e.impact) {
    w.beginObject().key("obstacle_id");
    if (e.impact->obstacle_id) {
      w.integer(*e.impact->obstacle_id);
    } else {
      w.null();
    }
    w.key("speed").number(e.impact->speed_mps).key("position");
    foxglove::vector3(w, e.impact->p_W);
    w.key("normal");
    foxglove::vector3(w, e.impact->n_W);
    w.endObject();
  } else {
    w.null();
  }
  s.w.addMessage(s.events, ns, ns, w.endObject().take());
  static const std::vector<std::string_view> kWarnings = {
      recordings::events::kCollision,  recordings::events::kGroundContact, recordings::events::kFault,
      recordings::events::kGeofence,   recordings::events::kLosStart,      recordings::events::kHardLanding,
      recordings::events::kGateMissed, recordings::events::kSensorStale,   recordings::events::kWrongWay};
  const bool warning = std::find(kWarnings.begin(), kWarnings.end(), e.type) != kWarnings.end();
  s.w.addMessage(
      s.log, ns, ns,
      foxglove::log(ns, warning ? 3 : 2, e.detail.empty() ? e.type : e.type + ": " + e.detail, e.type));
}

void SessionMcap::cloud(std::int64_t tick, const std::vector<Eigen::Vector3d>& points_B) {
  if (!s_->has_cloud) throw std::logic_error("SessionMcap::cloud without with_clouds");
  const std::uint64_t ns = s_->ns(tick);
  s_->w.addMessage(s_->cloud, ns, ns, foxglove::pointCloud(ns, "base_link", points_B));
}

void SessionMcap::finish() {
  auto& s = *s_;
  const auto& h = s.header;
  std::string overrides;
  for (const auto& o : h.overrides) overrides += (overrides.empty() ? "" : " ") + o;
  const auto& sc = h.scenario;
  s.w.addMetadata("session",
                  {{"format", recordings::kSessionFormat},
                   {"software_version", h.software_version},
                   {"software_commit", h.software_commit},
                   {"created_utc", h.created_utc},
                   {"scenario", sc.name},
                   {"scenario_path", h.scenario_path},
                   {"seed", std::to_string(sc.seed)},
                   {"physics_hz", std::to_string(sc.physics_hz)},
                   {"control_hz", std::to_string(sc.control_hz)},
                   {"assist", sc.assist ? "on" : "off"},
                   {"assist_mode", sc.assist_mode == avoidance::AssistMode::kPaper ? "paper" : "improved"},
                   {"what_if", h.what_if},
                   {"overrides", overrides},
                   {"replay_of", h.replay_of},
                   {"pilot", h.pilot},
                   {"sensor", h.sensor},
                   {"haptics", h.haptics},
                   {"participant", h.participant},
                   {"condition", h.condition}});
  s.w.addAttachment("scenario.json", "application/json", 0, 0, recordings::scenarioJson(sc));
  s.w.close();
}

std::uint64_t SessionMcap::messages() const {
  return s_->w.messageCount();
}
std::uint32_t SessionMcap::chunks() const {
  return s_->w.chunkCount();
}
std::uint64_t SessionMcap::bytes() const {
  return s_->w.size();
}

namespace {

// Pass one: the header and the events (few); the frames are read and dropped.
class EventsPass : public recordings::SessionVisitor {
 public:
  void header(const recordings::Session& h) override { session = h; }
  void frame(const recordings::Frame&) override { ++frames; }
  void event(const recordings::Event& e) override { session.events.push_back(e); }
  recordings::Session session;
  std::size_t frames = 0;
};

// Pass two: frames into the MCAP, each event after the frame of its tick.
class FramesPass : public recordings::SessionVisitor {
 public:
  FramesPass(SessionMcap& out, const std::vector<recordings::Event>& events) : out_(out), events_(events) {}
  void header(const recordings::Session&) override {}
  void frame(const recordings::Frame& f) override {
    out_.frame(f);
    ++frames;
    while (next_ < events_.size() && events_[next_].tick <= f.tick) out_.event(events_[next_++]);
  }
  void event(const recordings::Event&) override {}
  void rest() {
    while (next_ < events_.size()) out_.event(events_[next_++]);
  }
  std::size_t frames = 0;

 private:
  SessionMcap& out_;
  const std::vector<recordings::Event>& events_;
  std::size_t next_ = 0;
};

}  // namespace

McapExportResult exportMcap(const std::string& session_path, const std::string& mcap_path,
                            const McapOptions& options) {
  EventsPass first;
  recordings::readSession(session_path, first);
  auto events = first.session.events;
  std::stable_sort(events.begin(), events.end(),
                   [](const auto& a, const auto& b) { return a.tick < b.tick; });
  first.session.events.clear();
  recordings::AtomicFileWriter file(mcap_path);
  SessionMcap out([&file](std::string_view bytes) { file.write(bytes); }, first.session, options);
  FramesPass second(out, events);
  recordings::readSession(session_path, second);
  second.rest();
  if (second.frames != first.frames) {
    throw std::runtime_error(session_path + ": changed while it was exported (" +
                             std::to_string(first.frames) + " frames, then " + std::to_string(second.frames) +
                             ")");
  }
  out.finish();
  file.commit();
  return {second.frames, events.size(), out.messages(), out.bytes(), out.chunks()};
}

McapRecorder::McapRecorder(const std::string& path, const recordings::Session& header,
                           const McapOptions& options)
    : file_(std::make_unique<recordings::AtomicFileWriter>(path)) {
  auto* file = file_.get();
  mcap_ = std::make_unique<SessionMcap>([file](std::string_view bytes) { file->write(bytes); }, header,
                                        options, true);
}

McapRecorder::~McapRecorder() = default;

void McapRecorder::afterControl(const TickContext& ctx, const TickData& data, recordings::Frame&,
                                EventSink&) {
  const auto& r = data.reading;
  // A fresh capture: the first, or one no older than the last (its age restarts; 0 every tick at rate 0).
  const bool fresh = r.valid && (!seen_reading_ || !(r.age_s > last_age_s_ + 1e-12));
  seen_reading_ = seen_reading_ || r.valid;
  last_age_s_ = r.age_s;
  if (!fresh) return;
  cloud_.clear();
  for (const auto& p : r.points_B) cloud_.push_back(p.cast<double>());
  cloud_tick_ = ctx.tick;
}

void McapRecorder::onFrame(const recordings::Frame& f) {
  mcap_->frame(f);
  if (cloud_tick_ == f.tick) {
    mcap_->cloud(f.tick, cloud_);
    ++clouds_;
  }
  std::size_t k = 0;
  for (; k < pending_.size() && pending_[k].tick <= f.tick; ++k) mcap_->event(pending_[k]);
  pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(k));
}

void McapRecorder::onEvent(const recordings::Event& e) {
  pending_.push_back(e);
}

void McapRecorder::finish() {
  for (const auto& e : pending_) mcap_->event(e);
  pending_.clear();
  mcap_->finish();
  file_->commit();
}

std::uint64_t McapRecorder::bytes() const {
  return mcap_->bytes();
}

}  // namespace pav::trainer
