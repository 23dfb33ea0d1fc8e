#include "recordings/json/detail/json_read.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

namespace pav::recordings::detail {

namespace {

// nlohmann's messages quote what it last read: for a 100 MB run of spaces that is the whole file.
std::string shortened(const std::string& text, std::size_t max_chars = 200) {
  if (text.size() <= max_chars) return text;
  return text.substr(0, max_chars) + "... (" + std::to_string(text.size()) + " characters)";
}

template <class Json>
Json parse(const std::string& path, std::uintmax_t max_bytes) {
  requireRegularFileIfExists(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", "", "cannot open the file");
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > max_bytes) {
    throw ConfigError(path, "", "",
                      "is " + std::to_string(size) + " bytes, more than the " + std::to_string(max_bytes) +
                          " a file of this kind may have");
  }
  try {
    return Json::parse(in, ParseGuard(path, ""));
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte points at the offending character; the message says what was expected.
    throw ConfigError(path, "", "",
                      "malformed JSON at byte " + std::to_string(e.byte) + ": " + shortened(e.what()));
  } catch (const nlohmann::json::exception& e) {
    // e.g. a number overflowing a double
    throw ConfigError(path, "", "", std::string("unreadable JSON: ") + shortened(e.what()));
  }
}

}  // namespace

void requireRegularFileIfExists(const std::string& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)) {
    throw ConfigError(
        path, "", "",
        std::filesystem::is_directory(st) ? "is a folder, not a JSON file" : "is not a regular file");
  }
}

nlohmann::json parseFile(const std::string& path) {
  return parse<nlohmann::json>(path, kMaxConfigBytes);
}

nlohmann::ordered_json parseFileOrdered(const std::string& path) {
  return parse<nlohmann::ordered_json>(path, std::numeric_limits<std::uintmax_t>::max());
}

nlohmann::ordered_json parseLineOrdered(const std::string& text, const std::string& file,
                                        const std::string& where) {
  return nlohmann::ordered_json::parse(text, ParseGuard(file, where));
}

std::string excerpt(const nlohmann::json& value) {
  if ((value.is_array() || value.is_object()) && value.size() > 16) {
    return std::string(value.is_array() ? "[an array of " : "{an object of ") + std::to_string(value.size()) +
           (value.is_array() ? " values]" : " keys}");
  }
  return shortened(value.dump(), 80);
}

std::string excerpt(const nlohmann::ordered_json& value) {
  if ((value.is_array() || value.is_object()) && value.size() > 16) {
    return std::string(value.is_array() ? "[an array of " : "{an object of ") + std::to_string(value.size()) +
           (value.is_array() ? " values]" : " keys}");
  }
  return shortened(value.dump(), 80);
}

bool numberOk(double v, const std::string& rule) {
  if (!std::isfinite(v)) return false;
  if (rule == ">0") return v > 0.0;
  if (rule == ">=0") return v >= 0.0;
  return true;
}

ObjectReader::ObjectReader(const nlohmann::json& j, std::string file, std::string path)
    : j_(j), file_(std::move(file)), path_(std::move(path)) {
  if (!j_.is_object()) {
    throw ConfigError(file_, path_.empty() ? "(top level)" : path_, excerpt(j_), "must be a JSON object");
  }
}

void ObjectReader::fail(const std::string& key, const nlohmann::json& value, const std::string& rule) const {
  throw ConfigError(file_, fieldName(key), excerpt(value), rule);
}

const nlohmann::json& ObjectReader::at(const char* key) {
  if (!j_.contains(key)) throw ConfigError(file_, fieldName(key), "(missing)", "is required");
  used_.insert(key);
  return j_.at(key);
}

static std::string describe(const char* rule) {
  const std::string r = rule;
  if (r == ">0") return "must be a finite number > 0";
  if (r == ">=0") return "must be a finite number >= 0";
  return "must be a finite number";
}

void ObjectReader::number(const char* key, double& out, const char* rule) {
  if (!has(key)) return;
  const auto& v = at(key);
  if (!v.is_number() || !numberOk(v.get<double>(), rule)) fail(key, v, describe(rule));
  out = v.get<double>();
}

void ObjectReader::integer(const char* key, int& out, int min_value, int max_value) {
  if (!has(key)) return;
  const auto& v = at(key);
  if (!v.is_number_integer() || v.get<long long>() < min_value || v.get<long long>() > max_value) {
    fail(key, v,
         "must be an integer in [" + std::to_string(min_value) + ", " + std::to_string(max_value) + "]");
  }
  out = v.get<int>();
}

void ObjectReader::unsignedInteger(const char* key, std::uint64_t& out) {
  if (!has(key)) return;
  const auto& v = at(key);
  if (!v.is_number_unsigned()) fail(key, v, "must be an integer >= 0");
  out = v.get<std::uint64_t>();
}

void ObjectReader::boolean(const char* key, bool& out) {
  if (!has(key)) return;
  const auto& v = at(key);
  if (!v.is_boolean()) fail(key, v, "must be true or false");
  out = v.get<bool>();
}

void ObjectReader::string(const char* key, std::string& out) {
  if (!has(key)) return;
  const auto& v = at(key);
  if (!v.is_string()) fail(key, v, "must be a string");
  out = v.get<std::string>();
}

void ObjectReader::vec3(const char* key, Eigen::Vector3d& out, const char* rule) {
  if (!has(key)) return;
  const auto& v = at(key);
  if (!v.is_array() || v.size() != 3) fail(key, v, "must be an array of 3 numbers");
  for (int i = 0; i < 3; ++i) {
    if (!v[i].is_number() || !numberOk(v[i].get<double>(), rule)) {
      throw ConfigError(file_, fieldName(key) + "[" + std::to_string(i) + "]", excerpt(v[i]), describe(rule));
    }
    out[i] = v[i].get<double>();
  }
}

ObjectReader ObjectReader::child(const char* key) {
  return ObjectReader(at(key), file_, fieldName(key));
}

void ObjectReader::finish() const {
  for (const auto& [key, value] : j_.items()) {
    if (!used_.count(key)) throw ConfigError(file_, fieldName(key), excerpt(value), "unknown key");
  }
}

}  // namespace pav::recordings::detail
