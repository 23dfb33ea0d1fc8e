#include "input/scripted_pilot.hpp"

#include <stdexcept>

#include "input/noise.hpp"

namespace pav::input {

OperatorParams resolveParticipant(const ScriptSpec& spec, const std::string& participant,
                                  std::uint64_t seed_source) {
  if (!spec.human) {
    throw std::invalid_argument("--participant = " + participant + ": the script \"" + spec.name +
                                "\" has no participants (it is not an operator script)");
  }
  if (spec.participants.empty())
    throw std::invalid_argument("participants = []: needs at least one participant");
  std::size_t pick = 0;
  if (!participant.empty()) {
    pick = spec.participants.size();
    for (std::size_t i = 0; i < spec.participants.size(); ++i) {
      if (spec.participants[i].id == participant) pick = i;
    }
    if (pick == spec.participants.size() &&
        participant.find_first_not_of("0123456789") == std::string::npos && participant.size() < 9) {
      pick = std::stoul(participant);
    }
    if (pick >= spec.participants.size()) {
      std::string ids;
      for (const auto& p : spec.participants) ids += (ids.empty() ? "" : ", ") + p.id;
      throw std::invalid_argument("--participant = " + participant + ": no such participant (ids: " + ids +
                                  "; or an index below " + std::to_string(spec.participants.size()) + ")");
    }
  }
  OperatorParams p = spec.participants[pick];
  if (p.seed == 0) p.seed = participantSeed(seed_source, p.id);  // by id: the list's order does not matter
  return p;
}

std::unique_ptr<Pilot> makeScriptedPilot(const ScriptSpec& spec, const vehicle::VehicleModel& model,
                                         const std::string& participant, std::uint64_t session_seed) {
  std::unique_ptr<Pilot> task;
  switch (spec.task) {
    case ScriptTask::kTimeline:
      task = std::make_unique<TimelinePilot>(spec.timeline, model);
      break;
    case ScriptTask::kAutopilot:
      task = std::make_unique<Autopilot>(spec.autopilot, model);
      break;
    case ScriptTask::kCareless:
      task = std::make_unique<CarelessPilot>(spec.careless, model);
      break;
  }
  if (!spec.human) {
    if (!participant.empty()) {
      throw std::invalid_argument("--participant = " + participant + ": the script \"" + spec.name +
                                  "\" has no participants (it is not an operator script)");
    }
    return task;
  }
  const OperatorParams p = resolveParticipant(spec, participant, session_seed);
  return std::make_unique<HumanOperatorPilot>(std::move(task), p, model);
}

}  // namespace pav::input
