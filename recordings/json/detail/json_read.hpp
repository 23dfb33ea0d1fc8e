// Internal to recordings: strict reading of JSON objects. Every key must be
// known, every number finite, and every error names file, field and value.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "recordings/json/json_flat.hpp"
#include "recordings/scenario/config_error.hpp"

namespace pav::recordings::detail {

/// Nesting beyond this is refused while parsing (a 10^5-deep value overflowed the stack when dumped).
inline constexpr int kMaxJsonDepth = 64;
/// A scenario, pilot script, field case or stick configuration beyond this size is refused before parsing.
inline constexpr std::uintmax_t kMaxConfigBytes = 256u << 20;

/// Checks nesting and duplicate keys while parsing (nlohmann itself lets the last duplicate win and recurses
/// without bound when a value is dumped or destroyed). One set of keys per open container. A parser callback
/// (operator()) for DOM parses; open/close/key for a SAX reader (session_io's streaming reader), so both
/// follow the same rules.
class ParseGuard {
 public:
  ParseGuard(std::string file, std::string where) : file_(std::move(file)), where_(std::move(where)) {}
  template <class Json>
  bool operator()(int, nlohmann::json::parse_event_t event, Json& parsed) {
    using E = nlohmann::json::parse_event_t;
    switch (event) {
      case E::object_start:
      case E::array_start:
        open(event == E::array_start);
        break;
      case E::object_end:
      case E::array_end:
        close();
        break;
      case E::key:
        key(parsed.template get_ref<const std::string&>());
        break;
      case E::value:
        break;
    }
    return true;
  }
  void open(bool array) {
    if (depth_ >= kMaxJsonDepth) {
      throw ConfigError(file_, where_, "(nesting deeper than " + std::to_string(kMaxJsonDepth) + ")",
                        "JSON nested too deep (at most " + std::to_string(kMaxJsonDepth) + " levels)");
    }
    if (levels_.size() <= static_cast<std::size_t>(depth_)) {
      levels_.emplace_back();
      names_.emplace_back();
    }
    levels_[static_cast<std::size_t>(depth_)].clear();
    names_[static_cast<std::size_t>(depth_)] = array ? "[]" : "";
    ++depth_;
  }
  void close() { --depth_; }
  void key(const std::string& key) {
    auto& keys = levels_[static_cast<std::size_t>(depth_ - 1)];
    if (!keys.insert(key).second) {
      std::string field;  // the keys down to this one: "params.mu", "frames[].t"
      for (int d = 0; d < depth_ - 1; ++d) {
        const auto& n = names_[static_cast<std::size_t>(d)];
        field += n == "[]" || field.empty() ? n : "." + n;
      }
      field += field.empty() ? key : "." + key;
      throw ConfigError(file_, where_.empty() ? field : where_ + ": " + field, "(given twice)",
                        "duplicate key (JSON keys must be unique; nothing is silently overridden)");
    }
    names_[static_cast<std::size_t>(depth_ - 1)] = key;
  }
  int depth() const { return depth_; }

 private:
  std::string file_, where_;
  int depth_ = 0;
  std::vector<std::set<std::string>> levels_;
  std::vector<std::string> names_;  // per open container: its key in the parent ("[]" for an array)
};

/// A path that exists but is a folder or a special file is a ConfigError naming it (a missing one is left to
/// the open that follows).
void requireRegularFileIfExists(const std::string& path);
/// Parses a whole file; a missing file, a folder or special file, malformed JSON, nesting deeper than
/// kMaxJsonDepth, a duplicate key or a file above kMaxConfigBytes is a ConfigError.
nlohmann::json parseFile(const std::string& path);
/// The same, keeping the order of object keys (a session: the order of a frame's extra fields); no size limit
/// (a session grows with its length).
nlohmann::ordered_json parseFileOrdered(const std::string& path);
/// One line of a journal: syntax errors are nlohmann's exceptions (a torn last line), nesting and duplicate
/// keys a ConfigError naming file and where.
nlohmann::ordered_json parseLineOrdered(const std::string& text, const std::string& file,
                                        const std::string& where);

/// A value for a message: short (at most ~80 characters; a big array or object by its size), never the whole.
std::string excerpt(const nlohmann::json& value);
std::string excerpt(const nlohmann::ordered_json& value);

class ObjectReader {
 public:
  ObjectReader(const nlohmann::json& j, std::string file, std::string path);

  bool has(const char* key) const { return j_.contains(key); }
  /// Reads key into out if present. Rules: "" (any finite), ">0", ">=0".
  void number(const char* key, double& out, const char* rule = "");
  void integer(const char* key, int& out, int min_value, int max_value);
  void unsignedInteger(const char* key, std::uint64_t& out);
  void boolean(const char* key, bool& out);
  void string(const char* key, std::string& out);
  void vec3(const char* key, Eigen::Vector3d& out, const char* rule = "");
  /// The object under key (the key must be present).
  ObjectReader child(const char* key);
  const nlohmann::json& at(const char* key);
  /// Throws for the first key nobody read.
  void finish() const;
  [[noreturn]] void fail(const std::string& key, const nlohmann::json& value, const std::string& rule) const;
  std::string fieldName(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& file() const { return file_; }

 private:
  const nlohmann::json& j_;
  std::string file_, path_;
  std::set<std::string> used_;
};

/// Runs a module's validate(): its std::invalid_argument ("field = value: rule") becomes a ConfigError naming
/// the file, with prefix (e.g. "sensor.") before the field.
template <class F>
void validated(const std::string& file, const std::string& prefix, F&& check) {
  try {
    check();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(file, "", "", prefix + e.what());
  }
}

/// Checks a number against a rule of ObjectReader::number; false if it fails.
bool numberOk(double v, const std::string& rule);

/// The leaves of a parsed value (json_flat.hpp's flattenJson).
std::vector<FlatLeaf> flattenJsonValue(const nlohmann::ordered_json& value);

}  // namespace pav::recordings::detail
