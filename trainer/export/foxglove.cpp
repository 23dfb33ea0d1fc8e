#include "trainer/export/foxglove.hpp"

#include <cstring>
#include <stdexcept>

namespace pav::trainer::foxglove {
namespace {

// The schemas' shared pieces, as the Foxglove jsonschema files spell them (titles, types, required keys).
std::string number() {
  return R"({"type":"number"})";
}
std::string integer() {
  return R"({"type":"integer","minimum":0})";
}
std::string str() {
  return R"({"type":"string"})";
}
std::string boolean() {
  return R"({"type":"boolean"})";
}

std::string object(const std::string& title, const std::vector<std::pair<std::string, std::string>>& props,
                   const std::string& description = "") {
  std::string s = "{";
  if (!title.empty()) s += "\"title\":" + mcap::jsonQuote(title) + ",";
  if (!description.empty()) s += "\"description\":" + mcap::jsonQuote(description) + ",";
  s += R"("type":"object","properties":{)";
  std::string required;
  for (std::size_t i = 0; i < props.size(); ++i) {
    if (i) {
      s += ',';
      required += ',';
    }
    s += mcap::jsonQuote(props[i].first) + ":" + props[i].second;
    required += mcap::jsonQuote(props[i].first);
  }
  return s + "},\"required\":[" + required + "]}";
}

std::string array(const std::string& items) {
  return R"({"type":"array","items":)" + items + "}";
}

std::string enumeration(const std::string& title, int first, int last) {
  std::string s = "{\"title\":" + mcap::jsonQuote(title) + ",\"oneOf\":[";
  for (int v = first; v <= last; ++v)
    s += (v > first ? "," : "") + std::string("{\"const\":") + std::to_string(v) + "}";
  return s + "]}";
}

std::string timeSchema() {
  return R"({"type":"object","title":"time","properties":{"sec":{"type":"integer","minimum":0},)"
         R"("nsec":{"type":"integer","minimum":0,"maximum":999999999}},"required":["sec","nsec"]})";
}
std::string durationSchema() {
  return R"({"type":"object","title":"duration","properties":{"sec":{"type":"integer"},)"
         R"("nsec":{"type":"integer","minimum":0,"maximum":999999999}},"required":["sec","nsec"]})";
}
std::string vector3Schema() {
  return object("foxglove.Vector3", {{"x", number()}, {"y", number()}, {"z", number()}});
}
std::string point3Schema() {
  return object("foxglove.Point3", {{"x", number()}, {"y", number()}, {"z", number()}});
}
std::string quaternionSchema() {
  return object("foxglove.Quaternion", {{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}});
}
std::string poseSchema() {
  return object("foxglove.Pose", {{"position", vector3Schema()}, {"orientation", quaternionSchema()}});
}
std::string colorSchema() {
  return object("foxglove.Color", {{"r", number()}, {"g", number()}, {"b", number()}, {"a", number()}});
}

std::string sceneUpdateSchema() {
  const std::string pose = poseSchema(), color = colorSchema(), p3 = point3Schema(), v3 = vector3Schema();
  const std::string arrow = object("foxglove.ArrowPrimitive", {{"pose", pose},
                                                               {"shaft_length", number()},
                                                               {"shaft_diameter", number()},
                                                               {"head_length", number()},
                                                               {"head_diameter", number()},
                                                               {"color", color}});
  const std::string cube = object("foxglove.CubePrimitive", {{"pose", pose}, {"size", v3}, {"color", color}});
  const std::string sphere =
      object("foxglove.SpherePrimitive", {{"pose", pose}, {"size", v3}, {"color", color}});
  const std::string cylinder = object(
      "foxglove.CylinderPrimitive",
      {{"pose", pose}, {"size", v3}, {"bottom_scale", number()}, {"top_scale", number()}, {"color", color}});
  const std::string line = object("foxglove.LinePrimitive", {{"type", enumeration("foxglove.LineType", 0, 2)},
                                                             {"pose", pose},
                                                             {"thickness", number()},
                                                             {"scale_invariant", boolean()},
                                                             {"points", array(p3)},
                                                             {"color", color},
                                                             {"colors", array(color)},
                                                             {"indices", array(integer())}});
  const std::string triangles = object("foxglove.TriangleListPrimitive", {{"pose", pose},
                                                                          {"points", array(p3)},
                                                                          {"color", color},
                                                                          {"colors", array(color)},
                                                                          {"indices", array(integer())}});
  const std::string text = object("foxglove.TextPrimitive", {{"pose", pose},
                                                             {"billboard", boolean()},
                                                             {"font_size", number()},
                                                             {"scale_invariant", boolean()},
                                                             {"color", color},
                                                             {"text", str()}});
  const std::string model =
      object("foxglove.ModelPrimitive", {{"pose", pose},
                                         {"scale", v3},
                                         {"color", color},
                                         {"override_color", boolean()},
                                         {"url", str()},
                                         {"media_type", str()},
                                         {"data", R"({"type":"string","contentEncoding":"base64"})"}});
  const std::string kv = object("foxglove.KeyValuePair", {{"key", str()}, {"value", str()}});
  const std::string entity = object("foxglove.SceneEntity", {{"timestamp", timeSchema()},
                                                             {"frame_id", str()},
                                                             {"id", str()},
                                                             {"lifetime", durationSchema()},
                                                             {"frame_locked", boolean()},
                                                             {"metadata", array(kv)},
                                                             {"arrows", array(arrow)},
                                                             {"cubes", array(cube)},
                                                             {"spheres", array(sphere)},
                                                             {"cylinders", array(cylinder)},
                                                             {"lines", array(line)},
                                                             {"triangles", array(triangles)},
                                                             {"texts", array(text)},
                                                             {"models", array(model)}});
  const std::string deletion =
      object("foxglove.SceneEntityDeletion", {{"timestamp", timeSchema()},
                                              {"type", enumeration("foxglove.SceneEntityDeletionType", 0, 1)},
                                              {"id", str()}});
  return object("foxglove.SceneUpdate", {{"deletions", array(deletion)}, {"entities", array(entity)}},
                "An update to the entities displayed in a 3D scene");
}

void color(mcap::JsonText& w, const Rgba& c) {
  w.beginObject().key("r").number(c[0]).key("g").number(c[1]).key("b").number(c[2]).key("a").number(c[3]);
  w.endObject();
}

void points(mcap::JsonText& w, const std::vector<Eigen::Vector3d>& ps) {
  w.beginArray();
  for (const auto& p : ps) vector3(w, p);
  w.endArray();
}

void emptyArrays(mcap::JsonText& w, std::initializer_list<const char*> keys) {
  for (const char* k : keys) w.key(k).beginArray().endArray();
}

}  // namespace

std::string schema(const std::string& name) {
  if (name == "FrameTransform") {
    return object("foxglove.FrameTransform",
                  {{"timestamp", timeSchema()},
                   {"parent_frame_id", str()},
                   {"child_frame_id", str()},
                   {"translation", vector3Schema()},
                   {"rotation", quaternionSchema()}},
                  "A transform between two reference frames in 3D space");
  }
  if (name == "PoseInFrame") {
    return object("foxglove.PoseInFrame",
                  {{"timestamp", timeSchema()}, {"frame_id", str()}, {"pose", poseSchema()}},
                  "A timestamped pose for an object or reference frame in 3D space");
  }
  if (name == "SceneUpdate") return sceneUpdateSchema();
  if (name == "PointCloud") {
    const std::string field =
        object("foxglove.PackedElementField",
               {{"name", str()}, {"offset", integer()}, {"type", enumeration("foxglove.NumericType", 0, 8)}});
    return object("foxglove.PointCloud",
                  {{"timestamp", timeSchema()},
                   {"frame_id", str()},
                   {"pose", poseSchema()},
                   {"point_stride", integer()},
                   {"fields", array(field)},
                   {"data", R"({"type":"string","contentEncoding":"base64"})"}},
                  "A collection of N-dimensional points");
  }
  if (name == "Log") {
    return object("foxglove.Log",
                  {{"timestamp", timeSchema()},
                   {"level", enumeration("foxglove.LogLevel", 0, 5)},
                   {"message", str()},
                   {"name", str()},
                   {"file", str()},
                   {"line", integer()}},
                  "A log message");
  }
  throw std::invalid_argument("foxglove::schema: no schema " + name);
}

void time(mcap::JsonText& w, std::uint64_t ns) {
  w.beginObject();
  w.key("sec").integer(static_cast<std::int64_t>(ns / 1000000000u));
  w.key("nsec").integer(static_cast<std::int64_t>(ns % 1000000000u));
  w.endObject();
}

void vector3(mcap::JsonText& w, const Eigen::Vector3d& v) {
  w.beginObject().key("x").number(v.x()).key("y").number(v.y()).key("z").number(v.z()).endObject();
}

void quaternion(mcap::JsonText& w, const Eigen::Quaterniond& q) {
  w.beginObject().key("x").number(q.x()).key("y").number(q.y()).key("z").number(q.z()).key("w").number(q.w());
  w.endObject();
}

void pose(mcap::JsonText& w, const Pose& p) {
  w.beginObject().key("position");
  vector3(w, p.p);
  w.key("orientation");
  quaternion(w, p.q);
  w.endObject();
}

std::string frameTransform(std::uint64_t ns, const std::string& parent, const std::string& child,
                           const Pose& child_in_parent) {
  mcap::JsonText w;
  w.beginObject().key("timestamp");
  time(w, ns);
  w.key("parent_frame_id").string(parent).key("child_frame_id").string(child).key("translation");
  vector3(w, child_in_parent.p);
  w.key("rotation");
  quaternion(w, child_in_parent.q);
  return w.endObject().take();
}

std::string poseInFrame(std::uint64_t ns, const std::string& frame_id, const Pose& p) {
  mcap::JsonText w;
  w.beginObject().key("timestamp");
  time(w, ns);
  w.key("frame_id").string(frame_id).key("pose");
  pose(w, p);
  return w.endObject().take();
}

std::string sceneUpdate(std::uint64_t ns, const std::vector<Entity>& entities) {
  mcap::JsonText w;
  w.beginObject().key("deletions").beginArray().endArray().key("entities").beginArray();
  for (const auto& e : entities) {
    w.beginObject().key("timestamp");
    time(w, ns);
    w.key("frame_id").string(e.frame_id).key("id").string(e.id);
    w.key("lifetime").beginObject().key("sec").integer(0).key("nsec").integer(0).endObject();
    w.key("frame_locked").boolean(e.frame_locked).key("metadata").beginArray();
    for (const auto& [k, v] : e.metadata)
      w.beginObject().key("key").string(k).key("value").string(v).endObject();
    w.endArray().key("arrows").beginArray();
    for (const auto& a : e.arrows) {
      w.beginObject().key("pose");
      pose(w, a.pose);
      w.key("shaft_length").number(a.shaft_length).key("shaft_diameter").number(a.shaft_diameter);
      w.key("head_length").number(a.head_length).key("head_diameter").number(a.head_diameter).key("color");
      color(w, a.color);
      w.endObject();
    }
    w.endArray().key("cubes").beginArray();
    for (const auto& c : e.cubes) {
      w.beginObject().key("pose");
      pose(w, c.pose);
      w.key("size");
      vector3(w, c.size);
      w.key("color");
      color(w, c.color);
      w.endObject();
    }
    w.endArray();
    emptyArrays(w, {"spheres", "cylinders"});
    w.key("lines").beginArray();
    for (const auto& l : e.lines) {
      w.beginObject().key("type").integer(l.type).key("pose");
      pose(w, Pose{});
      w.key("thickness").number(l.thickness).key("scale_invariant").boolean(false).key("points");
      points(w, l.points);
      w.key("color");
      color(w, l.color);
      emptyArrays(w, {"colors", "indices"});
      w.endObject();
    }
    w.endArray().key("triangles").beginArray();
    for (const auto& t : e.triangles) {
      w.beginObject().key("pose");
      pose(w, Pose{});
      w.key("points");
      points(w, t.points);
      w.key("color");
      color(w, t.color);
      emptyArrays(w, {"colors", "indices"});
      w.endObject();
    }
    w.endArray();
    emptyArrays(w, {"texts", "models"});
    w.endObject();
  }
  return w.endArray().endObject().take();
}

std::string pointCloud(std::uint64_t ns, const std::string& frame_id,
                       const std::vector<Eigen::Vector3d>& ps) {
  std::string data(ps.size() * 12, '\0');
  for (std::size_t i = 0; i < ps.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const auto f = static_cast<float>(ps[i][k]);
      std::uint32_t bits = 0;
      std::memcpy(&bits, &f, 4);
      for (int b = 0; b < 4; ++b)
        data[i * 12 + static_cast<std::size_t>(k) * 4 + static_cast<std::size_t>(b)] =
            static_cast<char>((bits >> (8 * b)) & 0xFFu);  // little-endian, as the schema requires
    }
  }
  mcap::JsonText w;
  w.beginObject().key("timestamp");
  time(w, ns);
  w.key("frame_id").string(frame_id).key("pose");
  pose(w, Pose{});
  w.key("point_stride").integer(12).key("fields").beginArray();
  for (int k = 0; k < 3; ++k) {
    w.beginObject().key("name").string(std::string(1, static_cast<char>('x' + k)));
    w.key("offset").integer(4 * k).key("type").integer(7).endObject();  // 7: FLOAT32
  }
  w.endArray().key("data").string(base64(data));
  return w.endObject().take();
}

std::string log(std::uint64_t ns, int level, const std::string& message, const std::string& name) {
  mcap::JsonText w;
  w.beginObject().key("timestamp");
  time(w, ns);
  w.key("level").integer(level).key("message").string(message).key("name").string(name);
  w.key("file").string("").key("line").integer(0);
  return w.endObject().take();
}

std::string base64(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t n = (static_cast<std::uint8_t>(bytes[i]) << 16) |
                            (static_cast<std::uint8_t>(bytes[i + 1]) << 8) |
                            static_cast<std::uint8_t>(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += kAlphabet[(n >> s) & 63u];
  }
  if (i < bytes.size()) {
    std::uint32_t n = static_cast<std::uint32_t>(static_cast<std::uint8_t>(bytes[i])) << 16;
    if (i + 1 < bytes.size()) n |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(bytes[i + 1])) << 8;
    out += kAlphabet[(n >> 18) & 63u];
    out += kAlphabet[(n >> 12) & 63u];
    out += i + 1 < bytes.size() ? kAlphabet[(n >> 6) & 63u] : '=';
    out += '=';
  }
  return out;
}

}  // namespace pav::trainer::foxglove
