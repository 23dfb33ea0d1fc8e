# pav_render: OSMesa (software GL) renders of the world, the scene a camera sees at time t, PNG heat maps and
# the flight plot (forces and inputs over time, Figs 7-9).
# GL and OSMesa only inside render.cpp, libpng only inside heatmap.cpp.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
add_library(pav_render render.cpp scene.cpp heatmap.cpp flight_plot.cpp overlay_plot.cpp camera_view.cpp)
target_include_directories(pav_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_render PUBLIC pav_world pav_avoidance pav_perception Eigen3::Eigen
                                 PRIVATE PNG::PNG PkgConfig::OSMESA pav_warnings)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")  # std::string + chains: GCC 12's false -Wrestrict (bug 105329)
  set_source_files_properties(overlay_plot.cpp PROPERTIES COMPILE_OPTIONS "-Wno-restrict")
endif()
