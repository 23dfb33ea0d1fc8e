// A session as a program runs it for a person: the crash-safe journal while it flies, Ctrl-C / SIGTERM ending
// it as "aborted", optional real-time pacing, the header stamped with version, commit, time and provenance,
// the finished session written atomically. `fly`, `experiment`, a batch cell and tests call this one
// function.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "input/pilot.hpp"
#include "recordings/session/session.hpp"
#include "trainer/session/lesson.hpp"
#include "trainer/session/runner.hpp"

namespace pav::trainer {

/// Provenance written into the header of every session this program makes.
struct SessionStamp {
  std::string scenario_path, participant, condition;
  std::string replay_of;                        // replay --set: the session re-flown
  std::vector<std::string> overrides;           // the --set key=value applied
  std::optional<recordings::StudyStamp> study;  // a batch cell's (docs/studies.md)
};

/// Version, commit (of the binary that runs), creation time (UTC, the only wall-clock value) and provenance.
void stamp(recordings::Session& session, const SessionStamp& stamp, const std::string& created_utc);

/// The current time as ISO 8601 UTC, for the header only (never inside the simulation). SOURCE_DATE_EPOCH
/// (the reproducible-builds convention: seconds since 1970) set to an integer fixes it, so two runs of the
/// same configuration give the same bytes (the batch tests compare a scheduler's sessions with --jobs 2's).
std::string utcNow();

struct RecordedRequest {
  recordings::Scenario scenario;  // resolved: files read, overrides and command-line choices applied
  input::Pilot* pilot = nullptr;  // nullptr: the Section VI tripod (nobody flies)
  std::string record_path;  // empty: nothing is written; else the session, its journal beside it meanwhile
  SessionStamp stamp;
  std::optional<double> pace;  // wall-clock pacing at this multiple of real time; none: as fast as possible
  bool handle_signals = true;  // SIGINT / SIGTERM end the session as aborted
  std::vector<SessionComponent*> components;  // after the journal and before the pacer (haptics, view, ...)
  WorldComponents world_components;           // after those: the live view, the video (they draw the world)
  // The result's session holds its frames (a plot, a test). Off: it holds the header, events and summary
  // only, and memory does not grow with the session's length; the frames are on disk (the journal, then the
  // session file assembled from it).
  bool keep_frames = false;
  // Replace an existing session at record_path and discard a journal left there by a crash. Without it both
  // refuse the run (ConfigError naming the path) before anything flies: the file policy of
  // recordings/session/output_policy.hpp holds for every caller, not just the command line.
  bool overwrite = false;
  bool end_on_collision = false;  // the first impact ends the session as "crashed" (fly --end-on-collision)
  std::string what_if;            // with stamp.overrides: "closed_loop" | "open_loop" (Session::what_if)
  // Written into the header as given (trainer::recordPilotProvenance fills them for a pilot script).
  std::string pilot_script_path, pilot_script_json;
  std::optional<input::OperatorParams> participant_model;
  // The lesson flown (fly --lesson): one of components too; its file and JSON go into the header, its result
  // into the summary.
  const LessonCheck* lesson = nullptr;
};

struct RecordedResult {
  recordings::Session session;
  std::size_t frames = 0;  // frames flown (and recorded), whether or not session.frames holds them
  int signal = 0;          // the signal that ended it, 0 if none
  std::int64_t pace_overruns = 0;
  double pace_max_lag_s = 0.0;
};

/// Flies (or, without a pilot, runs the experiment of) the request's scenario with its sensor and world, as
/// above. Throws ConfigError for a bad request before anything is written.
RecordedResult runRecorded(const RecordedRequest& request);

}  // namespace pav::trainer
