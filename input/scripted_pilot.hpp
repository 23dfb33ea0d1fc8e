// A scripted pilot as a pilot script describes it (assets/pilots/*.json,
// read by recordings/json/pilot_script.hpp): a task (timeline, autopilot or
// careless pilot), optionally flown through the human-operator model by one
// of a list of simulated participants.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "input/autopilot.hpp"
#include "input/human_operator.hpp"
#include "input/timeline_pilot.hpp"

namespace pav::input {

enum class ScriptTask { kTimeline, kAutopilot, kCareless };

struct ScriptSpec {
  std::string name;
  ScriptTask task = ScriptTask::kAutopilot;
  TimelineParams timeline;    // task kTimeline
  AutopilotParams autopilot;  // task kAutopilot
  CarelessParams careless;    // task kCareless
  bool human = false;         // true ("type": "operator"): the task flown through the operator model
  std::vector<OperatorParams> participants;  // human only, at least one
};

/// A participant's own seed: core::mixSeed of the seed source and the FNV-1a hash of the participant's id, so
/// the same person keeps the same stream whatever the order of the script's list (docs/input.md).
std::uint64_t participantSeed(std::uint64_t seed, const std::string& id);

/// The participant an operator script is flown with: participant is an id from the list or an index into
/// it (empty: the first); a seed 0 becomes participantSeed(seed_source, id). Throws std::invalid_argument
/// for an unknown participant, or for a participant given to a script without participants.
OperatorParams resolveParticipant(const ScriptSpec& spec, const std::string& participant,
                                  std::uint64_t seed_source);

/// Builds the script's pilot. participant (human only): an id from the list or an index into it; empty
/// picks the first. A participant's seed 0 becomes participantSeed(session_seed, its id). Throws
/// std::invalid_argument for an unknown participant or bad parameters.
std::unique_ptr<Pilot> makeScriptedPilot(const ScriptSpec& spec, const vehicle::VehicleModel& model,
                                         const std::string& participant, std::uint64_t session_seed);

}  // namespace pav::input
