# pavtrainer: the thin command line, one file per subcommand, the shared options declared once (options.cpp);
# what a command does lives in the libraries (batch and safety: pav_study). CLI11 only here.
add_executable(pavtrainer main.cpp options.cpp fly.cpp replay.cpp field.cpp analyze.cpp experiment.cpp common.cpp
                          plot.cpp haptics.cpp safety.cpp view.cpp scenarios.cpp batch.cpp sweep.cpp report.cpp lessons.cpp)
target_link_libraries(pavtrainer PRIVATE pav_session pav_safety pav_study pav_report pav_export pav_view CLI11::CLI11 pav_warnings)
# build/trainer/pavtrainer, where the README, the scripts and users' habits look for it.
set_target_properties(pavtrainer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/trainer)
