#include "recordings/session/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "recordings/session/output_policy.hpp"

namespace pav::recordings {
namespace {

// The temporary files being written, for the signal handler of removeTemporariesOnSignals: fixed slots
// (a handler may not allocate), claimed and released with atomics. The process's only mutable global: a
// signal handler has nothing else to reach.
constexpr std::size_t kSlots = 16, kPathMax = 4096;
struct TempSlot {
  std::atomic<int> state{0};  // 0 free, 1 being filled, 2 holds a temporary file's path
  char path[kPathMax] = {};
};
std::array<TempSlot, kSlots> g_temporaries;

int claimSlot(const std::string& tmp) {
  if (tmp.size() >= kPathMax) return -1;
  for (std::size_t k = 0; k < kSlots; ++k) {
    int free = 0;
    auto& slot = g_temporaries[k];
    if (!slot.state.compare_exchange_strong(free, 1)) continue;
    std::memcpy(slot.path, tmp.c_str(), tmp.size() + 1);
    slot.state.store(2);  // only now may the handler read it
    return static_cast<int>(k);
  }
  return -1;  // more writers than slots: this one's temporary is left to removeStaleTemporaries
}

void releaseSlot(int k) {
  if (k >= 0) g_temporaries[static_cast<std::size_t>(k)].state.store(0);
}

extern "C" void removeTemporariesAndDie(int sig) {
  for (auto& slot : g_temporaries)
    if (slot.state.load() == 2) ::unlink(slot.path);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace

void removeStaleTemporaries(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  const std::string prefix = p.filename().string() + ".tmp.";
  std::error_code ec;
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) continue;
    const auto pid = static_cast<pid_t>(std::stol(digits));
    if (pid == ::getpid() || pid <= 0) continue;
    if (::kill(pid, 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to ask): its own file
    std::error_code rm;
    fs::remove(it->path(), rm);
  }
}

void removeTemporariesOnSignals() {
  struct sigaction on {};
  on.sa_handler = removeTemporariesAndDie;
  sigemptyset(&on.sa_mask);
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &on, nullptr);
}

AtomicFileWriter::AtomicFileWriter(std::string path) : path_(std::move(path)) {
  requireReplaceable(path_);  // rename would replace a device node or fifo by a regular file
  removeStaleTemporaries(path_);
  tmp_ = path_ + ".tmp." + std::to_string(::getpid());
  slot_ = claimSlot(tmp_);
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    releaseSlot(slot_);
    throw std::runtime_error(path_ + ": cannot create " + tmp_ + ": " + std::strerror(errno));
  }
}

AtomicFileWriter::~AtomicFileWriter() {
  if (committed_) return;
  if (fd_ >= 0) ::close(fd_);
  ::unlink(tmp_.c_str());
  releaseSlot(slot_);
}

void AtomicFileWriter::fail(const char* what) {
  const std::string reason = std::strerror(errno);
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(tmp_.c_str());
  releaseSlot(slot_);
  slot_ = -1;
  committed_ = true;  // nothing left to clean up
  throw std::runtime_error(path_ + ": " + what + ": " + reason);
}

void AtomicFileWriter::write(std::string_view text) {
  if (fd_ < 0) throw std::logic_error(path_ + ": write after commit");
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("write failed");
    done += static_cast<std::size_t>(n);
  }
}

void AtomicFileWriter::commit() {
  if (fd_ < 0) throw std::logic_error(path_ + ": commit twice");
  if (::fsync(fd_) != 0) fail("fsync failed");
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail("close failed");
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) fail("rename failed");
  releaseSlot(slot_);
  slot_ = -1;
  committed_ = true;
  // The rename itself is durable once the folder is synced.
  const std::string dir = std::filesystem::path(path_).parent_path().empty()
                              ? std::string(".")
                              : std::filesystem::path(path_).parent_path().string();
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

void writeFileAtomically(const std::string& path, std::string_view text) {
  AtomicFileWriter out(path);
  out.write(text);
  out.commit();
}

}  // namespace pav::recordings
