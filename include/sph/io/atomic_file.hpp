#pragma once
// Write-then-rename: a file appears under its final name only once it is complete.
//
// The data go to a temporary file in the same directory (same file system, so the rename is
// atomic, POSIX rename(2)); `commit()` flushes it to disk (fsync), renames it over the final
// name and flushes the directory entry. A writer that crashes, is killed (kill -9) or runs out of
// disk before the commit leaves the previous file under the final name untouched; the temporary
// file is removed when the write fails with an exception, and stays behind (hidden, named
// ".<name>.tmp-<pid>-<n>") only when the process dies outright, or when the directory stops
// being writable after the temporary was created (then neither the rename nor the removal can
// happen).
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>

#include "sph/core/errors.hpp"

namespace sph::io {

class AtomicFile {
 public:
  /// Check the directory and create the (empty) temporary file. InputError naming the path
  /// when the directory is missing, is not a directory, or cannot be written.
  explicit AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
    namespace fs = std::filesystem;
    if (target_.empty() || !target_.has_filename()) fail("the path names no file", 0);
    dir_ = target_.parent_path();
    if (dir_.empty()) dir_ = ".";
    std::error_code ec;
    const fs::file_status ds = fs::status(dir_, ec);
    if (ec && ec != std::errc::no_such_file_or_directory)
      fail(message("cannot access directory '", dir_.string(), "'"), ec.value());
    if (!fs::exists(ds)) fail(message("directory '", dir_.string(), "' does not exist"), 0);
    if (!fs::is_directory(ds)) fail(message("'", dir_.string(), "' is not a directory"), 0);
    if (fs::is_directory(fs::status(target_, ec))) fail("a directory of that name exists", 0);

    static std::atomic<unsigned> counter{0};
    temp_ = dir_ / message(".", target_.filename().string(), ".tmp-", ::getpid(), "-", counter++);
    const int fd = ::open(temp_.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0644);
    if (fd < 0) fail(message("cannot create a file in directory '", dir_.string(), "'"), errno);
    ::close(fd);
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Remove the temporary file unless committed.
  ~AtomicFile() {
    if (!committed_) ::unlink(temp_.c_str());
  }

  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& target() const { return target_; }

  /// fsync the temporary file, rename it over the target, fsync the directory.
  void commit() {
    const int fd = ::open(temp_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail(message("cannot reopen the temporary file '", temp_.string(), "'"), errno);
    if (::fsync(fd) != 0) {
      const int e = errno;
      ::close(fd);
      fail(message("cannot flush '", temp_.string(), "' to disk"), e);
    }
    ::close(fd);
    if (::rename(temp_.c_str(), target_.c_str()) != 0)
      fail(message("cannot rename '", temp_.string(), "' to the final name"), errno);
    committed_ = true;
    // The rename is done; flushing the directory makes it survive a power cut. A file system
    // that cannot fsync a directory (EINVAL) has nothing to flush.
    const int dfd = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
      const int r = ::fsync(dfd);
      const int e = errno;
      ::close(dfd);
      if (r != 0 && e != EINVAL) fail(message("cannot flush directory '", dir_.string(), "'"), e);
    }
  }

 private:
  [[noreturn]] void fail(const std::string& what, int err) const {
    std::string text = message("cannot write '", target_.string(), "': ", what);
    if (err != 0) text += message(": ", std::strerror(err));
    throw InputError(text);
  }

  std::filesystem::path target_, dir_, temp_;
  bool committed_ = false;
};

}  // namespace sph::io
