# recordings/: the session's data, one target per job (docs/architecture.md, checked by
# tests/structure/include_rules_test.cpp), each depending only on the ones above it:
#   pav_scenario (types, geometry) -> pav_formats (JSON files) -> pav_record (session files) -> pav_analysis
add_subdirectory(scenario)
add_subdirectory(json)
add_subdirectory(session)
add_subdirectory(analysis)
add_subdirectory(mcap)
