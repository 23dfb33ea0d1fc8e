// Internal to recordings: strict reading of JSON objects. Every key must be
// known, every number finite, and every error names file, field and value.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>

#include "recordings/config_error.hpp"

namespace pav::recordings::detail {

/// Nesting beyond this is refused while parsing (a 10^5-deep value overflowed the stack when dumped).
inline constexpr int kMaxJsonDepth = 64;
/// A scenario, pilot script, field case or stick configuration beyond this size is refused before parsing.
inline constexpr std::uintmax_t kMaxConfigBytes = 256u << 20;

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

}  // namespace pav::recordings::detail
