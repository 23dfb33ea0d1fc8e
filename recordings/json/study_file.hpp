// Experiment files (pavtrainer batch, docs/studies.md): conditions x scenarios or lessons x participants x
// seeds, read,
// validated against assets/schema/experiment-v1.schema.json (valijson) and checked for what a schema cannot
// say. The file format only: resolving names, expanding cells and flying them is trainer/study's.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace pav::recordings {

struct ExperimentCondition {
  std::string name;              // the session's condition label
  bool assist = true;            // false: fly --no-assist
  std::string haptics = "off";   // off | force | stiffness | vibration (fly --haptics)
  std::vector<std::string> set;  // fly --set KEY=VALUE, after the experiment's own
};

struct ExperimentParticipant {
  std::string id;          // the session's participant id
  std::string script;      // an operator pilot script: a built-in name (assets/pilots) or a path
  std::string model;       // which of the script's participants this one is (empty: the script's only one)
  std::uint64_t seed = 0;  // their own seed (default: FNV-1a of the id); docs/studies.md
  std::map<std::string, double> params;  // the model's gains and delays replaced (reaction_delay, gain, ...)
};

struct Experiment {
  std::string path;  // as given
  std::string name, description;
  std::string hash;       // 16 hex digits: FNV-1a-64 of canonical
  std::string canonical;  // the file's JSON re-serialised (keys sorted, no spaces)
  std::optional<double> duration_s;
  std::string sensor;              // empty: each scenario's
  std::vector<std::string> set;    // for every cell, before the condition's
  std::string order = "williams";  // williams | latin | fixed
  // The NASA-TLX (fly --tlx): "" none, raw or weighted; asked after every session, or after each block (the
  // last of a participant's sessions in a condition: its tasks x seeds).
  std::string tlx, tlx_after = "session";
  // SAGAT freeze probes in every session (its "sagat" block): fly's --sagat and --sagat-queries; "" none.
  std::string sagat, sagat_queries;
  std::vector<ExperimentCondition> conditions;
  std::vector<std::string> scenarios;  // as written: built-in names or paths (relative to the file's folder)
  std::vector<std::string> lessons;    // the same for lessons (fly --lesson); scenarios then lessons are the
                                       // experiment's tasks, at least one of either
  std::vector<ExperimentParticipant> participants;
  std::vector<std::uint64_t> seeds = {1};
};

/// Reads and validates an experiment file against the JSON Schema at schema_path (valijson), then the rules
/// the schema cannot state (unique names, a model given where the script has several). Throws ConfigError
/// naming the file, the field (conditions[1].assist) and the value.
Experiment loadExperiment(const std::string& path, const std::string& schema_path);

/// FNV-1a-64 of bytes, as 16 lower-case hex digits.
std::string fnv1a64Hex(const std::string& bytes);
std::uint64_t fnv1a64(const std::string& bytes);

/// The pilot script of one participant: the operator script at script_path with only its participant
/// `model` (the first when empty), renamed `id`, with params replacing its values. JSON text (sorted keys),
/// deterministic. Throws ConfigError (naming where) for a script that is not an operator script or has no
/// such participant.
std::string participantScript(const std::string& script_path, const std::string& model, const std::string& id,
                              const std::map<std::string, double>& params, const std::string& where);

/// What a results folder's study.json says (docs/studies.md). Throws ConfigError naming the file when the
/// folder has none or it is not a study file.
struct StudyFolder {
  std::string kind, name, experiment_hash;
  std::string experiment_path;  // where the experiment file was (informative; "--suite safety")
  std::size_t cells = 0;
  // kind "safety": the suite's parameters
  std::size_t count = 0;
  std::uint64_t seed = 0;
  std::string mode;
  bool ablation = false;
  std::vector<std::string> set;
  std::string pilot = "careless", participants;  // who flies (safety::conditions' pilot) and their script
  // kind "experiment": the conditions' names in the experiment's order (its `conditions[]`)
  std::vector<std::string> conditions;
};
StudyFolder readStudyFolder(const std::string& dir);
/// What pavtrainer batch writes into a results folder's study.json.
struct StudyFileContent {
  std::string kind, name, experiment_hash, experiment_path, created_utc;
  std::string experiment_canonical;  // JSON text: the experiment re-serialised (Experiment::canonical)
  std::size_t cells = 0;
};
/// study.json's text: written by the JSON library, so any path (quotes, backslashes, tabs, newlines) reads
/// back as it was. Throws ConfigError naming experiment_path when a string is not UTF-8 (JSON cannot hold
/// it: nothing is written).
std::string studyFileJson(const StudyFileContent& content);

/// Whether dir holds a study.json (a results folder).
bool isStudyFolder(const std::string& dir);

}  // namespace pav::recordings
