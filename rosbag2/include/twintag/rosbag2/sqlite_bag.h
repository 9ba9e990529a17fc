#pragma once
// rosbag2's sqlite3 storage (rosbag2_storage_sqlite3/sqlite_storage.cpp):
// schema version 3 (Humble: topics with offered_qos_profiles, a metadata
// table) and 4 (Jazzy: topics with type_description_hash, and a
// message_definitions table), through Debian's libsqlite3.

#include <cstdint>
#include <memory>
#include <string>

namespace twintag::rosbag2 {

class SqliteBagWriter {
 public:
  // schema_version 3 or 4; ros_distro goes in the schema table. Throws JobError.
  SqliteBagWriter(const std::string& path, int schema_version, const std::string& ros_distro);
  ~SqliteBagWriter();
  SqliteBagWriter(const SqliteBagWriter&) = delete;
  SqliteBagWriter& operator=(const SqliteBagWriter&) = delete;

  int AddTopic(const std::string& name, const std::string& type, const std::string& offered_qos_profiles,
               const std::string& type_hash, const std::string& definition);
  void Write(int topic_id, int64_t timestamp_ns, const uint8_t* data, size_t size);
  // The metadata table (schema 3 and later) holds metadata.yaml's text.
  void Close(int metadata_version, const std::string& metadata_yaml);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace twintag::rosbag2
