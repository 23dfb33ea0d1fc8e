// A study (pavtrainer batch, docs/studies.md): an experiment file expanded into cells, each one `pavtrainer
// fly` command line run inside the results folder; or the safety suite's encounters x conditions as cells.
// Cell i depends only on the experiment and i, so any scheduler may run any cell anywhere, in any order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "recordings/json/study_file.hpp"

namespace pav::study {

/// The most cells one experiment may have (loadStudy refuses more, exit 2).
inline constexpr std::size_t kMaxCells = 1000000;

/// The conditions' order of every participant: row p % rows of the design. "williams": a Williams square
/// (each condition follows each other equally often; n odd: the n rows and their mirror images, 2n rows);
/// "latin": the cyclic Latin square (n rows); "fixed": the listed order (1 row). Rows hold condition indices.
std::vector<std::vector<std::size_t>> conditionOrders(std::size_t n, const std::string& design);

/// How an experiment cell's session is written: zstd-compressed (the default of batch), or plain JSON (batch
/// --plain). Readers take either, whatever the study was begun with.
enum class CellFormat { kZstd, kPlain };

struct Cell {
  std::size_t index = 0;
  // scenario: the task, an index into the experiment's scenarios then its lessons (tasks())
  std::size_t participant = 0, position = 0, condition = 0, scenario = 0, seed_index = 0;
  std::uint64_t seed = 0;              // the world seed (fly --seed)
  std::uint64_t participant_seed = 0;  // fly --participant-seed: the participant's seed + the world seed
  std::string participant_id, condition_name, scenario_name, scenario_path;
  // A lesson cell: the lesson as the experiment lists it and its file (absolute); scenario_name and
  // scenario_path are then the lesson's scenario. Empty for a scenario cell.
  std::string lesson, lesson_path;
  std::string pilot_file;             // relative to the results folder: pilots/ID.json
  std::string pilot_script;           // its content
  std::string session;                // relative to the results folder: sessions/cell-NNNNNN.json[.zst]
  std::vector<std::string> fly_args;  // "fly" ... without --record and --study (what the hash covers)
  // FNV-1a-64 of fly_args, the scenario file's and the pilot script's bytes (and the lesson file's)
  std::string config_hash;
};

/// An experiment with its file names resolved (scenarios and scripts: built-in names, or paths relative to
/// the experiment's folder, made absolute), every cell's scenario checked to load with its overrides.
/// Throws recordings::ConfigError naming the experiment file and field.
struct Study {
  recordings::Experiment experiment;
  std::vector<std::string> scenario_paths;                           // absolute
  std::vector<std::string> lesson_paths;                             // absolute, per lesson
  std::vector<std::string> lesson_scenarios, lesson_scenario_paths;  // per lesson: its scenario, as it says
                                                                     // and resolved
  std::vector<std::string> pilot_scripts;  // per participant: the generated script's text
  std::vector<std::vector<std::size_t>> orders;
  CellFormat format = CellFormat::kZstd;  // how the cells' sessions are written (not in the config hash)
  std::size_t tasks() const { return scenario_paths.size() + lesson_paths.size(); }
  std::size_t cellCount() const;
  Cell cell(std::size_t index) const;
};
Study loadStudy(const std::string& experiment_path, const std::string& schema_path);

/// The whole fly command line of a cell, run with the results folder as the working directory: fly_args,
/// then --record SESSION --study NAME:EXPERIMENT_HASH:CELL:CONFIG_HASH.
std::vector<std::string> flyCommandLine(const Study& study, const Cell& cell);

/// A file's bytes (empty when it cannot be read).
std::string fileBytes(const std::string& path);

/// A command-line integer in [0, 2^64-1], read strictly (CLI11 would take "-1" as 2^64-1 and "1e3" as 1000):
/// recordings::ConfigError naming the option (or the variable it came from) otherwise.
std::uint64_t parseUnsigned(const std::string& option, const std::string& text);

/// One word for a POSIX shell (bash, sh, dash): s in single quotes, each ' written as '\'' — any bytes but
/// NUL come back as they were, nothing inside is expanded.
std::string shellQuote(const std::string& s);

/// A path for an #SBATCH line, as sbatch reads them: in double quotes (spaces, ' and # stay in the value), %
/// doubled (its filename patterns); std::nullopt when s holds a control character (a newline would end the
/// line: what follows would be a line of the script), a double quote or a backslash.
std::optional<std::string> sbatchQuote(const std::string& s);

/// What a results folder's cells hold: an experiment's sessions, or the safety suite's result lines.
enum class StudyKind { kExperiment, kSafety };

/// A cell's result, relative to the results folder: sessions/cell-000012.json.zst (an experiment cell's
/// session; sessions/cell-000012.json in CellFormat::kPlain), safety/cell-000012.txt (a safety cell's config
/// hash and result line). The one place the layout is written: batch, analyze DIR and report DIR find the
/// cells through it (existingCellPath).
std::string cellPath(StudyKind kind, std::size_t index, CellFormat format = CellFormat::kZstd);

/// The cell's result as the results folder dir holds it: an experiment cell's session in either format (the
/// one in `format` when both are there), else cellPath(kind, index, format), which is not there yet.
std::string existingCellPath(const std::string& dir, StudyKind kind, std::size_t index,
                             CellFormat format = CellFormat::kZstd);

/// The safety suite as a study: cell i is encounter i / conditions, condition i % conditions.
struct SafetyStudy {
  std::size_t count = 1000;
  std::uint64_t seed = 1;
  std::string mode = "both";
  bool ablation = false;
  std::vector<std::string> overrides;
  // Who flies (safety::conditions): careless, participants or both; participants: the operator script whose
  // simulated participants fly the "op:" conditions.
  std::string pilot = "careless", participants;
  // {"ablation":..,"count":..,"mode":..,["participants":..,"pilot":..,]"seed":..,"set":[..]}: the pilot and
  // its script only when not careless (a careless suite's hash is the one it always had).
  std::string canonical() const;
  std::string hash() const;
};

}  // namespace pav::study
