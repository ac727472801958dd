#pragma once
// Whole-file reading and atomic writing shared by the readers and writers.

#include <cstdio>
#include <string>

namespace rectatlas::io {

//! Writes to `path + ".tmp-XXXXXX"` and renames it over `path` on commit(); a writer destroyed
//! without commit() removes the temporary file, so a failed write never leaves a partial file or
//! touches an existing one.
class AtomicFile {
 public:
  //! \throws Error when the temporary file cannot be created.
  explicit AtomicFile(std::string path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  std::FILE* stream() { return stream_; }
  void write(const void* data, std::size_t bytes);
  void write(const std::string& text) { write(text.data(), text.size()); }
  //! Flushes, closes and renames. \throws Error on any I/O failure.
  void commit();

 private:
  std::string path_;
  std::string temp_path_;
  std::FILE* stream_ = nullptr;
};

}  // namespace rectatlas::io
