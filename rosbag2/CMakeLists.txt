# twintag_rosbag2: rosbag2's storage without ROS 2: MCAP (written against
# mcap.dev/spec; zstd and lz4 chunks through Debian's libzstd and liblz4),
# sqlite3 (Debian's libsqlite3) and metadata.yaml. Messages stay bytes here;
# twintag_rosmsg decodes them.
twintag_add_library(twintag_rosbag2
  SRCS
    src/bag2_reader.cc
    src/compression.cc
    src/mcap_reader.cc
    src/mcap_writer.cc
    src/metadata.cc
    src/sqlite_storage.cc
  PUBLIC_LINK twintag::common
  PRIVATE_LINK PkgConfig::ZSTD PkgConfig::LZ4 SQLite::SQLite3 ZLIB::ZLIB yaml-cpp)
