// What a session writer destroyed before it finishes leaves, for the plain and the compressed writer's tests.
#pragma once

#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "recordings/analysis/session_read.hpp"
#include "recordings/session/session.hpp"
#include "recordings/session/session_files.hpp"

namespace pav::test {

/// Writes a fixture's frames to `out` over an earlier file and destroys the writer unfinished: the earlier
/// bytes stay, and no temporary file is left in out's folder.
inline void checkUnfinishedWriterLeavesEarlier(const std::filesystem::path& out) {
  spit(out, "earlier");
  const auto s = recordings::readSession(sessionFixture("headon-points-3.5s.json").string());
  {
    recordings::SessionWriter w(out.string(), s);
    for (const auto& f : s.frames) w.frame(f);
  }
  CHECK(slurp(out) == "earlier");
  for (const auto& e : std::filesystem::directory_iterator(out.parent_path()))
    CHECK(e.path().filename().string().find(".tmp.") == std::string::npos);
}

}  // namespace pav::test
