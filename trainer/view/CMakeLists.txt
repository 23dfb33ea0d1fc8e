# pav_view: a person's view of a session: the live SDL window (fly --view), the HUD, and the debrief video
# (fly/replay --video, H.264 through ffmpeg). The view composes: pav_render draws the scene (its OSMesa
# renderer in colour) and the shapes over it (trainer/render/gl/overlay.hpp); here what to draw where (the
# HUD's panels, the airspace and the vehicle in the scene) and the text (SDL_ttf). SDL and SDL_ttf stay inside
# this target's .cpp files; no GL here.
find_package(SDL2 2.24 REQUIRED)
pkg_check_modules(SDL2_TTF REQUIRED IMPORTED_TARGET SDL2_ttf)
add_library(pav_view hud.cpp hud_text.cpp hud_draw.cpp scene_marks.cpp view_renderer.cpp live_view.cpp video.cpp
                     questionnaire.cpp sagat_page.cpp)
target_include_directories(pav_view PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_view PUBLIC pav_session pav_render pav_input Eigen3::Eigen
                               PRIVATE SDL2::SDL2 PkgConfig::SDL2_TTF pav_warnings)
