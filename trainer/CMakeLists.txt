# The trainer, one target per job, each depending only on the ones above it:
#   pav_world   -> pav_render -> pav_session -> pav_safety -> pav_study, pav_report -> pavtrainer (cli)
add_subdirectory(world)
add_subdirectory(render)
add_subdirectory(session)
add_subdirectory(safety)
add_subdirectory(study)
add_subdirectory(report)
add_subdirectory(cli)
