#include <rectatlas/mesh/error.h>

#include <utility>

namespace rectatlas {
namespace {

std::string locate(const std::string& file, std::size_t line, const std::string& element,
                   const std::string& message) {
  std::string out;
  if (!file.empty()) {
    out += file;
    if (line > 0) {
      out += ':';
      out += std::to_string(line);
    }
    out += ": ";
  }
  if (!element.empty()) {
    out += element;
    out += ": ";
  }
  out += message;
  return out;
}

}  // namespace

InputError::InputError(std::string file, std::size_t line, std::string element,
                       const std::string& message)
    : Error(locate(file, line, element, message)),
      file_(std::move(file)),
      line_(line),
      element_(std::move(element)),
      reason_(message) {}

}  // namespace rectatlas
