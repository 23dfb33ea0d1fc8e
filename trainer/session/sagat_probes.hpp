// SAGAT freeze probes in a flight (recordings/session/sagat.hpp, docs/studies.md "Awareness probes"): at the
// first control tick at or after each probe time, before the sensor is read, the component computes the
// truth of every query from the world at that tick and asks its answerer; the answerer may take as long as
// it likes (a person in the window), because no simulated time passes meanwhile: the tick goes on only when
// it returns. The flight is the same, frame for frame, with or without probes. Each probe is recorded as a
// `sagat_probe` event; the answers are the session's "sagat" block (written after the flight).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "recordings/analysis/sagat_model.hpp"
#include "recordings/session/sagat.hpp"
#include "trainer/session/component.hpp"

namespace pav::trainer {

/// What a probe asks of its answerer.
struct SagatAsk {
  int index = 0, count = 0;  // probe index (0-based) and how many the session has
  double t_s = 0.0;          // the frozen time
  std::vector<recordings::SagatQuery> queries;
  // The truth, query by query. A person's answerer (the window) never reads it; the simulated participant's
  // model answers from it.
  std::vector<recordings::SagatTruth> truth;
  // What the model's awareness depends on (docs/studies.md): the assist's share of the command over the last
  // 5 s, in [0, 1], and the speed at the probe (m/s).
  double recent_assist_share = 0.0, speed_mps = 0.0;
};

/// Who answers: the window (a person), or the simulated participant's model.
class SagatAnswerer {
 public:
  virtual ~SagatAnswerer() = default;
  /// One answer per query, in order (a shorter list: the rest "don't know"). None: the probe was not
  /// answered (the window closed): its items are recorded as "don't know".
  virtual std::optional<std::vector<recordings::SagatAnswer>> answer(const SagatAsk& ask) = 0;
  /// "window" or "model": the block's source.
  virtual std::string source() const = 0;
};

/// The truth of one query for a vehicle at p_W with yaw (rad, about z, counter-clockwise from +x) at time t:
/// the nearest obstacle surface (the scenario's obstacles and the city's buildings, exact), the nearest
/// traffic PAV active then (its centre), the next gate (its centre; next_gate is the order of the next one to
/// fly, 1-based, as the HUD counts it), the height above the ground (z). Bearings clockwise from the nose,
/// from above; none above kSagatMaxElevation_deg.
recordings::SagatTruth sagatTruth(recordings::SagatQuery query, const World& world,
                                  const recordings::Scenario& scenario, double t_s,
                                  const Eigen::Vector3d& p_W, double yaw_rad, std::int64_t next_gate);

/// The queries that apply to a scenario: obstacle and altitude always, traffic when it has traffic, gate
/// when it has gates; plan.queries (when given) filtered to those.
std::vector<recordings::SagatQuery> sagatQueriesFor(const recordings::SagatPlan& plan,
                                                    const recordings::Scenario& scenario, const World& world);

class SagatProbes final : public SessionComponent {
 public:
  /// times_s: sagatTimes(plan, seed). The scenario, world and answerer must outlive the component.
  SagatProbes(std::vector<double> times_s, std::vector<recordings::SagatQuery> queries,
              const recordings::Scenario& scenario, const World& world, SagatAnswerer& answerer);
  void beforeControl(const TickContext& ctx) override;
  void afterControl(const TickContext& ctx, const TickData& d, recordings::Frame& f,
                    EventSink& events) override;
  void onEvent(const recordings::Event& e) override;
  /// The probes asked so far (the session's block).
  const recordings::Sagat& result() const { return sagat_; }

 private:
  std::vector<double> times_;
  std::vector<recordings::SagatQuery> queries_;
  const recordings::Scenario& scenario_;
  const World& world_;
  SagatAnswerer& answerer_;
  recordings::Sagat sagat_;
  std::size_t next_ = 0;        // the next probe time
  std::size_t unreported_ = 0;  // probes asked at this tick, not yet recorded as events
  std::int64_t next_gate_ = 1;
  // The last 5 s of frames: |assist| and |pilot| (roll + pitch), a ring (the model's recent assist share).
  std::vector<std::pair<double, double>> window_;
  std::size_t ring_at_ = 0;
};

/// The event a probe is recorded as (sagat_probe), k its index (0-based): "probe 1 at 10.00 s: 2 of 4 right
/// (obstacle wrong, traffic right, gate wrong, altitude right)".
std::string sagatProbeDetail(std::size_t k, const recordings::SagatProbe& probe);

/// A replay of the same flight: the recorded probes' events again at their ticks (nobody is asked; the
/// session keeps the recorded answers).
class RecordedSagat final : public SessionComponent {
 public:
  explicit RecordedSagat(const recordings::Sagat& sagat) : sagat_(sagat) {}
  void afterControl(const TickContext& ctx, const TickData& d, recordings::Frame& f,
                    EventSink& events) override;

 private:
  recordings::Sagat sagat_;
  std::size_t next_ = 0;
};

/// The simulated participant answers (recordings/analysis/sagat_model.hpp): source "model".
class ModelSagatAnswerer final : public SagatAnswerer {
 public:
  explicit ModelSagatAnswerer(recordings::SagatModelInput input);
  std::optional<std::vector<recordings::SagatAnswer>> answer(const SagatAsk& ask) override;
  std::string source() const override { return "model"; }

 private:
  recordings::SagatModelInput input_;
};

}  // namespace pav::trainer
