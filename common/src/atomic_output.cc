#include "twintag/common/atomic_output.h"

#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "twintag/common/errors.h"
#include "twintag/common/files.h"

namespace twintag {

namespace fs = std::filesystem;

namespace {
std::string TempSibling(const std::string& path, const char* tag) {
  const fs::path p(path);
  const std::string name = "." + p.filename().string() + "." + tag + "-" + std::to_string(::getpid());
  return (p.parent_path() / name).string();
}
}  // namespace

AtomicFile::AtomicFile(std::string path, std::ios::openmode mode)
    : path_(std::move(path)), temp_path_(TempSibling(path_, "tmp")) {
  out_.open(temp_path_, mode | std::ios::out | std::ios::trunc);
  if (!out_) throw JobError("cannot write " + path_ + " (cannot create " + temp_path_ + ")");
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ignored;
    fs::remove(temp_path_, ignored);
  }
}

void AtomicFile::Commit() {
  out_.flush();
  if (!out_) throw JobError("write to " + path_ + " failed");
  out_.close();
  std::error_code ec;
  fs::rename(temp_path_, path_, ec);
  if (ec) throw JobError("cannot move " + temp_path_ + " to " + path_ + ": " + ec.message());
  committed_ = true;
}

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  AtomicFile file(path);
  write(file.stream());
  file.Commit();
}

void WriteStringAtomically(const std::string& path, const std::string& contents) {
  WriteFileAtomically(path, [&](std::ostream& out) { out << contents; });
}

AtomicDirectory::AtomicDirectory(std::string path, bool replace_existing)
    : path_(std::move(path)), replace_existing_(replace_existing) {
  fs::path target(path_);
  if (target.has_filename() == false) target = target.parent_path();
  path_ = target.string();
  std::error_code ec;
  if (fs::exists(target, ec) && !replace_existing_) {
    if (!IsEmptyDirectory(target.string())) {
      throw InputError({path_, 0, ""}, "output already exists (pass --overwrite to replace it)");
    }
  }
  if (!target.parent_path().empty()) fs::create_directories(target.parent_path(), ec);
  staging_path_ = TempSibling(path_, "partial");
  fs::remove_all(staging_path_, ec);
  if (!fs::create_directory(staging_path_, ec)) {
    throw JobError("cannot create " + staging_path_ + ": " + ec.message());
  }
}

AtomicDirectory::~AtomicDirectory() {
  if (!committed_) {
    std::error_code ignored;
    fs::remove_all(staging_path_, ignored);
  }
}

void AtomicDirectory::Commit() {
  std::error_code ec;
  if (fs::exists(path_, ec)) {
    const std::string old = TempSibling(path_, "old");
    fs::remove_all(old, ec);
    fs::rename(path_, old, ec);
    if (ec) throw JobError("cannot move the old " + path_ + " aside: " + ec.message());
    fs::rename(staging_path_, path_, ec);
    if (ec) throw JobError("cannot move " + staging_path_ + " to " + path_ + ": " + ec.message());
    fs::remove_all(old, ec);
  } else {
    fs::rename(staging_path_, path_, ec);
    if (ec) throw JobError("cannot move " + staging_path_ + " to " + path_ + ": " + ec.message());
  }
  committed_ = true;
}

}  // namespace twintag
