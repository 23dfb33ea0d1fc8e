// The committed session fixtures and whole-file reads and writes, shared by the session tests.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "recordings/session/session.hpp"
#include "recordings/session/session_io.hpp"
#include "support/config_error_of.hpp"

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

/// A session of one frame: what the tests of a session's blocks (tlx, sagat) add them to.
inline recordings::Session oneFrameSession() {
  recordings::Session s;
  s.software_version = "test";
  s.scenario.duration_s = 0.01;
  s.frames.push_back(recordings::Frame{});
  s.summary.duration_s = 0.0;
  return s;
}

/// The ConfigError of reading `text` with its first `from` replaced by `to`, written to path (a file edited
/// by hand); "(not found)" when text holds no `from`.
inline std::string readErrorOfEdit(std::string text, const std::string& from, const std::string& to,
                                   const std::filesystem::path& path) {
  const auto at = text.find(from);
  if (at == std::string::npos) return "(not found)";
  text.replace(at, from.size(), to);
  spit(path, text);
  return configErrorOf([&] { return recordings::readSessionRecords(path.string()); });
}

inline constexpr const char* kSessionFixtures[] = {"headon-points-3.5s.json", "headon-careless-3.5s.json",
                                                   "experiment-forward-backward-4s.json",
                                                   "pedestrian-stereo-1.5s.json"};

inline std::filesystem::path sessionFixture(const char* name) {
  return std::filesystem::path(PAV_SOURCE_DIR) / "tests/fixtures/sessions" / name;
}

}  // namespace pav::test
