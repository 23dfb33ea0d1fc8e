// An MCAP writer (https://mcap.dev/spec, major version 0), written from the published specification: the
// file as magic, header, data section (chunks, each followed by its message indexes; attachments and metadata
// between chunks; Data End), summary section (schemas, channels, chunk, attachment and metadata indexes,
// statistics), summary offsets, footer, magic. Chunks are compressed with zstd or lz4 (frame format) or
// stored. Pure: bytes go to a sink, nothing here reads a clock, so the same calls give the same bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace pav::mcap {

/// The record opcodes of the specification.
enum class Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

/// The 8 bytes an MCAP file begins and ends with: 0x89 "MCAP0\r\n".
inline constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};

enum class Compression { kNone, kZstd, kLz4 };

/// "none", "zstd" or "lz4" (what the command line takes); throws std::invalid_argument for anything else.
Compression compressionFromName(std::string_view name);
/// The chunk record's compression string: "", "zstd" or "lz4".
std::string_view compressionField(Compression c);

/// CRC-32 (IEEE 802.3, reflected, as zlib's crc32), continued from crc (0 to start): crc32(b, crc32(a)) is
/// the CRC of a followed by b.
std::uint32_t crc32(std::string_view bytes, std::uint32_t crc = 0);

struct WriterOptions {
  Compression compression = Compression::kZstd;
  std::size_t chunk_size = 1 << 20;  // a chunk is closed once its uncompressed records pass this many bytes
  int zstd_level = 9;
  std::string profile;  // the header's profile ("": none of the well-known ones)
  std::string library = "pavtrainer";
};

/// Writes one MCAP file to a sink, in order. Every message goes into a chunk; a chunk holds the schema and
/// channel records registered since the last one, then messages. Throws std::logic_error when called out of
/// order (a message on an unknown channel, anything after close()).
class Writer {
 public:
  using Sink = std::function<void(std::string_view)>;
  /// Writes the magic and the header record.
  Writer(Sink sink, WriterOptions options);

  /// A schema (id from 1); its record goes into the next chunk and into the summary.
  std::uint16_t addSchema(std::string_view name, std::string_view encoding, std::string_view data);
  /// A channel (id from 0) on schema_id (0: no schema).
  std::uint16_t addChannel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                           const std::map<std::string, std::string>& metadata = {});
  /// A message; its sequence is the channel's count of messages before it. Times in ns.
  void addMessage(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                  std::string_view data);
  /// An attachment (never inside a chunk: the open chunk is closed first).
  void addAttachment(std::string_view name, std::string_view media_type, std::uint64_t log_time_ns,
                     std::uint64_t create_time_ns, std::string_view data);
  /// A metadata record (outside chunks, like an attachment).
  void addMetadata(std::string_view name, const std::map<std::string, std::string>& entries);
  /// Closes the last chunk, writes Data End, the summary, the summary offsets, the footer and the magic.
  void close();

  /// Bytes handed to the sink so far.
  std::uint64_t size() const { return position_; }
  std::uint64_t messageCount() const { return message_count_; }
  std::uint32_t chunkCount() const { return static_cast<std::uint32_t>(chunk_indexes_.size()); }

 private:
  struct ChunkIndex {
    std::uint64_t start_time = 0, end_time = 0, offset = 0, length = 0, index_length = 0;
    std::uint64_t compressed_size = 0, uncompressed_size = 0;
    std::vector<std::pair<std::uint16_t, std::uint64_t>> index_offsets;  // channel, file offset
  };
  struct AttachmentIndex {
    std::uint64_t offset = 0, length = 0, log_time = 0, create_time = 0, data_size = 0;
    std::string name, media_type;
  };
  struct MetadataIndex {
    std::uint64_t offset = 0, length = 0;
    std::string name;
  };

  // The summary's record contents: an index entry each, the statistics.
  static std::string indexContent(const ChunkIndex& ci, Compression compression);
  static std::string indexContent(const AttachmentIndex& ai);
  static std::string indexContent(const MetadataIndex& mi);
  std::string statisticsContent() const;

  void emit(std::string_view bytes);  // to the sink, counted, and into the data section's CRC before Data End
  void emitRecord(Op op, std::string_view content);
  void flushChunk();
  void requireOpen(const char* what) const;

  Sink sink_;
  WriterOptions options_;
  std::uint64_t position_ = 0;
  std::uint32_t data_crc_ = 0;
  bool in_data_section_ = true, closed_ = false;

  std::vector<std::string> schema_records_, channel_records_;  // their contents, for the summary
  std::vector<std::uint32_t> channel_sequence_;
  std::vector<std::uint64_t> channel_counts_;

  // The open chunk: its uncompressed records, time range and per-channel (log time, offset) index.
  std::string chunk_;
  bool chunk_has_messages_ = false;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;

  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<AttachmentIndex> attachment_indexes_;
  std::vector<MetadataIndex> metadata_indexes_;
  std::uint64_t message_count_ = 0, first_time_ = 0, last_time_ = 0;
};

/// Little-endian serialisation of the specification's field types, appended to out.
namespace put {
void u8(std::string& out, std::uint8_t v);
void u16(std::string& out, std::uint16_t v);
void u32(std::string& out, std::uint32_t v);
void u64(std::string& out, std::uint64_t v);
void string(std::string& out, std::string_view s);  // uint32 length, bytes
void map(std::string& out, const std::map<std::string, std::string>& m);
}  // namespace put

}  // namespace pav::mcap
