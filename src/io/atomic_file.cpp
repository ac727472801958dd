#include <rectatlas/io/atomic_file.h>

#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace rectatlas::io {

std::string read_file_bytes(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, 0, "", "is a directory, not a mesh file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", fmt::format("cannot open: {}", std::strerror(errno)));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw InputError(path, 0, "", "cannot determine the file size");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.seekg(0, std::ios::beg);
  in.read(bytes.data(), size);
  if (in.gcount() != size) throw InputError(path, 0, "", "read failed before the end of the file");
  return bytes;
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  std::string pattern = path_ + ".tmp-XXXXXX";
  const int fd = mkstemp(pattern.data());
  if (fd < 0)
    throw Error(fmt::format("{}: cannot create a temporary file: {}", path_, std::strerror(errno)));
  temp_path_ = pattern;
  stream_ = fdopen(fd, "wb");
  if (stream_ == nullptr) {
    ::close(fd);
    std::remove(temp_path_.c_str());
    throw Error(fmt::format("{}: cannot open for writing: {}", path_, std::strerror(errno)));
  }
  // mkstemp creates 0600; give the file the permissions a plain fopen would.
  const mode_t mask = umask(0);
  umask(mask);
  fchmod(fd, 0666 & ~mask);
}

AtomicFile::~AtomicFile() {
  if (stream_ != nullptr) {
    std::fclose(stream_);
    std::remove(temp_path_.c_str());
  }
}

void AtomicFile::write(const void* data, std::size_t bytes) {
  if (bytes > 0 && std::fwrite(data, 1, bytes, stream_) != bytes)
    throw Error(fmt::format("{}: write failed: {}", path_, std::strerror(errno)));
}

void AtomicFile::commit() {
  const bool ok = std::fflush(stream_) == 0 && std::ferror(stream_) == 0;
  const int close_status = std::fclose(stream_);
  stream_ = nullptr;
  if (!ok || close_status != 0) {
    std::remove(temp_path_.c_str());
    throw Error(fmt::format("{}: write failed: {}", path_, std::strerror(errno)));
  }
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    std::remove(temp_path_.c_str());
    throw Error(fmt::format("{}: cannot rename the temporary file: {}", path_, std::strerror(err)));
  }
}

}  // namespace rectatlas::io
