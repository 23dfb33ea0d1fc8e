# recordings/ split by job: old include path -> new include path. Apply to new code with
#   git grep -lz 'recordings/' -- '*.cpp' '*.hpp' | xargs -0 sed -i -E -f scripts/recordings_paths.sed
# Moves that are not one to one (add the second include where the code uses what moved):
#   scenario.hpp: loadScenario, applyOverrides, scenarioJson, assistModeName, validate -> recordings/json/scenario_file.hpp
#   airspace.hpp: geometry (corridorFix, airspaceFix, gateCrossing, geofenceDepth, padAt, gatesInOrder, headings)
#                 -> recordings/scenario/airspace_geometry.hpp; AirspaceMetrics, computeAirspaceMetrics, PadTracker,
#                 PadEvent -> recordings/analysis/airspace_metrics.hpp (which includes the geometry; mapped below)
#   session_io.hpp: Journal, readJournal -> recordings/session/journal.hpp; readSession(path) (whole, summary
#                 recomputed), recoverJournal, recoverJournalTo -> recordings/analysis/session_read.hpp; the
#                 streaming readSession(path, visitor) and writeSessionFromJournal stay in session_io.hpp
#   experiment.hpp: the same types and functions (Experiment, loadExperiment, StudyFolder ...) in study_file.hpp
#   json_read.hpp: detail:: helpers, private to recordings/ (trainer/ uses pilot_script.hpp's pilotScriptText)
s#recordings/scenario\.hpp#recordings/scenario/scenario.hpp#g
s#recordings/urban\.hpp#recordings/scenario/urban.hpp#g
s#recordings/polygon\.(hpp|cpp)#recordings/scenario/polygon.\1#g
s#recordings/traffic_path\.(hpp|cpp)#recordings/scenario/traffic_path.\1#g
s#recordings/config_error\.hpp#recordings/scenario/config_error.hpp#g
s#recordings/airspace\.hpp#recordings/analysis/airspace_metrics.hpp#g
s#recordings/airspace\.cpp#recordings/scenario/airspace_geometry.cpp#g
s#recordings/scenario\.cpp#recordings/json/scenario_file.cpp#g
s#recordings/(json_read|params_json|sensor_json|urban_json)\.(hpp|cpp)#recordings/json/detail/\1.\2#g
s#recordings/haptics_json\.cpp#recordings/json/detail/haptics_json.cpp#g
s#recordings/session_json\.hpp#recordings/json/detail/session_json.hpp#g
s#recordings/(json_flat|field_case|pilot_script)\.(hpp|cpp)#recordings/json/\1.\2#g
s#recordings/experiment\.(hpp|cpp)#recordings/json/study_file.\1#g
s#recordings/(session|session_io|atomic_file|output_policy)\.(hpp|cpp)#recordings/session/\1.\2#g
s#recordings/(frame_fields|csv)\.hpp#recordings/session/\1.hpp#g
s#recordings/(metrics|running_summary|debrief|analysis|progress|lesson)\.(hpp|cpp)#recordings/analysis/\1.\2#g
