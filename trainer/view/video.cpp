#include "trainer/view/video.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "core/text.hpp"
#include "recordings/scenario/config_error.hpp"
#include "trainer/view/view_renderer.hpp"

namespace pav::trainer {
namespace {

bool onPath(const std::string& exe) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  for (const auto& dir : core::splitAt(path, ':'))
    if (!dir.empty() && ::access((dir + "/" + exe).c_str(), X_OK) == 0) return true;
  return false;
}

}  // namespace

std::pair<int, int> parseVideoSize(const std::string& text, const std::string& option) {
  const auto bad = [&](const std::string& rule) {
    return recordings::ConfigError("(command line)", option, text, rule);
  };
  const auto x = text.find('x');
  if (x == std::string::npos || x == 0 || x + 1 == text.size() || text.size() > 11)
    throw bad("must be WIDTHxHEIGHT, e.g. 1280x720");
  const std::string a = text.substr(0, x), b = text.substr(x + 1);
  if (a.find_first_not_of("0123456789") != std::string::npos ||
      b.find_first_not_of("0123456789") != std::string::npos)
    throw bad("must be WIDTHxHEIGHT in pixels, e.g. 1280x720");
  const int w = std::stoi(a), h = std::stoi(b);
  if (w < 64 || h < 64 || w > 4096 || h > 4096) throw bad("each side must be in [64, 4096] pixels");
  if (w % 2 != 0 || h % 2 != 0) throw bad("both sides must be even (H.264 yuv420p halves them for colour)");
  return {w, h};
}

void checkVideoOptions(const VideoOptions& o) {
  using recordings::ConfigError;
  if (!(std::isfinite(o.fps) && o.fps > 0 && o.fps <= 240))
    throw ConfigError("(command line)", "--video-fps", std::to_string(o.fps),
                      "must be in (0, 240] frames per second");
  if (o.width % 2 || o.height % 2 || o.width < 64 || o.height < 64 || o.width > 4096 || o.height > 4096)
    throw ConfigError("(command line)", "--video-size",
                      std::to_string(o.width) + "x" + std::to_string(o.height),
                      "both sides even, in [64, 4096]");
  if (o.path.size() < 5 || o.path.substr(o.path.size() - 4) != ".mp4")
    throw ConfigError("(command line)", "--video", o.path, "must name an .mp4 file");
  if (!onPath("ffmpeg"))
    throw ConfigError("(command line)", "--video", o.path,
                      "needs ffmpeg on the PATH (Debian package ffmpeg)");
}

void checkVideoFlight(const VideoOptions& o, double duration_s) {
  using recordings::ConfigError;
  char fps[32];
  std::snprintf(fps, sizeof fps, "%g", o.fps);
  if (std::llround(duration_s * o.fps) < 1)
    throw ConfigError("(command line)", "--video-fps", fps,
                      "gives no frame in a flight of " + std::to_string(duration_s) +
                          " s: at least 1 / duration frames per second");
  std::error_code ec;
  const std::string partial = o.path + ".partial";
  if (std::filesystem::exists(partial, ec) || std::filesystem::is_symlink(partial, ec))
    throw ConfigError("(command line)", "--video", o.path,
                      partial +
                          " exists (a video being written there, or one a crash left): nothing was "
                          "flown; move it away");
}

struct VideoRecorder::Impl {
  VideoOptions o;
  std::unique_ptr<ViewRenderer> renderer;
  HudTracker tracker;
  std::string tmp;
  pid_t child = -1;
  int fd = -1;
  bool failed = false, finished = false;
  std::int64_t next = 0, total = 0, extra = 0;  // extra: the results screen's frames
  double duration_s;
  std::vector<std::uint8_t> rgb;
  double render_s = 0.0;
  struct sigaction old_pipe {};
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();

  Impl(const recordings::Scenario& sc, const World& w, const VideoOptions& opt)
      : o(opt), tracker(sc), duration_s(sc.duration_s) {
    renderer = std::make_unique<ViewRenderer>(sc, w, o.width, o.height);
    tracker.state().mode = o.mode;
    total = static_cast<std::int64_t>(std::llround(sc.duration_s * o.fps));
    tmp = o.path + ".partial";
    // Made here, exclusively: another run's (or a crash's) partial video is never overwritten.
    const int own = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (own < 0)
      throw recordings::ConfigError("(command line)", "--video", o.path,
                                    tmp +
                                        " exists (a video being written there, or one a crash left): move it "
                                        "away");
    ::close(own);
    int pipefd[2];
    if (::pipe(pipefd) != 0) throw std::runtime_error("--video: cannot make a pipe to ffmpeg");
    const std::string size = std::to_string(o.width) + "x" + std::to_string(o.height);
    char fps[32];
    std::snprintf(fps, sizeof fps, "%.6g", o.fps);
    std::vector<std::string> args = {
        "ffmpeg",   "-hide_banner", "-loglevel",  "error",   "-nostdin", "-y",   "-f", "rawvideo",
        "-pix_fmt", "rgb24",        "-s",         size,      "-r",       fps,    "-i", "-",
        "-an",      "-c:v",         "libx264",    "-preset", "veryfast", "-crf", "20", "-pix_fmt",
        "yuv420p",  "-movflags",    "+faststart", "-f",      "mp4",      tmp};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    child = ::fork();
    if (child < 0) throw std::runtime_error("--video: cannot start ffmpeg");
    if (child == 0) {
      // Its own process group: Ctrl-C at the terminal (SIGINT to the foreground group) reaches the trainer,
      // which ends the session and closes the pipe; ffmpeg then finishes the frames rendered so far.
      ::setpgid(0, 0);
      ::dup2(pipefd[0], 0);
      ::close(pipefd[0]);
      ::close(pipefd[1]);
      ::execvp("ffmpeg", argv.data());
      ::_exit(127);
    }
    ::close(pipefd[0]);
    fd = pipefd[1];
    struct sigaction ign {};
    ign.sa_handler = SIG_IGN;
    sigemptyset(&ign.sa_mask);
    sigaction(SIGPIPE, &ign, &old_pipe);  // a dead ffmpeg is a write error, not the end of the session
  }

  ~Impl() {
    if (!finished) {
      closeAndWait();
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
    }
    sigaction(SIGPIPE, &old_pipe, nullptr);
  }

  // An ffmpeg that reads nothing, or does not end, for this long is stalled: it is killed, the video fails.
  static constexpr int kStallMs = 60000;
  bool stalled = false;

  int closeAndWait() {
    if (fd >= 0) ::close(fd);
    fd = -1;
    int status = 0;
    if (child > 0) {
      // ffmpeg writes the file's index (+faststart) after its input ends: seconds for a long video.
      pid_t done = 0;
      for (int waited = 0; (done = ::waitpid(child, &status, WNOHANG)) == 0; waited += 20) {
        if (waited >= kStallMs) {
          stalled = true;
          ::kill(child, SIGKILL);
          ::waitpid(child, &status, 0);
          break;
        }
        ::usleep(20000);
      }
    }
    child = -1;
    return status;
  }

  void write(const std::vector<std::uint8_t>& buf) {
    const std::uint8_t* p = buf.data();
    std::size_t left = buf.size();
    while (left > 0 && !failed) {
      pollfd pfd{fd, POLLOUT, 0};
      const int ready = ::poll(&pfd, 1, kStallMs);
      if (ready < 0 && errno == EINTR) continue;
      if (ready == 0) {
        stalled = failed = true;
        if (child > 0) ::kill(child, SIGKILL);
        break;
      }
      const ssize_t n = ::write(fd, p, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        failed = true;
        break;
      }
      p += n;
      left -= static_cast<std::size_t>(n);
    }
  }

  void progress(double t_s) {
    if (!o.progress) return;
    const double frac =
        total > 0 ? std::min(1.0, static_cast<double>(next) / static_cast<double>(total)) : 1.0;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    constexpr int kBar = 30;
    const int fill = static_cast<int>(frac * kBar);
    std::string bar(static_cast<std::size_t>(fill), '#');
    bar.append(static_cast<std::size_t>(kBar - fill), '.');
    std::fprintf(stderr, "\rvideo [%s] %3.0f%%  t %.1f / %.1f s  %.1f fps  ", bar.c_str(), 100 * frac, t_s,
                 duration_s, wall > 0 ? static_cast<double>(next) / wall : 0.0);
    std::fflush(stderr);
  }
};

VideoRecorder::VideoRecorder(const recordings::Scenario& sc, const World& world,
                             const VideoOptions& options) {
  checkVideoOptions(options);
  impl_ = std::make_unique<Impl>(sc, world, options);
}

VideoRecorder::~VideoRecorder() = default;

void VideoRecorder::afterControl(const TickContext& ctx, const TickData& d, recordings::Frame& f,
                                 EventSink&) {
  auto& m = *impl_;
  m.tracker.control(d, f);
  if (m.o.task) m.tracker.state().task = m.o.task();
  bool any = false;
  while (m.next < m.total && static_cast<double>(m.next) / m.o.fps <= ctx.t_s + 1e-9 && !m.failed) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!any) m.renderer->render(m.tracker.state(), m.rgb);  // the same picture for frames of one tick
    any = true;
    m.write(m.rgb);
    m.render_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++m.next;
    if (m.next % 10 == 0) m.progress(ctx.t_s);
  }
}

void VideoRecorder::onEvent(const recordings::Event& e) {
  impl_->tracker.event(e);
}

void VideoRecorder::finish(const ResultsScreen* results) {
  auto& m = *impl_;
  if (m.finished) return;
  if (results && m.next > 0) {
    // The last frame written, under the results (the session's world is gone by now: no scene is drawn).
    const std::vector<std::uint8_t> last = m.rgb;
    m.renderer->renderResults(last, *results, m.rgb);
    const auto n = static_cast<std::int64_t>(std::llround(kResultsSeconds * m.o.fps));
    for (std::int64_t k = 0; k < n && !m.failed; ++k) {
      m.write(m.rgb);
      ++m.extra;
    }
  }
  m.progress(static_cast<double>(m.next) / m.o.fps);
  if (m.o.progress) std::fprintf(stderr, "\n");
  const int status = m.closeAndWait();
  if (m.failed || !WIFEXITED(status) || WEXITSTATUS(status) != 0 || m.next == 0) {
    std::error_code ec;
    std::filesystem::remove(m.tmp, ec);
    m.finished = true;
    if (m.stalled)
      throw std::runtime_error("--video " + m.o.path + ": ffmpeg stalled (nothing read or no end for " +
                               std::to_string(Impl::kStallMs / 1000) + " s): killed, nothing written");
    throw std::runtime_error("--video " + m.o.path + ": ffmpeg failed (exit status " +
                             std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                             "), nothing written");
  }
  std::filesystem::rename(m.tmp, m.o.path);
  m.finished = true;
}

std::int64_t VideoRecorder::frames() const {
  return impl_->next + impl_->extra;
}
double VideoRecorder::renderSeconds() const {
  return impl_->render_s;
}

}  // namespace pav::trainer
