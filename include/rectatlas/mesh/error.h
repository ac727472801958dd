#pragma once
//! \file error.h
//! \brief The exceptions rectatlas throws. The CLI alone maps them to exit codes
//! (docs/architecture.md, "Errors and exit codes").

#include <cstddef>
#include <stdexcept>
#include <string>

namespace rectatlas {

//! Base of every rectatlas exception. Catching it catches them all.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! The input file or mesh is unreadable or invalid (CLI exit code 3).
//! what() reads "FILE:LINE: message", "FILE: ELEMENT: message" or "message",
//! depending on what is known.
class InputError : public Error {
 public:
  //! \param file  path of the offending file, empty if the data came from memory
  //! \param line  1-based line number, 0 when not applicable (binary files, in-memory data)
  //! \param element  the offending element, e.g. "vertex 17" or "face 3"; empty if none
  InputError(std::string file, std::size_t line, std::string element, const std::string& message);

  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }
  const std::string& element() const { return element_; }
  //! The message without the location prefix.
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  std::size_t line_;
  std::string element_;
  std::string reason_;
};

//! The input is valid but the method failed on it (CLI exit code 4); the message names the chart
//! or element and the reason.
class MethodError : public Error {
 public:
  using Error::Error;
};

//! A caller passed an invalid argument or option (CLI exit code 2).
class UsageError : public Error {
 public:
  using Error::Error;
};

}  // namespace rectatlas
