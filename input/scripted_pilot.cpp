#include "input/scripted_pilot.hpp"

#include <stdexcept>

#include "core/check.hpp"
#include "core/random.hpp"

namespace pav::input {

std::uint64_t participantSeed(std::uint64_t seed, const std::string& id) {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a 64
  for (unsigned char c : id) h = (h ^ c) * 0x100000001b3ull;
  return core::mixSeed(seed, h);
}

OperatorParams resolveParticipant(const ScriptSpec& spec, const std::string& participant,
                                  std::uint64_t seed_source) {
  if (!spec.human) {
    core::rejectField("--participant", participant,
                      "the script \"" + spec.name + "\" has no participants (it is not an operator script)");
  }
  if (spec.participants.empty()) core::rejectField("participants", "[]", "needs at least one participant");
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
      core::rejectField("--participant", participant,
                        "no such participant (ids: " + ids + "; or an index below " +
                            std::to_string(spec.participants.size()) + ")");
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
      core::rejectField(
          "--participant", participant,
          "the script \"" + spec.name + "\" has no participants (it is not an operator script)");
    }
    return task;
  }
  const OperatorParams p = resolveParticipant(spec, participant, session_seed);
  return std::make_unique<HumanOperatorPilot>(std::move(task), p, model);
}

}  // namespace pav::input
