# pav_study: experiment files expanded into cells, the safety suite as cells, the study index (SQLite; only
# index.cpp includes it). docs/studies.md.
find_package(SQLite3 REQUIRED)
add_library(pav_study study.cpp index.cpp lessons.cpp analyzed.cpp)
target_include_directories(pav_study PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_study PUBLIC pav_session pav_safety PRIVATE SQLite::SQLite3 pav_warnings)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")  # std::string + chains: GCC 12's false -Wrestrict (bug 105329)
  set_source_files_properties(study.cpp lessons.cpp PROPERTIES COMPILE_OPTIONS "-Wno-restrict")
endif()
