# Recording and replay. core/: the MCAP container (our own implementation of the published
# specification; zstd and lz4 from Debian, CRC-32 from zlib), a file's messages decoded with its
# own schemas, and two recordings compared (devre diff), no DDS. node/: recording from and
# replaying to the bus, the recorder and replay components.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(ZLIB REQUIRED)

add_library(devre_mcap STATIC core/mcap_writer.cc core/mcap_reader.cc core/mcap_records.cc core/decoded.cc core/diff.cc)
target_include_directories(devre_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_mcap PUBLIC devre_introspect devre_config PRIVATE PkgConfig::ZSTD PkgConfig::LZ4 ZLIB::ZLIB devre_warnings)

devre_component_sources(node/recording.cc node/replay.cc node/recorder_component.cc node/replay_component.cc
  LINKS devre_mcap)
