// The MCAP writer's records, read back byte by byte with a parser written here from the specification: the
// magic at both ends, every record's length, the chunk, attachment, data-section and summary CRCs against
// other CRC-32 implementations (haptics' table, and a bit-by-bit one here), the indexes' offsets.
#include "recordings/mcap/writer.hpp"

#include <zstd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <map>
#include <span>

#include "haptics/packet.hpp"
#include "recordings/mcap/json_text.hpp"

namespace {

using pav::mcap::Op;

// CRC-32 one bit at a time (no table): the oracle.
std::uint32_t bitwiseCrc(std::string_view bytes) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (const char ch : bytes) {
    c ^= static_cast<std::uint8_t>(ch);
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ 0xEDB88320u : c >> 1;
  }
  return ~c;
}

std::uint32_t hapticsCrc(std::string_view bytes) {
  return pav::haptics::crc32(
      std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
}

template <class T>
T get(std::string_view b, std::size_t at) {
  REQUIRE(at + sizeof(T) <= b.size());
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i)
    v |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(b[at + i])) << (8 * i);
  return static_cast<T>(v);
}

std::string getString(std::string_view b, std::size_t& at) {
  const auto n = get<std::uint32_t>(b, at);
  at += 4;
  std::string s(b.substr(at, n));
  at += n;
  return s;
}

struct Record {
  std::uint8_t op;
  std::size_t offset;  // of the opcode
  std::string_view content;
};

// Every record from `from` to `to`, each length checked to fit.
std::vector<Record> records(std::string_view b, std::size_t from, std::size_t to) {
  std::vector<Record> out;
  std::size_t at = from;
  while (at < to) {
    const auto op = static_cast<std::uint8_t>(b[at]);
    const auto len = get<std::uint64_t>(b, at + 1);
    REQUIRE(at + 9 + len <= to);
    out.push_back({op, at, b.substr(at + 9, len)});
    at += 9 + len;
  }
  REQUIRE(at == to);
  return out;
}

std::string writeSample(pav::mcap::Compression compression, std::size_t chunk_size) {
  std::string file;
  pav::mcap::Writer w([&](std::string_view s) { file += s; }, {compression, chunk_size, 3, "", "test"});
  const auto schema = w.addSchema("test.Point", "jsonschema", R"({"type":"object"})");
  const auto a = w.addChannel(schema, "/a", "json"), b = w.addChannel(schema, "/b", "json", {{"k", "v"}});
  for (int i = 0; i < 100; ++i) {
    const auto t = static_cast<std::uint64_t>(i) * 5000000u;
    w.addMessage(a, t, t, "{\"i\":" + std::to_string(i) + "}");
    if (i % 2 == 0) w.addMessage(b, t, t, "{\"even\":true}");
  }
  w.addMetadata("session", {{"seed", "1"}});
  w.addAttachment("scenario.json", "application/json", 0, 0, "{\"name\":\"x\"}");
  w.close();
  REQUIRE(w.messageCount() == 150);
  REQUIRE(w.size() == file.size());
  return file;
}

}  // namespace

TEST_CASE("mcap crc32 is zlib's CRC-32, continued across pieces", "[unit]") {
  CHECK(pav::mcap::crc32("123456789") == 0xCBF43926u);  // the check value of CRC-32/ISO-HDLC
  CHECK(pav::mcap::crc32("") == 0u);
  const std::string text = "The quick brown fox jumps over the lazy dog";
  CHECK(pav::mcap::crc32(text) == bitwiseCrc(text));
  CHECK(pav::mcap::crc32(text) == hapticsCrc(text));
  CHECK(pav::mcap::crc32(text.substr(10), pav::mcap::crc32(text.substr(0, 10))) == bitwiseCrc(text));
}

TEST_CASE("mcap writer: magic, records, chunks, indexes, summary and CRCs as the specification lays them out",
          "[unit]") {
  const auto compression = GENERATE(pav::mcap::Compression::kNone, pav::mcap::Compression::kZstd);
  const std::string file = writeSample(compression, 512);
  const std::string_view b = file;
  REQUIRE(b.substr(0, 8) == pav::mcap::kMagic);
  REQUIRE(b.substr(b.size() - 8) == pav::mcap::kMagic);
  REQUIRE(std::memcmp(b.data(), "\x89MCAP0\r\n", 8) == 0);

  // The footer: the last record before the trailing magic, 20 bytes of content.
  const std::size_t footer_at = b.size() - 8 - 9 - 20;
  REQUIRE(static_cast<std::uint8_t>(b[footer_at]) == 0x02);
  REQUIRE(get<std::uint64_t>(b, footer_at + 1) == 20);
  const auto summary_start = get<std::uint64_t>(b, footer_at + 9);
  const auto offsets_start = get<std::uint64_t>(b, footer_at + 17);
  const auto summary_crc = get<std::uint32_t>(b, footer_at + 25);
  REQUIRE(summary_start < offsets_start);
  REQUIRE(offsets_start < footer_at);
  CHECK(summary_crc == bitwiseCrc(b.substr(summary_start, footer_at + 25 - summary_start)));

  const auto data = records(b, 8, summary_start);
  REQUIRE(data.front().op == 0x01);  // header
  {
    std::size_t at = 0;
    CHECK(getString(data.front().content, at).empty());  // profile
    CHECK(getString(data.front().content, at) == "test");
  }
  REQUIRE(data.back().op == 0x0F);  // Data End, over every byte before it
  CHECK(get<std::uint32_t>(data.back().content, 0) == hapticsCrc(b.substr(0, data.back().offset)));

  // Chunks: CRC of the uncompressed records, message indexes right after, offsets into the records.
  std::size_t chunks = 0, messages = 0;
  std::vector<std::size_t> chunk_offsets;
  for (std::size_t r = 0; r < data.size(); ++r) {
    if (data[r].op != 0x06) continue;
    ++chunks;
    chunk_offsets.push_back(data[r].offset);
    const auto c = data[r].content;
    const auto uncompressed_size = get<std::uint64_t>(c, 16);
    const auto crc = get<std::uint32_t>(c, 24);
    std::size_t at = 28;
    const std::string name = getString(c, at);
    const auto n = get<std::uint64_t>(c, at);
    at += 8;
    REQUIRE(at + n == c.size());
    std::string inner(c.substr(at, n));
    if (compression == pav::mcap::Compression::kZstd) {
      CHECK(name == "zstd");
      std::string out(uncompressed_size, '\0');
      REQUIRE(ZSTD_decompress(out.data(), out.size(), inner.data(), inner.size()) == uncompressed_size);
      inner = out;
    } else {
      CHECK(name.empty());
    }
    REQUIRE(inner.size() == uncompressed_size);
    CHECK(crc == bitwiseCrc(inner));
    std::map<std::size_t, std::uint8_t> ops;  // offset -> opcode of the chunk's records
    for (const auto& ir : records(inner, 0, inner.size())) {
      ops[ir.offset] = ir.op;
      if (ir.op == 0x05) ++messages;
    }
    for (std::size_t m = r + 1; m < data.size() && data[m].op == 0x07; ++m) {
      const auto mi = data[m].content;
      const auto len = get<std::uint32_t>(mi, 2);
      REQUIRE(6 + len == mi.size());
      for (std::size_t e = 6; e < mi.size(); e += 16) CHECK(ops.at(get<std::uint64_t>(mi, e + 8)) == 0x05);
    }
  }
  CHECK(chunks >= 3);  // 512-byte chunks
  CHECK(messages == 150);

  // The attachment's CRC covers every field before it.
  bool attachment = false;
  for (const auto& r : data) {
    if (r.op != 0x09) continue;
    attachment = true;
    const auto crc = get<std::uint32_t>(r.content, r.content.size() - 4);
    CHECK(crc == bitwiseCrc(r.content.substr(0, r.content.size() - 4)));
  }
  CHECK(attachment);

  // The summary: grouped by opcode; chunk indexes point at the chunks; summary offsets at the groups.
  const auto summary = records(b, summary_start, offsets_start);
  std::vector<std::uint8_t> ops;
  for (const auto& r : summary) ops.push_back(r.op);
  // Grouped: once an opcode's run ends it never comes back.
  std::vector<std::uint8_t> runs;
  for (const auto op : ops)
    if (runs.empty() || runs.back() != op) runs.push_back(op);
  std::sort(runs.begin(), runs.end());
  CHECK(std::adjacent_find(runs.begin(), runs.end()) == runs.end());
  std::vector<std::size_t> indexed;
  for (const auto& r : summary) {
    if (r.op == 0x08) indexed.push_back(get<std::uint64_t>(r.content, 16));
    if (r.op == 0x0B) {
      CHECK(get<std::uint64_t>(r.content, 0) == 150);  // message count
      CHECK(get<std::uint16_t>(r.content, 8) == 1);    // schemas
      CHECK(get<std::uint32_t>(r.content, 10) == 2);   // channels
      CHECK(get<std::uint32_t>(r.content, 14) == 1);   // attachments
      CHECK(get<std::uint32_t>(r.content, 18) == 1);   // metadata
      CHECK(get<std::uint32_t>(r.content, 22) == chunks);
      CHECK(get<std::uint64_t>(r.content, 34) == 99u * 5000000u);  // last log time
    }
  }
  CHECK(indexed == chunk_offsets);
  const auto offsets = records(b, offsets_start, footer_at);
  CHECK(offsets.size() == 6);  // schema, channel, chunk index, attachment index, metadata index, statistics
  for (const auto& o : offsets) {
    REQUIRE(o.op == 0x0E);
    const auto group_op = static_cast<std::uint8_t>(o.content[0]);
    const auto start = get<std::uint64_t>(o.content, 1), length = get<std::uint64_t>(o.content, 9);
    for (const auto& r : records(b, start, start + length)) CHECK(r.op == group_op);
  }
}

TEST_CASE("mcap writer: the same calls give the same bytes, misuse is refused", "[unit]") {
  CHECK(writeSample(pav::mcap::Compression::kLz4, 256) == writeSample(pav::mcap::Compression::kLz4, 256));
  std::string sink;
  pav::mcap::Writer w([&](std::string_view s) { sink += s; }, {});
  CHECK_THROWS_AS(w.addMessage(3, 0, 0, "{}"), std::logic_error);
  CHECK_THROWS_AS(w.addChannel(7, "/x", "json"), std::logic_error);
  w.close();
  CHECK_THROWS_AS(w.addSchema("a", "b", "c"), std::logic_error);
  CHECK_THROWS_AS(pav::mcap::compressionFromName("gzip"), std::invalid_argument);
}

TEST_CASE("JsonText writes nested JSON with shortest round-trip numbers and escaped strings", "[unit]") {
  pav::mcap::JsonText w;
  w.beginObject().key("a").number(0.1).key("b").beginArray().integer(-3).boolean(true).null().endArray();
  w.key("s").string("q\"\\\n\x01").key("nan").number(std::nan("")).endObject();
  CHECK(w.take() == R"({"a":0.1,"b":[-3,true,null],"s":"q\"\\\n\u0001","nan":null})");
  pav::mcap::JsonText bad;
  bad.beginObject();
  CHECK_THROWS_AS(bad.number(1.0), std::logic_error);
  CHECK_THROWS_AS(bad.take(), std::logic_error);
}
