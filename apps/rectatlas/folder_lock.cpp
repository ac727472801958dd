#include "folder_lock.h"

#include <rectatlas/mesh/error.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace rectatlas::cli {

namespace {

// What the holder wrote into the lock file, "pid P on host H", or "" while it has not yet.
std::string holder(int fd) {
  char text[256] = {};
  const ssize_t n = pread(fd, text, sizeof text - 1, 0);
  if (n <= 0) return {};
  std::string line(text, static_cast<std::size_t>(n));
  if (const auto end = line.find('\n'); end != std::string::npos) line.resize(end);
  return line;
}

bool same_file(int fd, const std::filesystem::path& path) {
  struct stat open_file {};
  struct stat named {};
  return fstat(fd, &open_file) == 0 && stat(path.c_str(), &named) == 0 &&
         open_file.st_dev == named.st_dev && open_file.st_ino == named.st_ino;
}

}  // namespace

FolderLock::FolderLock(const std::filesystem::path& dir) : file_(dir / kFileName) {
  const auto cannot_write = [&dir](int error) {
    return UsageError(fmt::format("cannot write in the output folder {}: {}", dir.string(),
                                  std::strerror(error)));
  };
  // A run that created the folder removes it again when it fails: make it again then, a few
  // times at most.
  for (int attempt = 0;; ++attempt) {
    fd_ = open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      const int error = errno;
      std::error_code ec;
      if (error != ENOENT || attempt == 3 || !std::filesystem::create_directories(dir, ec))
        throw cannot_write(error);
      continue;
    }
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      const std::string who = error == EWOULDBLOCK ? holder(fd_) : std::string();
      close(fd_);
      fd_ = -1;
      if (error != EWOULDBLOCK) throw cannot_write(error);
      throw UsageError(fmt::format(
          "{} is being written by another rectatlas run{}; wait for it or choose another folder",
          dir.string(), who.empty() ? "" : " (" + who + ")"));
    }
    // A holder removes the file before it lets go: a lock on a file no longer under that name
    // keeps no one out, so it is taken again on the file that is there now.
    if (same_file(fd_, file_)) break;
    close(fd_);
    fd_ = -1;
  }
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) std::strcpy(host, "unknown");
  const std::string line = fmt::format("pid {} on host {}\n", getpid(), host);
  if (ftruncate(fd_, 0) != 0 || pwrite(fd_, line.data(), line.size(), 0) < 0) {
    const int error = errno;
    unlink(file_.c_str());
    close(fd_);
    throw cannot_write(error);
  }
}

FolderLock::~FolderLock() {
  // Removed while still held, so no one can take a lock on it that the next run would not see.
  unlink(file_.c_str());
  close(fd_);
}

}  // namespace rectatlas::cli
