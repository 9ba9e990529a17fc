#include <sqlite3.h>

#include <map>
#include <set>
#include <vector>

#include "storage_reader.h"
#include "twintag/common/errors.h"
#include "twintag/rosbag2/sqlite_bag.h"

namespace twintag::rosbag2 {

namespace {

class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::string& path) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &statement_, nullptr) != SQLITE_OK) {
      const std::string why = sqlite3_errmsg(db);
      throw InputError({path, 0, ""}, "sqlite3: " + why + " (in: " + sql + ")");
    }
  }
  ~Statement() { sqlite3_finalize(statement_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3_stmt* get() const { return statement_; }

 private:
  sqlite3_stmt* statement_ = nullptr;
};

// A connection that closes itself, also when a constructor throws.
struct Connection {
  sqlite3* handle = nullptr;
  Connection() = default;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;
  ~Connection() { sqlite3_close(handle); }
  operator sqlite3*() const { return handle; }  // NOLINT: used where sqlite3* is.
  sqlite3** out() { return &handle; }
};

// A prepared statement owned the same way (finalized before its connection closes).
struct OwnedStatement {
  sqlite3_stmt* handle = nullptr;
  OwnedStatement() = default;
  OwnedStatement(const OwnedStatement&) = delete;
  OwnedStatement& operator=(const OwnedStatement&) = delete;
  ~OwnedStatement() { sqlite3_finalize(handle); }
  operator sqlite3_stmt*() const { return handle; }  // NOLINT: used where sqlite3_stmt* is.
};

std::string Text(sqlite3_stmt* s, int column) {
  const unsigned char* text = sqlite3_column_text(s, column);
  return text == nullptr ? "" : reinterpret_cast<const char*>(text);
}

class SqliteReader : public StorageReader {
 public:
  explicit SqliteReader(const std::string& path) : path_(path) {
    if (sqlite3_open_v2(path.c_str(), db_.out(), SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      const std::string why = db_.handle ? sqlite3_errmsg(db_) : "out of memory";
      throw InputError({path, 0, ""}, "cannot open as sqlite3: " + why);
    }
    for (const char* table : {"topics", "messages"}) {
      if (!HasTable(table)) {
        throw InputError({path, 0, table},
                         std::string("not a rosbag2 sqlite3 bag: it has no '") + table + "' table");
      }
    }
  }

  std::vector<Bag2Topic> Topics() override {
    const bool has_qos = HasColumn("topics", "offered_qos_profiles");
    const bool has_hash = HasColumn("topics", "type_description_hash");
    std::string sql = "SELECT id, name, type, serialization_format";
    sql += has_qos ? ", offered_qos_profiles" : ", ''";
    sql += has_hash ? ", type_description_hash" : ", ''";
    sql += " FROM topics ORDER BY id";
    Statement s(db_, sql, path_);
    std::vector<Bag2Topic> topics;
    names_.clear();
    while (Step(s.get())) {
      Bag2Topic t;
      const int64_t id = sqlite3_column_int64(s.get(), 0);
      t.name = Text(s.get(), 1);
      t.type = Text(s.get(), 2);
      t.serialization_format = Text(s.get(), 3);
      t.offered_qos_profiles = Text(s.get(), 4);
      t.type_hash = Text(s.get(), 5);
      names_[id] = t.name;
      topics.push_back(t);
    }
    Statement counts(db_, "SELECT topic_id, COUNT(*) FROM messages GROUP BY topic_id", path_);
    while (Step(counts.get())) {
      const auto name = names_.find(sqlite3_column_int64(counts.get(), 0));
      if (name == names_.end()) continue;  // Counted as unknown when read.
      for (Bag2Topic& t : topics) {
        if (t.name == name->second) t.messages = sqlite3_column_int64(counts.get(), 1);
      }
    }
    return topics;
  }

  void ForEach(const std::set<std::string>& topics,
               const std::function<void(const StoredMessage&)>& on_message) override {
    if (names_.empty()) Topics();
    // Only the wanted topics' rows: a recording's images are most of its bytes.
    std::string where;
    for (const auto& [id, name] : names_) {
      if (!topics.empty() && topics.count(name) == 0) {
        where += (where.empty() ? " WHERE topic_id NOT IN (" : ", ") + std::to_string(id);
      }
    }
    if (!where.empty()) where += ")";
    // rosbag2's own read order: by time, then by row.
    Statement s(db_, "SELECT topic_id, timestamp, data FROM messages" + where + " ORDER BY timestamp, id",
                path_);
    long row = 0;
    while (Step(s.get())) {
      const int64_t topic_id = sqlite3_column_int64(s.get(), 0);
      const auto name = names_.find(topic_id);
      if (name == names_.end()) {
        throw InputError({path_, 0, "messages.topic_id"}, "message " + std::to_string(row) +
                                                              " names topic id " + std::to_string(topic_id) +
                                                              ", which the topics table does not have");
      }
      StoredMessage m;
      m.topic = &name->second;
      m.log_time_ns = sqlite3_column_int64(s.get(), 1);
      m.data = static_cast<const uint8_t*>(sqlite3_column_blob(s.get(), 2));
      m.size = static_cast<size_t>(sqlite3_column_bytes(s.get(), 2));
      on_message(m);
      ++row;
    }
  }

 private:
  bool Step(sqlite3_stmt* s) {
    const int rc = sqlite3_step(s);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw InputError({path_, 0, ""},
                     std::string("sqlite3: ") + sqlite3_errmsg(db_) + " (a damaged database?)");
  }
  bool HasTable(const std::string& table) {
    Statement s(db_, "SELECT name FROM sqlite_master WHERE type='table' AND name='" + table + "'", path_);
    return Step(s.get());
  }
  bool HasColumn(const std::string& table, const std::string& column) {
    Statement s(db_, "PRAGMA table_info(" + table + ")", path_);
    while (Step(s.get())) {
      if (Text(s.get(), 1) == column) return true;
    }
    return false;
  }

  std::string path_;
  Connection db_;
  std::map<int64_t, std::string> names_;
};

}  // namespace

std::unique_ptr<StorageReader> OpenSqliteStorage(const std::string& path) {
  return std::make_unique<SqliteReader>(path);
}

class SqliteBagWriter::Impl {
 public:
  Impl(const std::string& path, int version, const std::string& distro) : path_(path), version_(version) {
    if (version != 3 && version != 4) throw JobError("sqlite3 schema version must be 3 or 4");
    if (sqlite3_open_v2(path.c_str(), db_.out(), SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
        SQLITE_OK) {
      throw JobError("cannot create " + path + ": " + (db_.handle ? sqlite3_errmsg(db_) : "out of memory"));
    }
    Exec("PRAGMA journal_mode=MEMORY; PRAGMA synchronous=OFF;");
    Exec("CREATE TABLE schema(schema_version INTEGER PRIMARY KEY,ros_distro TEXT NOT NULL);");
    Exec(
        "CREATE TABLE metadata(id INTEGER PRIMARY KEY,metadata_version INTEGER NOT NULL,metadata TEXT NOT "
        "NULL);");
    if (version == 3) {
      Exec(
          "CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
          "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL);");
    } else {
      Exec(
          "CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
          "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL,type_description_hash TEXT "
          "NOT NULL);");
      Exec(
          "CREATE TABLE message_definitions(id INTEGER PRIMARY KEY,topic_type TEXT NOT NULL,encoding TEXT "
          "NOT NULL,"
          "encoded_message_definition TEXT NOT NULL,type_description_hash TEXT NOT NULL);");
    }
    Exec(
        "CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,timestamp INTEGER NOT NULL, "
        "data BLOB NOT NULL);");
    Exec("CREATE INDEX timestamp_idx ON messages (timestamp ASC);");
    Run("INSERT INTO schema (schema_version, ros_distro) VALUES (" + std::to_string(version) + ", ?)",
        {distro});
    Exec("BEGIN TRANSACTION;");
    if (sqlite3_prepare_v2(db_, "INSERT INTO messages (timestamp, topic_id, data) VALUES (?, ?, ?);", -1,
                           &insert_.handle, nullptr) != SQLITE_OK) {
      Fail("prepare");
    }
  }

  int AddTopic(const std::string& name, const std::string& type, const std::string& qos,
               const std::string& hash, const std::string& definition) {
    if (version_ == 3) {
      Run("INSERT INTO topics (name, type, serialization_format, offered_qos_profiles) VALUES (?, ?, 'cdr', "
          "?)",
          {name, type, qos});
    } else {
      Run("INSERT INTO topics (name, type, serialization_format, offered_qos_profiles, "
          "type_description_hash) "
          "VALUES (?, ?, 'cdr', ?, ?)",
          {name, type, qos, hash});
    }
    const int id = static_cast<int>(sqlite3_last_insert_rowid(db_));
    if (version_ >= 4 && defined_.insert(type).second) {
      Run("INSERT INTO message_definitions (topic_type, encoding, encoded_message_definition, "
          "type_description_hash) "
          "VALUES (?, 'ros2msg', ?, ?)",
          {type, definition, hash});
    }
    return id;
  }

  void Write(int topic_id, int64_t t, const uint8_t* data, size_t size) {
    sqlite3_reset(insert_);
    sqlite3_bind_int64(insert_, 1, t);
    sqlite3_bind_int(insert_, 2, topic_id);
    sqlite3_bind_blob64(insert_, 3, data, size, SQLITE_STATIC);
    if (sqlite3_step(insert_) != SQLITE_DONE) Fail("insert a message");
  }

  void Close(int metadata_version, const std::string& yaml) {
    Run("INSERT INTO metadata (metadata_version, metadata) VALUES (" + std::to_string(metadata_version) +
            ", ?)",
        {yaml});
    Exec("COMMIT;");
    sqlite3_finalize(insert_.handle);
    insert_.handle = nullptr;
    if (sqlite3_close(db_) != SQLITE_OK) Fail("close");
    db_.handle = nullptr;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) {
    throw JobError("cannot write " + path_ + " (" + what + "): " + (db_.handle ? sqlite3_errmsg(db_) : ""));
  }
  void Exec(const std::string& sql) {
    char* error = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
      const std::string why = error ? error : "";
      sqlite3_free(error);
      throw JobError("cannot write " + path_ + ": " + why);
    }
  }
  void Run(const std::string& sql, const std::vector<std::string>& texts) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) Fail(sql);
    for (size_t i = 0; i < texts.size(); ++i) {
      sqlite3_bind_text(s, static_cast<int>(i + 1), texts[i].c_str(), static_cast<int>(texts[i].size()),
                        SQLITE_TRANSIENT);
    }
    const int rc = sqlite3_step(s);
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) Fail(sql);
  }

  std::string path_;
  int version_;
  Connection db_;
  OwnedStatement insert_;  // After db_: finalized first.
  std::set<std::string> defined_;
};

SqliteBagWriter::SqliteBagWriter(const std::string& path, int version, const std::string& distro)
    : impl_(std::make_unique<Impl>(path, version, distro)) {}
SqliteBagWriter::~SqliteBagWriter() = default;
int SqliteBagWriter::AddTopic(const std::string& name, const std::string& type, const std::string& qos,
                              const std::string& hash, const std::string& definition) {
  return impl_->AddTopic(name, type, qos, hash, definition);
}
void SqliteBagWriter::Write(int topic_id, int64_t t, const uint8_t* data, size_t size) {
  impl_->Write(topic_id, t, data, size);
}
void SqliteBagWriter::Close(int metadata_version, const std::string& yaml) {
  impl_->Close(metadata_version, yaml);
}

}  // namespace twintag::rosbag2
