# pav_record: the session: its types (frames, events, summary), the streaming writer, the SAX reader, the
# crash-safe journal, atomic writes and the output policy (docs/session-format.md). No analysis: a summary is
# computed by pav_analysis and handed in. Its .cpp files read and write the JSON session format (nlohmann),
# plain or zstd-compressed (Debian's libzstd-dev, only in compressed_file.cpp); its headers include neither.
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET GLOBAL libzstd)
add_library(pav_record session.cpp session_io.cpp journal.cpp atomic_file.cpp output_policy.cpp
                       compressed_file.cpp tlx.cpp sagat.cpp)
target_include_directories(pav_record PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_record PUBLIC pav_scenario pav_formats pav_input pav_vehicle Eigen3::Eigen
                                 PRIVATE nlohmann_json::nlohmann_json PkgConfig::ZSTD pav_warnings)
# GCC 12's false -Wrestrict (bug 105329) on std::string + chains.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(sagat.cpp PROPERTIES COMPILE_OPTIONS "-Wno-restrict")
endif()
