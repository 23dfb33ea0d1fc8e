# pav_mcap: an MCAP writer from the published specification (records, chunks, indexes, summary) and the JSON
# text of its messages. zstd and lz4 (Debian's libzstd-dev, liblz4-dev) only in writer.cpp.
# (ZSTD: found by recordings/session/, whose session files it compresses too)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
add_library(pav_mcap writer.cpp json_text.cpp)
target_include_directories(pav_mcap PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_mcap PRIVATE pav_core PkgConfig::ZSTD PkgConfig::LZ4 pav_warnings)
