# pav_export: a session as MCAP with Foxglove's schemas (docs/mcap.md), for Foxglove, Lichtblick, PlotJuggler.
# The scene comes from the compiled world (pav_world), the bytes from pav_mcap.
add_library(pav_export mcap_export.cpp foxglove.cpp)
target_include_directories(pav_export PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_export PUBLIC pav_mcap pav_world pav_record pav_session Eigen3::Eigen PRIVATE pav_warnings)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")  # std::string + chains: GCC 12's false -Wrestrict (bug 105329)
  set_source_files_properties(mcap_export.cpp foxglove.cpp PROPERTIES COMPILE_OPTIONS "-Wno-restrict")
endif()
