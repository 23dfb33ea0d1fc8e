# pav_view: a person's view of a session: the live SDL window (fly --view), the HUD, and the debrief video
# (fly/replay --video, H.264 through ffmpeg). The scene is drawn by pav_render's OSMesa renderer in colour;
# SDL, SDL_ttf and GL stay inside this target's .cpp files.
find_package(SDL2 2.24 REQUIRED)
pkg_check_modules(SDL2_TTF REQUIRED IMPORTED_TARGET SDL2_ttf)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
add_library(pav_view hud.cpp view_renderer.cpp live_view.cpp video.cpp)
target_include_directories(pav_view PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_view PUBLIC pav_session pav_render pav_input Eigen3::Eigen
                               PRIVATE SDL2::SDL2 PkgConfig::SDL2_TTF PkgConfig::OSMESA pav_warnings)
