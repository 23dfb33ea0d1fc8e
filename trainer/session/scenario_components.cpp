#include "trainer/session/scenario_components.hpp"

#include "trainer/session/airspace_monitor.hpp"
#include "trainer/session/assist.hpp"

namespace pav::trainer {
namespace {

/// The wind that acts on the body over the next step, in every frame of a scenario with wind.
class WindFields final : public SessionComponent {
 public:
  explicit WindFields(const Plant& plant) : plant_(plant) {}
  void afterControl(const TickContext&, const TickData&, recordings::Frame& f, EventSink&) override {
    const auto w = plant_.windNow();
    if (!w) return;
    f.extra.push_back({"wind.x", w->x()});
    f.extra.push_back({"wind.y", w->y()});
    f.extra.push_back({"wind.z", w->z()});
  }

 private:
  const Plant& plant_;
};

}  // namespace

ScenarioComponents scenarioComponents(const recordings::Scenario& sc, const World& world,
                                      const Plant& plant) {
  ScenarioComponents out;
  out.assist = makeAssist(sc, world);
  if (plant.windNow()) out.components.push_back(std::make_unique<WindFields>(plant));
  if (hasAirspace(sc)) out.components.push_back(std::make_unique<AirspaceMonitor>(sc, world));
  return out;
}

}  // namespace pav::trainer
