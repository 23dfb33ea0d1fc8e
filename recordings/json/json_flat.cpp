#include "recordings/json/json_flat.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "recordings/json/detail/json_read.hpp"

namespace pav::recordings {
namespace {

using ojson = nlohmann::ordered_json;

void flatten(const ojson& v, const std::string& path, std::vector<FlatLeaf>& out) {
  if (v.is_object()) {
    if (v.empty()) out.push_back({path, "{}", false});
    for (const auto& [k, child] : v.items()) flatten(child, path.empty() ? k : path + "." + k, out);
  } else if (v.is_array()) {
    if (v.empty()) out.push_back({path, "[]", false});
    for (std::size_t i = 0; i < v.size(); ++i) flatten(v[i], path + "[" + std::to_string(i) + "]", out);
  } else if (v.is_string()) {
    out.push_back({path, v.get<std::string>(), true});
  } else {
    out.push_back({path, v.dump(), false});
  }
}

}  // namespace

std::vector<FlatLeaf> detail::flattenJsonValue(const nlohmann::ordered_json& value) {
  std::vector<FlatLeaf> out;
  flatten(value, "", out);
  return out;
}

std::vector<FlatLeaf> flattenJson(std::string_view text, const std::string& source) {
  try {
    return detail::flattenJsonValue(detail::parseLineOrdered(std::string(text), source, ""));
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(source, "", "", std::string("malformed JSON: ") + e.what());
  }
}

std::vector<FlatLeaf> flattenJsonFile(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw ConfigError(path, "", "", "cannot be read: " + ec.message());
  if (size > detail::kMaxConfigBytes) {
    throw ConfigError(path, "", std::to_string(size) + " bytes", "too large (at most 256 MB)");
  }
  return detail::flattenJsonValue(detail::parseFileOrdered(path));
}

}  // namespace pav::recordings
