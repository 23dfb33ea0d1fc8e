# pav_render: everything drawn. gl/: OSMesa (software GL) renders of the world, the scene a camera sees at
# time t, and the GL drawing a person's view puts over it (gl/overlay.hpp: the airspace, the vehicle, the HUD's
# shapes). charts/: figures as PNG: line and image plots (OpenCV imgproc, only in charts/line_plot.cpp), the
# flight, command, trajectory and overlay figures, heat maps (libpng only in charts/heatmap.cpp) and the colour
# maps. GL and OSMesa only in gl/*.cpp.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
add_library(pav_render gl/render.cpp gl/scene.cpp gl/overlay.cpp charts/line_plot.cpp charts/colour_map.cpp
                       charts/trajectory_canvas.cpp charts/heatmap.cpp charts/flight_plot.cpp
                       charts/overlay_plot.cpp camera_view.cpp)
target_include_directories(pav_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_render PUBLIC pav_world pav_avoidance Eigen3::Eigen
                                 PRIVATE PNG::PNG PkgConfig::OSMESA opencv_core opencv_imgproc pav_warnings)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")  # std::string + chains: GCC 12's false -Wrestrict (bug 105329)
  set_source_files_properties(charts/overlay_plot.cpp PROPERTIES COMPILE_OPTIONS "-Wno-restrict")
endif()
