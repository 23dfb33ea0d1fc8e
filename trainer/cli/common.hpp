// What the subcommands of pavtrainer share: output checks, the summary print-out, command-line choices
// applied to a scenario. Each subcommand lives in its own file and registers itself with add*Command.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "recordings/analysis/lesson.hpp"
#include "recordings/scenario/scenario.hpp"
#include "recordings/session/output_policy.hpp"
#include "recordings/session/session.hpp"

namespace pav::cli {

/// A subcommand: its CLI11 node and what runs when it was chosen (returns the exit status).
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command addFlyCommand(CLI::App& app);
Command addDevicesCommand(CLI::App& app);
Command addReplayCommand(CLI::App& app);
Command addRecoverCommand(CLI::App& app);
Command addAnalyzeCommand(CLI::App& app);
Command addExportCommand(CLI::App& app);
Command addExperimentCommand(CLI::App& app);
Command addFieldCommand(CLI::App& app);
Command addPlotCommand(CLI::App& app);
Command addHapticsCommand(CLI::App& app);
Command addSafetyCommand(CLI::App& app);
Command addViewCommand(CLI::App& app);       // a look at a city
Command addScenariosCommand(CLI::App& app);  // the built-ins
Command addBatchCommand(CLI::App& app);      // studies (docs/studies.md)
Command addSweepCommand(CLI::App& app);      // a grid of what-ifs (docs/sweep.md)

/// Runs `pavtrainer fly ARGS...` (args[0] == "fly") in this process through fly's own parser and function:
/// what a batch cell is. Its summary into *summary when given. Returns fly's exit status.
int runFlyCommandLine(const std::vector<std::string>& args, recordings::Summary* summary = nullptr);
Command addReportCommand(CLI::App& app);    // the HTML report
Command addLessonsCommand(CLI::App& app);   // the course
Command addProgressCommand(CLI::App& app);  // a trainee's progress

/// fly --lesson NAME|FILE: the lesson, its scenario and the pilot that passes it (lessons.cpp).
struct LessonPlan {
  recordings::LessonSpec spec;
  std::string scenario, pilot;
};
LessonPlan planLesson(const std::string& arg);

/// The debrief after a fly session: post-flight statistics and the lesson's result (docs/lessons.md).
void printDebrief(const recordings::Session& session);

/// The file policy (recordings/session/output_policy.hpp) before any work: inputs must be regular files;
/// outputs must not be an input, a device or an existing session (unless overwrite). A long run never ends in
/// a lost result.
void checkFiles(const std::vector<std::pair<std::string, std::string>>& inputs,
                const std::vector<recordings::OutputFile>& outputs, bool overwrite = false);

/// --sensor stereo|depth|points on the scenario (empty keeps the scenario's). A camera named on a scenario
/// whose sensor has no rate gets the camera's usual 20 Hz (the VI-Sensor), not a capture every control tick.
void applySensor(recordings::Scenario& scenario, const std::string& sensor);

/// --duration (simulated seconds, > 0) on the scenario.
void applyDuration(recordings::Scenario& scenario, const std::optional<double>& duration_s);

/// The mapping database shipped with the data (installed, or the source tree's assets/), then the user's
/// files (later lines override earlier ones).
std::vector<std::string> mappingFiles(const std::vector<std::string>& user);

/// The session's summary as the main job prints it. n_frames: the frames flown when the session does not
/// hold them (a recording streams them to disk); by default session.frames.size().
void printSummary(const recordings::Session& session, const std::string& record,
                  std::optional<std::size_t> n_frames = std::nullopt);

/// "1.234 m", or "n/a" when undefined.
std::string fmt(const std::optional<double>& v, const char* unit);

}  // namespace pav::cli
