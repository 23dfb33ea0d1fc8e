# pav_study: experiment files expanded into cells, the safety suite as cells, the study index (SQLite; only
# index.cpp includes it), and the orchestration: batch (one cell, every cell, the pilot run), the results
# folder, the sbatch script, `pavtrainer safety`'s run, `pavtrainer sweep`'s grid (docs/sweep.md), and the one
# process pool they use. docs/studies.md.
find_package(SQLite3 REQUIRED)
add_library(pav_study study.cpp index.cpp lessons.cpp analyzed.cpp pool.cpp batch.cpp cells.cpp results_folder.cpp
                      slurm.cpp safety_run.cpp sweep.cpp)
target_include_directories(pav_study PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_study PUBLIC pav_session pav_safety PRIVATE pav_mcap SQLite::SQLite3 nlohmann_json::nlohmann_json pav_warnings)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")  # std::string + chains: GCC 12's false -Wrestrict (bug 105329)
  set_source_files_properties(study.cpp lessons.cpp batch.cpp cells.cpp results_folder.cpp slurm.cpp
                              safety_run.cpp sweep.cpp PROPERTIES COMPILE_OPTIONS "-Wno-restrict")
endif()
