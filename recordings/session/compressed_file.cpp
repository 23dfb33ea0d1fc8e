#include "recordings/session/compressed_file.hpp"

#include <zstd.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <vector>

#include "recordings/scenario/config_error.hpp"
#include "recordings/session/atomic_file.hpp"

namespace pav::recordings {
namespace {

constexpr std::uint32_t kZstdMagic = ZSTD_MAGICNUMBER;  // 0xFD2FB528: the bytes 28 B5 2F FD
// A skippable frame (the zstd format's 0x184D2A50..5F: decoders pass over it) of 8 bytes: the offset of the
// file's last zstd frame, so the summary is read without decompressing the frames before it.
constexpr std::uint32_t kTailMagic = 0x184D2A5Au;
constexpr std::size_t kFooterBytes = 16;
// Level 1: on session JSON (17-digit doubles) the fastest level also compresses best of levels 1..9 (an hour
// at 200 Hz: 73 MB at level 1 in 1.2 s, 87 MB at 3, 81 MB at 9 in 8 s; docs/session-format.md).
constexpr int kLevel = 1;

std::uint32_t le32(const unsigned char* p) {
  return std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 |
         std::uint32_t{p[3]} << 24;
}

void putLe(std::string& out, std::uint64_t v, int bytes) {
  for (int k = 0; k < bytes; ++k) out.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
}

bool startsWithMagic(std::istream& in) {
  std::array<unsigned char, 4> b{};
  in.read(reinterpret_cast<char*>(b.data()), 4);
  const bool magic = in.gcount() == 4 && le32(b.data()) == kZstdMagic;
  in.clear();
  in.seekg(0);
  return magic;
}

// Decompresses the bytes of `in` (a file's stream buffer, from where it stands) as they are read. Errors are
// thrown from underflow: the SAX parser and sgetn call it directly, so they reach the caller as they are.
class ZstdBuf final : public std::streambuf {
 public:
  ZstdBuf(std::string path, std::streambuf* in)
      : path_(std::move(path)),
        in_(in),
        dctx_(ZSTD_createDCtx()),
        input_(ZSTD_DStreamInSize()),
        output_(ZSTD_DStreamOutSize()) {
    if (!dctx_) throw std::bad_alloc();
  }
  ~ZstdBuf() override { ZSTD_freeDCtx(dctx_); }
  ZstdBuf(const ZstdBuf&) = delete;
  ZstdBuf& operator=(const ZstdBuf&) = delete;

 protected:
  int_type underflow() override {
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    for (;;) {
      if (in_buf_.pos == in_buf_.size) {
        const auto n = in_->sgetn(input_.data(), static_cast<std::streamsize>(input_.size()));
        if (n <= 0) {
          if (hint_ != 0)
            throw ConfigError(path_, "", "",
                              "is a truncated zstd stream (it ends inside a frame, after " +
                                  std::to_string(read_) + " compressed bytes): the file is incomplete");
          return traits_type::eof();
        }
        read_ += static_cast<std::size_t>(n);
        in_buf_ = {input_.data(), static_cast<std::size_t>(n), 0};
      }
      ZSTD_outBuffer out{output_.data(), output_.size(), 0};
      hint_ = ZSTD_decompressStream(dctx_, &out, &in_buf_);
      if (ZSTD_isError(hint_))
        throw ConfigError(path_, "", "",
                          std::string("is a corrupt zstd stream (") + ZSTD_getErrorName(hint_) + ", within " +
                              std::to_string(read_) + " compressed bytes)");
      if (out.pos > 0) {
        setg(output_.data(), output_.data(), output_.data() + out.pos);
        return traits_type::to_int_type(*gptr());
      }
    }
  }

 private:
  std::string path_;
  std::streambuf* in_;
  ZSTD_DCtx* dctx_;
  std::vector<char> input_, output_;
  ZSTD_inBuffer in_buf_{nullptr, 0, 0};
  std::size_t hint_ = 1;  // ZSTD_decompressStream's last answer: 0 once a frame is complete
  std::size_t read_ = 0;
};

// The last `bytes` of what buf yields, read to its end.
std::string lastBytes(std::streambuf& buf, std::size_t bytes) {
  std::string tail;
  std::vector<char> block(1 << 16);
  for (;;) {
    const auto n = buf.sgetn(block.data(), static_cast<std::streamsize>(block.size()));
    if (n <= 0) break;
    tail.append(block.data(), static_cast<std::size_t>(n));
    if (tail.size() > 2 * bytes + block.size()) tail.erase(0, tail.size() - bytes);
  }
  if (tail.size() > bytes) tail.erase(0, tail.size() - bytes);
  return tail;
}

// The offset of a compressed file's last frame as its footer names it, when it has one.
std::optional<std::uint64_t> lastFrameOffset(std::ifstream& in, std::uint64_t size) {
  if (size < kFooterBytes + 4) return std::nullopt;
  std::array<unsigned char, kFooterBytes> f{};
  in.seekg(static_cast<std::streamoff>(size - kFooterBytes));
  in.read(reinterpret_cast<char*>(f.data()), kFooterBytes);
  if (in.gcount() != static_cast<std::streamsize>(kFooterBytes) || le32(f.data()) != kTailMagic ||
      le32(f.data() + 4) != 8)
    return std::nullopt;
  const std::uint64_t offset = std::uint64_t{le32(f.data() + 8)} | std::uint64_t{le32(f.data() + 12)} << 32;
  if (offset == 0 || offset >= size - kFooterBytes) return std::nullopt;
  return offset;
}

}  // namespace

bool compressedName(const std::string& path) {
  return path.size() > 4 && path.compare(path.size() - 4, 4, ".zst") == 0;
}

bool sessionFileName(const std::string& name) {
  const auto ends = [&](std::string_view s) {
    return name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
  };
  return ends(".json") || ends(".json.zst");
}

bool isZstdFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return in && startsWithMagic(in);
}

struct SessionText::Impl {
  std::ifstream file;
  std::unique_ptr<ZstdBuf> zstd;
  std::unique_ptr<std::istream> text;  // over zstd; null: the file is the text
};

SessionText::SessionText(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->file.open(path, std::ios::binary);
  if (!impl_->file) throw ConfigError(path, "", "", "cannot open the file");
  if (!startsWithMagic(impl_->file)) return;
  impl_->zstd = std::make_unique<ZstdBuf>(path, impl_->file.rdbuf());
  impl_->text = std::make_unique<std::istream>(impl_->zstd.get());
}

SessionText::~SessionText() = default;

std::istream& SessionText::stream() {
  return impl_->text ? *impl_->text : impl_->file;
}

bool SessionText::compressed() const {
  return impl_->zstd != nullptr;
}

std::string sessionTextHead(const std::string& path, std::size_t bytes) {
  std::ifstream probe(path, std::ios::binary);
  if (!probe) return {};
  probe.close();
  SessionText t(path);
  std::string head;
  std::vector<char> block(1 << 16);
  while (head.size() < bytes) {
    const std::size_t want = std::min(block.size(), bytes - head.size());
    const auto n = t.stream().rdbuf()->sgetn(block.data(), static_cast<std::streamsize>(want));
    if (n <= 0) break;
    head.append(block.data(), static_cast<std::size_t>(n));
  }
  return head;
}

std::string sessionTextTail(const std::string& path, std::size_t bytes) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return {};
  const auto size = static_cast<std::uint64_t>(std::max<std::streamoff>(0, in.tellg()));
  in.seekg(0);
  if (!startsWithMagic(in)) {
    const std::uint64_t from = size > bytes ? size - bytes : 0;
    in.seekg(static_cast<std::streamoff>(from));
    std::string tail(static_cast<std::size_t>(size - from), '\0');
    in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
    tail.resize(static_cast<std::size_t>(in.gcount()));
    return tail;
  }
  const auto offset = lastFrameOffset(in, size);
  in.clear();
  in.seekg(static_cast<std::streamoff>(offset.value_or(0)));
  ZstdBuf z(path, in.rdbuf());
  return lastBytes(z, bytes);
}

struct SessionFileWriter::Zstd {
  ZSTD_CCtx* cctx = ZSTD_createCCtx();
  std::vector<char> out = std::vector<char>(ZSTD_CStreamOutSize());
  std::uint64_t written = 0, last_frame = 0;
  bool open = false;  // text written since the last frame ended
  ~Zstd() { ZSTD_freeCCtx(cctx); }
};

SessionFileWriter::SessionFileWriter(std::string path) : file_(std::make_unique<AtomicFileWriter>(path)) {
  if (!compressedName(path)) return;
  zstd_ = std::make_unique<Zstd>();
  if (!zstd_->cctx) throw std::bad_alloc();
  ZSTD_CCtx_setParameter(zstd_->cctx, ZSTD_c_compressionLevel, kLevel);
  ZSTD_CCtx_setParameter(zstd_->cctx, ZSTD_c_checksumFlag, 1);  // a flipped bit is an error, not a value
}

SessionFileWriter::~SessionFileWriter() = default;  // file_ removes its temporary file unless committed

const std::string& SessionFileWriter::path() const {
  return file_->path();
}

namespace {

// Feeds text to the compressor and writes what it gives; ZSTD_e_end: until the frame is complete.
void pump(ZSTD_CCtx* cctx, std::vector<char>& buffer, AtomicFileWriter& file, std::uint64_t& written,
          std::string_view text, ZSTD_EndDirective mode) {
  ZSTD_inBuffer in{text.data(), text.size(), 0};
  for (;;) {
    ZSTD_outBuffer out{buffer.data(), buffer.size(), 0};
    const std::size_t left = ZSTD_compressStream2(cctx, &out, &in, mode);
    if (ZSTD_isError(left)) throw std::runtime_error(file.path() + ": zstd: " + ZSTD_getErrorName(left));
    file.write({buffer.data(), out.pos});
    written += out.pos;
    if (mode == ZSTD_e_end ? left == 0 : in.pos == in.size) return;
  }
}

}  // namespace

void SessionFileWriter::write(std::string_view text) {
  if (!zstd_) return file_->write(text);
  if (text.empty()) return;
  pump(zstd_->cctx, zstd_->out, *file_, zstd_->written, text, ZSTD_e_continue);
  zstd_->open = true;
}

void SessionFileWriter::newFrame() {
  if (!zstd_ || !zstd_->open) return;
  pump(zstd_->cctx, zstd_->out, *file_, zstd_->written, {}, ZSTD_e_end);
  zstd_->open = false;
  zstd_->last_frame = zstd_->written;
}

void SessionFileWriter::commit() {
  if (zstd_) {
    if (zstd_->open || zstd_->written == 0)
      pump(zstd_->cctx, zstd_->out, *file_, zstd_->written, {}, ZSTD_e_end);
    if (zstd_->last_frame > 0 && zstd_->last_frame < zstd_->written) {
      std::string footer;
      putLe(footer, kTailMagic, 4);
      putLe(footer, 8, 4);
      putLe(footer, zstd_->last_frame, 8);
      file_->write(footer);
    }
  }
  file_->commit();
}

}  // namespace pav::recordings
