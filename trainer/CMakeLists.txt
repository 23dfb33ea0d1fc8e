# The trainer, one target per job, each depending only on the ones above it:
#   pav_world   -> pav_render -> pav_session -> pav_safety -> pavtrainer (cli)
add_subdirectory(world)
add_subdirectory(render)
add_subdirectory(session)
add_subdirectory(safety)
add_subdirectory(view)
add_subdirectory(cli)
