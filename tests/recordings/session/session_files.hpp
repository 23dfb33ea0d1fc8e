// The committed session fixtures and whole-file reads and writes, shared by the session tests.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace pav::test {

/// PREFIX + the process id in the temporary folder, made if absent.
inline std::filesystem::path scratchFolder(const std::string& prefix) {
  const auto d = std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void spit(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

inline constexpr const char* kSessionFixtures[] = {"headon-points-3.5s.json", "headon-careless-3.5s.json",
                                                   "experiment-forward-backward-4s.json",
                                                   "pedestrian-stereo-1.5s.json"};

inline std::filesystem::path sessionFixture(const char* name) {
  return std::filesystem::path(PAV_SOURCE_DIR) / "tests/fixtures/sessions" / name;
}

}  // namespace pav::test
