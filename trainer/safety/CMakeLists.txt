# pav_safety: the safety suite's encounters, flights through the one runner, statistics and reports
# (docs/safety.md). No I/O of its own: the CLI writes what it returns.
add_library(pav_safety encounters.cpp suite.cpp)
target_include_directories(pav_safety PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_safety PUBLIC pav_session PRIVATE pav_warnings)
