// A session as MCAP (docs/mcap.md): what Foxglove, Lichtblick and PlotJuggler open. Channels, all JSON with
// jsonschema schemas: /tf (foxglove.FrameTransform world -> base_link), /pose (foxglove.PoseInFrame),
// /scene (foxglove.SceneUpdate: obstacles, buildings, gates, airways, geofences, pads, the vehicle; once),
// /scene/moving (moving obstacles and traffic, each frame, when there are any), /assist/force (a
// foxglove.ArrowPrimitive in base_link: the capped eq 13 force), /command/pilot, /command/assist,
// /command/total (pavtrainer.Command), /frame (pavtrainer.Frame: every field of the session's frame,
// recordings/session/frame_fields.hpp), /haptics/cue (pavtrainer.HapticCue, when a haptic law was flown),
// /events (pavtrainer.Event) and /log (foxglove.Log, one per event), /cloud (foxglove.PointCloud, the sensed
// cloud in base_link: replay --mcap only). The scenario is the attachment scenario.json; the header's fields
// the metadata record "session". Times are simulated: log_time = tick * 1e9 / physics_hz ns, so the same
// session gives the same bytes.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "recordings/mcap/writer.hpp"
#include "recordings/session/session.hpp"
#include "trainer/session/runner.hpp"

namespace pav::recordings {
class AtomicFileWriter;
}

namespace pav::trainer {

struct McapOptions {
  mcap::Compression compression = mcap::Compression::kZstd;
  std::size_t chunk_size = 1 << 20;  // uncompressed bytes a chunk holds before it is closed
};

/// Writes one session as MCAP to a sink: construct with the header, then frames in order with each event
/// after the frame of its tick (and clouds, when with_clouds), then finish().
class SessionMcap {
 public:
  SessionMcap(mcap::Writer::Sink sink, const recordings::Session& header, const McapOptions& options,
              bool with_clouds = false);
  ~SessionMcap();
  SessionMcap(const SessionMcap&) = delete;
  SessionMcap& operator=(const SessionMcap&) = delete;

  void frame(const recordings::Frame& f);
  void event(const recordings::Event& e);
  /// The cloud the field saw at tick, body frame (base_link).
  void cloud(std::int64_t tick, const std::vector<Eigen::Vector3d>& points_B);
  /// The attachment, the metadata, the summary and the footer.
  void finish();

  std::uint64_t messages() const;
  std::uint32_t chunks() const;
  std::uint64_t bytes() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

struct McapExportResult {
  std::size_t frames = 0, events = 0;
  std::uint64_t messages = 0, bytes = 0;
  std::uint32_t chunks = 0;
};

/// Streams the session file at session_path into an MCAP file at mcap_path (written atomically): one frame
/// in memory at a time, the events read first so that they interleave with the frames by tick.
McapExportResult exportMcap(const std::string& session_path, const std::string& mcap_path,
                            const McapOptions& options);

/// `replay SESSION --mcap F.mcap`: a session component that writes the re-flight as MCAP as it flies, with
/// what the session file does not hold: the cloud the field saw (/cloud, foxglove.PointCloud in base_link) at
/// each sensor update (a fresh capture: every control tick for the points sensor at rate 0). The file
/// appears (atomically) at finish(); destroyed before it, nothing is left.
class McapRecorder : public SessionComponent {
 public:
  McapRecorder(const std::string& path, const recordings::Session& header, const McapOptions& options);
  ~McapRecorder() override;
  void afterControl(const TickContext& ctx, const TickData& data, recordings::Frame&, EventSink&) override;
  void onFrame(const recordings::Frame& f) override;
  void onEvent(const recordings::Event& e) override;
  void finish();
  std::uint64_t clouds() const { return clouds_; }
  std::uint64_t bytes() const;

 private:
  std::unique_ptr<recordings::AtomicFileWriter> file_;
  std::unique_ptr<SessionMcap> mcap_;
  std::vector<recordings::Event> pending_;
  std::vector<Eigen::Vector3d> cloud_;
  std::int64_t cloud_tick_ = -1;
  double last_age_s_ = 0.0;
  bool seen_reading_ = false;
  std::uint64_t clouds_ = 0;
};

/// Session log time in ns of a tick at physics_hz.
std::uint64_t tickNs(std::int64_t tick, int physics_hz);

}  // namespace pav::trainer
