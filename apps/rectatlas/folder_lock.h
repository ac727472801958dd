#pragma once
// The advisory lock that keeps two rectatlas runs out of one output folder.

#include <filesystem>
#include <string>

namespace rectatlas::cli {

//! An exclusive flock(2) on `DIR/.rectatlas-lock`, which holds the holder's pid and host. The
//! kernel drops the lock when its holder dies, however it dies; the file is removed on release,
//! and a file a killed run left behind is taken over by the next run.
class FolderLock {
 public:
  //! The lock file's name inside the folder: never content, never one of the outputs.
  static constexpr const char* kFileName = ".rectatlas-lock";

  //! Takes the lock of `dir` (an existing folder) without waiting. \throws UsageError when
  //! another process holds it, naming that process, or when the file cannot be created.
  explicit FolderLock(const std::filesystem::path& dir);
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();

 private:
  std::filesystem::path file_;
  int fd_ = -1;
};

}  // namespace rectatlas::cli
