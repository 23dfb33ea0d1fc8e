// Compressed sessions (recordings/session/compressed_file.hpp): a session written as NAME.json.zst reads back
// as the NAME.json of the same session; the files are told apart by their first bytes. Oracles: the plain
// file's bytes and frames, and the zstd command-line tool (an independent decoder), which must give back
// exactly the plain bytes; truncated and corrupt files are errors naming the file.
#include "recordings/session/compressed_file.hpp"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "recordings/analysis/analysis.hpp"
#include "recordings/analysis/session_read.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/session/session.hpp"
#include "recordings/session/session_files.hpp"
#include "recordings/session/session_io.hpp"
#include "recordings/session/unfinished_writer.hpp"
#include "support/config_error_of.hpp"

namespace fs = std::filesystem;
using pav::recordings::ConfigError;
using pav::recordings::Session;

namespace {

using pav::test::kSessionFixtures;
using pav::test::sessionFixture;
using pav::test::slurp;
using pav::test::spit;

fs::path dir() {
  return pav::test::scratchFolder("pav_compressed_file_");
}

// The fixture written both ways: NAME.json and NAME.json.zst beside each other.
std::pair<fs::path, fs::path> bothWays(const char* name) {
  const auto s = pav::recordings::readSession(sessionFixture(name).string());
  const auto plain = dir() / name, packed = dir() / (std::string(name) + ".zst");
  fs::remove(plain);
  fs::remove(packed);
  pav::recordings::writeSession(s, plain.string());
  pav::recordings::writeSession(s, packed.string());
  return {plain, packed};
}

std::string readError(const fs::path& p) {
  return pav::test::configErrorOf([&] { return pav::recordings::readSession(p.string()); });
}

}  // namespace

TEST_CASE("a .json.zst session reads back as its .json: the same frames, events and summary", "[unit]") {
  for (const char* name : kSessionFixtures) {
    INFO(name);
    const auto [plain, packed] = bothWays(name);
    CHECK(pav::recordings::isZstdFile(packed.string()));
    CHECK_FALSE(pav::recordings::isZstdFile(plain.string()));
    CHECK(fs::file_size(packed) * 3 < fs::file_size(plain));  // compressed at all (4.2x to 11x here)
    const Session a = pav::recordings::readSession(plain.string());
    const Session b = pav::recordings::readSession(packed.string());
    REQUIRE(a.frames.size() == b.frames.size());
    REQUIRE_FALSE(a.frames.empty());
    for (std::size_t i = 0; i < a.frames.size(); ++i)
      REQUIRE(pav::recordings::frameDifference(a.frames[i], b.frames[i]).empty());
    // The whole text, summary (recomputed from the frames) included.
    CHECK(pav::recordings::sessionJson(b) == pav::recordings::sessionJson(a));
    CHECK(pav::recordings::sessionJson(a) == slurp(plain));
  }
}

TEST_CASE("the zstd tool decompresses a .json.zst to exactly the bytes of the .json", "[functional]") {
  REQUIRE(std::system("zstd --version >/dev/null 2>&1") == 0);  // scripts/common.sh installs it
  for (const char* name : kSessionFixtures) {
    INFO(name);
    const auto [plain, packed] = bothWays(name);
    const auto out = dir() / (std::string(name) + ".by-zstd");
    const std::string cmd = "zstd -q -d -f -c '" + packed.string() + "' > '" + out.string() + "'";
    REQUIRE(std::system(cmd.c_str()) == 0);
    CHECK(slurp(out) == slurp(plain));
    // And the other way: what the tool compresses, the reader reads (its frames, no footer of ours).
    const auto by_tool = dir() / (std::string(name) + ".tool.zst");
    REQUIRE(std::system(("zstd -q -19 -f '" + plain.string() + "' -o '" + by_tool.string() + "'").c_str()) ==
            0);
    CHECK(pav::recordings::sessionJson(pav::recordings::readSession(by_tool.string())) == slurp(plain));
    CHECK(pav::recordings::readRecordedOutcome(by_tool.string())->outcome ==
          pav::recordings::readRecordedOutcome(plain.string())->outcome);
  }
}

TEST_CASE("compressed or not is told by the zstd magic number, not by the name", "[unit]") {
  const auto [plain, packed] = bothWays("headon-points-3.5s.json");
  const auto disguised = dir() / "packed-named-plain.json", bare = dir() / "plain-named-packed.json.zst";
  fs::copy_file(packed, disguised, fs::copy_options::overwrite_existing);
  fs::copy_file(plain, bare, fs::copy_options::overwrite_existing);
  const auto text = slurp(plain);
  CHECK(pav::recordings::sessionJson(pav::recordings::readSession(disguised.string())) == text);
  CHECK(pav::recordings::sessionJson(pav::recordings::readSession(bare.string())) == text);
  CHECK(pav::recordings::compressedName("a/b.json.zst"));
  CHECK_FALSE(pav::recordings::compressedName("a/b.json"));
  CHECK(pav::recordings::sessionFileName("cell-000001.json.zst"));
  CHECK(pav::recordings::sessionFileName("cell-000001.json"));
  CHECK_FALSE(pav::recordings::sessionFileName("cell-000001.json.journal"));
  CHECK_FALSE(pav::recordings::sessionFileName("notes.txt"));
}

TEST_CASE("the head and tail of a compressed session's text are the plain file's", "[unit]") {
  const auto [plain, packed] = bothWays("headon-careless-3.5s.json");
  const auto text = slurp(plain);
  CHECK(pav::recordings::sessionTextHead(packed.string(), 64 * 1024) == text.substr(0, 64 * 1024));
  CHECK(pav::recordings::sessionTextHead(packed.string(), 10 * text.size()) == text);
  // The tail comes from the last zstd frame alone: the summary, from "\n],\n\"summary\"" to the end.
  const std::string tail = pav::recordings::sessionTextTail(packed.string(), 256 << 10);
  const auto summary_at = text.rfind("\n],\n\"summary\": ");
  REQUIRE(summary_at != std::string::npos);
  CHECK(tail == text.substr(summary_at));
  CHECK(pav::recordings::sessionTextTail(packed.string(), 100) == text.substr(text.size() - 100));
  CHECK(pav::recordings::sessionTextTail(plain.string(), 100) == text.substr(text.size() - 100));
  const auto a = pav::recordings::readRecordedOutcome(plain.string());
  const auto b = pav::recordings::readRecordedOutcome(packed.string());
  REQUIRE(a);
  REQUIRE(b);
  CHECK(a->status == b->status);
  CHECK(a->outcome == b->outcome);
  // Without our footer (the last 16 bytes: a skippable frame), the tail is found by decompressing it all.
  const auto bytes = slurp(packed);
  const auto no_footer = dir() / "no-footer.json.zst";
  spit(no_footer, bytes.substr(0, bytes.size() - 16));
  CHECK(pav::recordings::sessionTextTail(no_footer.string(), 100) == text.substr(text.size() - 100));
  CHECK(pav::recordings::sessionJson(pav::recordings::readSession(no_footer.string())) == text);
}

TEST_CASE("a truncated or corrupt .json.zst is an error naming the file", "[unit]") {
  const auto [plain, packed] = bothWays("headon-points-3.5s.json");
  const auto bytes = slurp(packed);
  for (const std::size_t keep : {std::size_t{4}, std::size_t{20}, bytes.size() / 2, bytes.size() - 17}) {
    INFO("the first " << keep << " of " << bytes.size() << " bytes");
    const auto cut = dir() / "cut.json.zst";
    spit(cut, bytes.substr(0, keep));
    const std::string e = readError(cut);
    CHECK_THAT(e, Catch::StartsWith(cut.string() + ": ") && Catch::Contains("truncated zstd stream"));
  }
  // A flipped bit in the middle: the frame's checksum (or its structure) refuses it.
  std::string flipped = bytes;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x10);
  const auto bad = dir() / "flipped.json.zst";
  spit(bad, flipped);
  const std::string e = readError(bad);
  CHECK_THAT(e, Catch::StartsWith(bad.string() + ": ") &&
                    (Catch::Contains("corrupt zstd stream") || Catch::Contains("malformed JSON")));
}

TEST_CASE("a compressed writer destroyed before commit leaves nothing, an earlier file untouched", "[unit]") {
  pav::test::checkUnfinishedWriterLeavesEarlier(dir() / "unfinished.json.zst");
}
