#pragma once
// A tokenizer over text already in memory, shared by the OBJ, OFF, ASCII PLY and ASCII STL
// readers. It hands out std::string_view tokens into the caller's buffer, so scanning allocates
// nothing; numbers go through std::from_chars (locale-independent, exact, fast).
//
// Lines end at "\n", "\r\n" or a lone "\r" and are counted from 1, so error messages can name the
// line whatever platform wrote the file. A UTF-8 byte-order mark at the start is skipped: editors
// on Windows write one, and read as text it would glue itself to the first keyword.

#include <rectatlas/mesh/error.h>

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

namespace rectatlas::io::detail {

//! A token for a message: in single quotes, control and non-ASCII bytes as \xNN, long tokens cut
//! short, so that a garbage file still gives a one-line, readable message.
inline std::string quote(std::string_view token) {
  constexpr std::size_t kMaxShown = 40;
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out = "'";
  const std::size_t shown = token.size() > kMaxShown ? kMaxShown : token.size();
  for (std::size_t i = 0; i < shown; ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += kHex[c >> 4U];
      out += kHex[c & 15U];
    }
  }
  if (shown < token.size()) out += "...";
  out += '\'';
  return out;
}

//! Parses a whole token as a double ("+1.5", "-2e-3", "nan" and "inf" included: callers check
//! finiteness so they can say which one it was). False when the token is not exactly a number.
inline bool parse_double(std::string_view token, double& value) {
  const char* first = token.data();
  const char* last = first + token.size();
  // from_chars rejects a leading '+', which some exporters write.
  if (last - first > 1 && *first == '+' && first[1] != '-' && first[1] != '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value, std::chars_format::general);
  if (ptr != last || first == last) return false;
  if (ec == std::errc::result_out_of_range) {
    // Overflow means infinity and underflow means (nearly) zero, as in strtod; this rare path
    // may allocate.
    const std::string copy(first, last);
    value = std::strtod(copy.c_str(), nullptr);
    return true;
  }
  return ec == std::errc();
}

//! Parses a whole token as a signed integer. False when it is not one or does not fit.
inline bool parse_int64(std::string_view token, std::int64_t& value) {
  const char* first = token.data();
  const char* last = first + token.size();
  if (last - first > 1 && *first == '+' && first[1] != '-' && first[1] != '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  return ec == std::errc() && ptr == last && first != last;
}

//! The UTF-8 byte-order mark.
inline constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";

//! `bytes` without a leading UTF-8 byte-order mark.
inline std::string_view skip_bom(std::string_view bytes) {
  if (bytes.starts_with(kUtf8Bom)) bytes.remove_prefix(kUtf8Bom.size());
  return bytes;
}

//! Bytes that separate tokens on a line.
inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }
inline bool is_line_end(char c) { return c == '\n' || c == '\r'; }

class TextScanner {
 public:
  struct Options {
    char comment = '#';         //!< a token starting with this ends the line; '\0': none
    bool continuation = false;  //!< a backslash before the line end joins the lines (OBJ)
  };

  TextScanner(std::string_view text, std::string source, Options options)
      : text_(text),
        source_(std::move(source)),
        options_(options),
        pos_(text.size() - skip_bom(text).size()) {}
  TextScanner(std::string_view text, std::string source)
      : TextScanner(text, std::move(source), Options{}) {}

  std::size_t line() const { return line_; }
  std::size_t offset() const { return pos_; }
  std::size_t remaining() const { return text_.size() - pos_; }
  bool at_end() const { return pos_ >= text_.size(); }
  const std::string& source() const { return source_; }

  //! Skips blanks (and joined line ends); true when nothing but a comment is left on the line.
  bool at_line_end() {
    skip_blanks();
    if (pos_ >= text_.size()) return true;
    const char c = text_[pos_];
    return is_line_end(c) || (c == options_.comment && options_.comment != '\0');
  }

  //! The next token on the current line; empty at the end of the line.
  std::string_view token() {
    if (at_line_end()) return {};
    const std::size_t start = pos_;
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (is_blank(c) || is_line_end(c) || (c == '\\' && continuation_at(pos_))) break;
      ++pos_;
    }
    return text_.substr(start, pos_ - start);
  }

  //! The rest of the current line, blanks trimmed at both ends and comments excluded; joined
  //! lines come back with their backslash and line break inside.
  std::string_view rest_of_line() {
    if (at_line_end()) return {};
    const std::size_t start = pos_;
    std::size_t end = pos_;
    while (!at_line_end()) {
      token();
      end = pos_;
    }
    return text_.substr(start, end - start);
  }

  //! Moves to the start of the next line, skipping what is left of this one (joined lines too).
  void next_line() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\\' && continuation_at(pos_)) {
        skip_continuation();
      } else if (is_line_end(c)) {
        skip_line_end();
        return;
      } else {
        ++pos_;
      }
    }
  }

  //! The next token across lines, skipping line ends and comments; empty at the end of the text.
  std::string_view stream_token() {
    while (true) {
      if (!at_line_end()) return token();
      if (at_end()) return {};
      next_line();
    }
  }

  //! Skips blank and comment-only lines; false at the end of the text.
  bool skip_empty_lines() {
    while (at_line_end()) {
      if (at_end()) return false;
      next_line();
    }
    return true;
  }

  //! Parses the next token on the line as a finite double; `what` names it in messages
  //! ("the x coordinate"). NaN and infinity are reported as `value_kind` "is NaN"/"is infinite".
  double finite_number(std::string_view what, std::string_view value_kind) {
    const double value = number(what);
    check_finite(value, value_kind);
    return value;
  }

  //! Parses the next token on the line as a double (NaN/Inf allowed).
  double number(std::string_view what) {
    const std::string_view tok = token();
    double value = 0.0;
    if (!parse_double(tok, value))
      fail_expected(std::string("a number for ") + std::string(what), tok);
    return value;
  }

  void check_finite(double value, std::string_view value_kind) const {
    if (std::isnan(value)) fail(std::string(value_kind) + " is NaN");
    if (std::isinf(value)) fail(std::string(value_kind) + " is infinite");
  }

  //! Throws "expected EXPECTED, found 'TOKEN'" (or "found the end of the line").
  [[noreturn]] void fail_expected(const std::string& expected, std::string_view found) const {
    fail("expected " + expected + ", found " + describe(found));
  }

  //! 'token', or "the end of the line"/"the end of the file" for an empty token.
  std::string describe(std::string_view found) const {
    if (!found.empty()) return quote(found);
    return pos_ >= text_.size() ? "the end of the file" : "the end of the line";
  }

  [[noreturn]] void fail(const std::string& message) const {
    throw InputError(source_, line_, "", message);
  }

 private:
  // True when text_[at] is a backslash followed by a line end and joining is on.
  bool continuation_at(std::size_t at) const {
    return options_.continuation && at + 1 < text_.size() && is_line_end(text_[at + 1]);
  }
  void skip_continuation() {
    ++pos_;  // the backslash
    skip_line_end();
  }
  void skip_line_end() {
    if (text_[pos_] == '\r' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '\n') ++pos_;
    ++pos_;
    ++line_;
  }
  void skip_blanks() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (is_blank(c)) {
        ++pos_;
      } else if (c == '\\' && continuation_at(pos_)) {
        skip_continuation();
      } else {
        return;
      }
    }
  }

  std::string_view text_;
  std::string source_;
  Options options_;
  std::size_t pos_;  // offsets stay those of `text`, BOM included, for the binary PLY body
  std::size_t line_ = 1;
};

//! Plural of a PLY element or record name for "the file ends after 3 of 8 vertices".
inline std::string plural(std::string_view name) {
  if (name == "vertex") return "vertices";
  if (name == "face") return "faces";
  return std::string(name) + "s";
}

}  // namespace rectatlas::io::detail
