#pragma once
// Outputs appear whole or not at all: everything is written to a temporary
// sibling and renamed into place on Commit(). Destroying an uncommitted
// object removes the temporary, so a failed job leaves nothing half-written.

#include <fstream>
#include <functional>
#include <string>

namespace twintag {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path, std::ios::openmode mode = std::ios::out);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  // Flushes, checks the stream and renames; throws JobError on failure.
  void Commit();

 private:
  std::string path_;
  std::string temp_path_;
  std::ofstream out_;
  bool committed_ = false;
};

// Writes a whole file through AtomicFile.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);
void WriteStringAtomically(const std::string& path, const std::string& contents);

// A directory built under a temporary name and renamed into place. With
// `replace_existing`, an existing target is removed only at Commit().
class AtomicDirectory {
 public:
  AtomicDirectory(std::string path, bool replace_existing);
  ~AtomicDirectory();
  AtomicDirectory(const AtomicDirectory&) = delete;
  AtomicDirectory& operator=(const AtomicDirectory&) = delete;

  // Where to write the contents meanwhile.
  const std::string& staging_path() const { return staging_path_; }
  void Commit();

 private:
  std::string path_;
  std::string staging_path_;
  bool replace_existing_;
  bool committed_ = false;
};

}  // namespace twintag
