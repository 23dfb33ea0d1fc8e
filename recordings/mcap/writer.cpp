#include "recordings/mcap/writer.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <array>
#include <stdexcept>
#include <tuple>
#include <vector>

namespace pav::mcap {
namespace {

// The reflected polynomial 0xEDB88320, a byte at a time.
const std::array<std::uint32_t, 256> kCrcTable = [] {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t byte = 0; byte < 256; ++byte) {
    std::uint32_t r = byte;
    for (int bit = 0; bit < 8; ++bit) r = (r >> 1) ^ ((r & 1u) ? 0xEDB88320u : 0u);
    table[byte] = r;
  }
  return table;
}();

std::string compress(Compression c, const std::string& records, int zstd_level) {
  std::string out;
  switch (c) {
    case Compression::kNone:
      return records;
    case Compression::kZstd: {
      out.resize(ZSTD_compressBound(records.size()));
      const std::size_t n = ZSTD_compress(out.data(), out.size(), records.data(), records.size(), zstd_level);
      if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
      out.resize(n);
      return out;
    }
    case Compression::kLz4: {
      LZ4F_preferences_t prefs{};
      prefs.frameInfo.contentSize = records.size();  // lets a reader size its buffer
      out.resize(LZ4F_compressFrameBound(records.size(), &prefs));
      const std::size_t n =
          LZ4F_compressFrame(out.data(), out.size(), records.data(), records.size(), &prefs);
      if (LZ4F_isError(n)) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(n));
      out.resize(n);
      return out;
    }
  }
  return records;
}

std::string recordHeader(Op op, std::uint64_t length) {
  std::string h;
  put::u8(h, static_cast<std::uint8_t>(op));
  put::u64(h, length);
  return h;
}

void appendRecord(std::string& out, Op op, std::string_view content) {
  out += recordHeader(op, content.size());
  out += content;
}

// The summary section as it is built: records grouped by opcode, each group's place (opcode, file offset,
// length) kept for its Summary Offset record.
class Summary {
 public:
  explicit Summary(std::uint64_t start) : start_(start) {}
  /// The records of one opcode, nothing when there are none.
  void group(Op op, const std::vector<std::string>& contents) {
    if (contents.empty()) return;
    const std::uint64_t begin = end();
    for (const auto& c : contents) appendRecord(bytes_, op, c);
    groups_.emplace_back(op, begin, end() - begin);
  }
  /// A Summary Offset record per group after the groups; returns the file offset they start at.
  std::uint64_t appendOffsets() {
    const std::uint64_t offsets_start = end();
    for (const auto& [op, begin, length] : groups_) {
      std::string c;
      put::u8(c, static_cast<std::uint8_t>(op));
      put::u64(c, begin);
      put::u64(c, length);
      appendRecord(bytes_, Op::kSummaryOffset, c);
    }
    return offsets_start;
  }
  std::uint64_t start() const { return start_; }
  const std::string& bytes() const { return bytes_; }

 private:
  std::uint64_t end() const { return start_ + bytes_.size(); }
  std::uint64_t start_;
  std::string bytes_;
  std::vector<std::tuple<Op, std::uint64_t, std::uint64_t>> groups_;
};

// The record contents of each index entry, in order.
template <typename Index, typename Content>
std::vector<std::string> contentsOf(const std::vector<Index>& indexes, Content content) {
  std::vector<std::string> out;
  out.reserve(indexes.size());
  for (const auto& i : indexes) out.push_back(content(i));
  return out;
}

}  // namespace

namespace put {
void u8(std::string& out, std::uint8_t v) {
  out.push_back(static_cast<char>(v));
}
void u16(std::string& out, std::uint16_t v) {
  for (int i = 0; i < 2; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}
void u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}
void u64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}
void string(std::string& out, std::string_view s) {
  u32(out, static_cast<std::uint32_t>(s.size()));
  out += s;
}
void map(std::string& out, const std::map<std::string, std::string>& m) {
  std::string entries;
  for (const auto& [k, v] : m) {
    string(entries, k);
    string(entries, v);
  }
  u32(out, static_cast<std::uint32_t>(entries.size()));
  out += entries;
}
}  // namespace put

Compression compressionFromName(std::string_view name) {
  if (name == "none") return Compression::kNone;
  if (name == "zstd") return Compression::kZstd;
  if (name == "lz4") return Compression::kLz4;
  throw std::invalid_argument("must be zstd, lz4 or none");
}

std::string_view compressionField(Compression c) {
  static constexpr std::string_view kFields[] = {"", "zstd", "lz4"};  // in Compression's order
  return kFields[static_cast<std::size_t>(c)];
}

std::uint32_t crc32(std::string_view bytes, std::uint32_t crc) {
  std::uint32_t r = ~crc;
  for (const char ch : bytes) r = kCrcTable[(r ^ static_cast<std::uint8_t>(ch)) & 0xFFu] ^ (r >> 8);
  return ~r;
}

Writer::Writer(Sink sink, WriterOptions options) : sink_(std::move(sink)), options_(std::move(options)) {
  emit(kMagic);
  std::string header;
  put::string(header, options_.profile);
  put::string(header, options_.library);
  emitRecord(Op::kHeader, header);
}

void Writer::requireOpen(const char* what) const {
  if (closed_) throw std::logic_error(std::string("mcap::Writer::") + what + " after close()");
}

void Writer::emit(std::string_view bytes) {
  sink_(bytes);
  position_ += bytes.size();
  if (in_data_section_) data_crc_ = crc32(bytes, data_crc_);
}

void Writer::emitRecord(Op op, std::string_view content) {
  emit(recordHeader(op, content.size()));
  emit(content);
}

std::uint16_t Writer::addSchema(std::string_view name, std::string_view encoding, std::string_view data) {
  requireOpen("addSchema");
  if (schema_records_.size() >= 0xFFFF) throw std::logic_error("mcap::Writer: more than 65535 schemas");
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  std::string content;
  put::u16(content, id);
  put::string(content, name);
  put::string(content, encoding);
  put::string(content, data);  // uint32 length-prefixed bytes, like a string
  appendRecord(chunk_, Op::kSchema, content);
  schema_records_.push_back(std::move(content));
  return id;
}

std::uint16_t Writer::addChannel(std::uint16_t schema_id, std::string_view topic,
                                 std::string_view message_encoding,
                                 const std::map<std::string, std::string>& metadata) {
  requireOpen("addChannel");
  if (schema_id > schema_records_.size())
    throw std::logic_error("mcap::Writer: channel on an unknown schema");
  if (channel_records_.size() >= 0xFFFF) throw std::logic_error("mcap::Writer: more than 65535 channels");
  const auto id = static_cast<std::uint16_t>(channel_records_.size());
  std::string content;
  put::u16(content, id);
  put::u16(content, schema_id);
  put::string(content, topic);
  put::string(content, message_encoding);
  put::map(content, metadata);
  appendRecord(chunk_, Op::kChannel, content);
  channel_records_.push_back(std::move(content));
  channel_sequence_.push_back(0);
  channel_counts_.push_back(0);
  return id;
}

void Writer::addMessage(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                        std::string_view data) {
  requireOpen("addMessage");
  if (channel_id >= channel_records_.size())
    throw std::logic_error("mcap::Writer: message on an unknown channel");
  const std::uint64_t offset = chunk_.size();
  chunk_ += recordHeader(Op::kMessage, 2 + 4 + 8 + 8 + data.size());
  put::u16(chunk_, channel_id);
  put::u32(chunk_, channel_sequence_[channel_id]++);
  put::u64(chunk_, log_time_ns);
  put::u64(chunk_, publish_time_ns);
  chunk_ += data;
  chunk_index_[channel_id].emplace_back(log_time_ns, offset);
  if (!chunk_has_messages_ || log_time_ns < chunk_start_) chunk_start_ = log_time_ns;
  if (!chunk_has_messages_ || log_time_ns > chunk_end_) chunk_end_ = log_time_ns;
  if (message_count_ == 0 || log_time_ns < first_time_) first_time_ = log_time_ns;
  if (message_count_ == 0 || log_time_ns > last_time_) last_time_ = log_time_ns;
  chunk_has_messages_ = true;
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_.size() >= options_.chunk_size) flushChunk();
}

void Writer::flushChunk() {
  if (chunk_.empty()) return;
  const std::string records = compress(options_.compression, chunk_, options_.zstd_level);
  ChunkIndex index;
  index.start_time = chunk_has_messages_ ? chunk_start_ : 0;
  index.end_time = chunk_has_messages_ ? chunk_end_ : 0;
  index.offset = position_;
  index.compressed_size = records.size();
  index.uncompressed_size = chunk_.size();
  std::string content;
  put::u64(content, index.start_time);
  put::u64(content, index.end_time);
  put::u64(content, chunk_.size());
  put::u32(content, crc32(chunk_));
  put::string(content, compressionField(options_.compression));
  put::u64(content, records.size());
  emit(recordHeader(Op::kChunk, content.size() + records.size()));
  emit(content);
  emit(records);
  index.length = position_ - index.offset;
  // One message index per channel with messages in the chunk, right after it.
  const std::uint64_t indexes_start = position_;
  for (const auto& [channel, entries] : chunk_index_) {
    index.index_offsets.emplace_back(channel, position_);
    std::string mi;
    put::u16(mi, channel);
    put::u32(mi, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [time, offset] : entries) {
      put::u64(mi, time);
      put::u64(mi, offset);
    }
    emitRecord(Op::kMessageIndex, mi);
  }
  index.index_length = position_ - indexes_start;
  chunk_indexes_.push_back(std::move(index));
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
}

void Writer::addAttachment(std::string_view name, std::string_view media_type, std::uint64_t log_time_ns,
                           std::uint64_t create_time_ns, std::string_view data) {
  requireOpen("addAttachment");
  flushChunk();
  std::string content;
  put::u64(content, log_time_ns);
  put::u64(content, create_time_ns);
  put::string(content, name);
  put::string(content, media_type);
  put::u64(content, data.size());
  content += data;
  put::u32(content, crc32(content));  // over every field before it
  AttachmentIndex index{
      position_, 0, log_time_ns, create_time_ns, data.size(), std::string(name), std::string(media_type)};
  emitRecord(Op::kAttachment, content);
  index.length = position_ - index.offset;
  attachment_indexes_.push_back(std::move(index));
}

void Writer::addMetadata(std::string_view name, const std::map<std::string, std::string>& entries) {
  requireOpen("addMetadata");
  flushChunk();
  std::string content;
  put::string(content, name);
  put::map(content, entries);
  MetadataIndex index{position_, 0, std::string(name)};
  emitRecord(Op::kMetadata, content);
  index.length = position_ - index.offset;
  metadata_indexes_.push_back(std::move(index));
}

std::string Writer::indexContent(const ChunkIndex& ci, Compression compression) {
  std::string c;
  put::u64(c, ci.start_time);
  put::u64(c, ci.end_time);
  put::u64(c, ci.offset);
  put::u64(c, ci.length);
  put::u32(c, static_cast<std::uint32_t>(ci.index_offsets.size() * 10));
  for (const auto& [channel, offset] : ci.index_offsets) {
    put::u16(c, channel);
    put::u64(c, offset);
  }
  put::u64(c, ci.index_length);
  put::string(c, compressionField(compression));
  put::u64(c, ci.compressed_size);
  put::u64(c, ci.uncompressed_size);
  return c;
}

std::string Writer::indexContent(const AttachmentIndex& ai) {
  std::string c;
  for (const std::uint64_t v : {ai.offset, ai.length, ai.log_time, ai.create_time, ai.data_size})
    put::u64(c, v);
  put::string(c, ai.name);
  put::string(c, ai.media_type);
  return c;
}

std::string Writer::indexContent(const MetadataIndex& mi) {
  std::string c;
  put::u64(c, mi.offset);
  put::u64(c, mi.length);
  put::string(c, mi.name);
  return c;
}

std::string Writer::statisticsContent() const {
  std::string stats;
  put::u64(stats, message_count_);
  put::u16(stats, static_cast<std::uint16_t>(schema_records_.size()));
  for (const std::size_t n :
       {channel_records_.size(), attachment_indexes_.size(), metadata_indexes_.size(), chunk_indexes_.size()})
    put::u32(stats, static_cast<std::uint32_t>(n));
  put::u64(stats, message_count_ ? first_time_ : 0);
  put::u64(stats, message_count_ ? last_time_ : 0);
  std::string counts;
  for (std::size_t ch = 0; ch < channel_counts_.size(); ++ch) {
    if (channel_counts_[ch] == 0) continue;
    put::u16(counts, static_cast<std::uint16_t>(ch));
    put::u64(counts, channel_counts_[ch]);
  }
  put::u32(stats, static_cast<std::uint32_t>(counts.size()));
  stats += counts;
  return stats;
}

void Writer::close() {
  requireOpen("close");
  flushChunk();
  std::string data_end;
  put::u32(data_end, data_crc_);  // every byte before the Data End record, the leading magic included
  in_data_section_ = false;
  emitRecord(Op::kDataEnd, data_end);

  Summary summary(position_);
  summary.group(Op::kSchema, schema_records_);
  summary.group(Op::kChannel, channel_records_);
  summary.group(Op::kChunkIndex, contentsOf(chunk_indexes_, [&](const ChunkIndex& ci) {
                  return indexContent(ci, options_.compression);
                }));
  summary.group(Op::kAttachmentIndex,
                contentsOf(attachment_indexes_, [](const AttachmentIndex& ai) { return indexContent(ai); }));
  summary.group(Op::kMetadataIndex,
                contentsOf(metadata_indexes_, [](const MetadataIndex& mi) { return indexContent(mi); }));
  summary.group(Op::kStatistics, {statisticsContent()});
  const std::uint64_t offsets_start = summary.appendOffsets();
  // The summary CRC runs from the summary's first byte through the footer's summary_offset_start.
  std::string footer = recordHeader(Op::kFooter, 8 + 8 + 4);
  put::u64(footer, summary.start());
  put::u64(footer, offsets_start);
  put::u32(footer, crc32(footer, crc32(summary.bytes())));
  emit(summary.bytes());
  emit(footer);
  emit(kMagic);
  closed_ = true;
}

}  // namespace pav::mcap
