#pragma once
// Line-by-line reading of text input with file:line error messages, and exact number parsing
// (std::from_chars: the inverse of fmt's shortest round-trip output, locale independent).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace granmod::io {

/// Opens a file for reading (binary). Throws InputError "<file>: cannot open (<reason>)" when
/// it is missing, unreadable or a directory.
std::ifstream open_text_file(const std::filesystem::path& path);
/// Reads a whole file. Throws InputError "<file>: cannot open (<reason>)" when it is missing or
/// unreadable.
std::string read_text_file(const std::filesystem::path& path);

class TextReader {
 public:
  /// `name` is used in messages (normally the path as the user gave it).
  TextReader(std::string name, std::string_view content) : name_(std::move(name)), text_(content) {}

  /// Advances to the next line; false at the end of the text.
  bool next();
  /// The current line without its end-of-line characters.
  std::string_view line() const { return line_; }
  /// 1-based number of the current line (0 before the first next()).
  std::size_t line_number() const { return number_; }
  const std::string& name() const { return name_; }
  /// Bytes after the current line.
  std::size_t remaining() const { return pos_ < text_.size() ? text_.size() - pos_ : 0; }
  /// The most rows of `columns` fields (a character and a separator each) the rest of the text
  /// can hold: the bound of an allocation for a count read from a header.
  std::size_t rows_that_fit(std::size_t columns) const { return remaining() / (2 * columns); }

  /// Throws InputError "<name>:<line>: <message>".
  [[noreturn]] void fail(std::string_view message) const;

 private:
  std::string name_;
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t number_ = 0;
  std::string_view line_;
};

/// `s` for a message: control characters and bytes above 0x7e escaped (\xNN), at most
/// `max` characters of it (then "...").
std::string excerpt(std::string_view s, std::size_t max = 60);

/// Splits at ASCII whitespace.
std::vector<std::string_view> split_fields(std::string_view s);
/// Removes leading and trailing whitespace.
std::string_view trim(std::string_view s);
/// The part before the first '#', trimmed; the part after it (trimmed) goes to `comment`.
std::string_view strip_comment(std::string_view s, std::string_view* comment = nullptr);

/// The whole of `s` as a double (accepts what fmt "{}" writes, including nan/inf), else nullopt.
std::optional<double> parse_double(std::string_view s);
/// The whole of `s` as a decimal integer, else nullopt.
std::optional<std::int64_t> parse_int(std::string_view s);

}  // namespace granmod::io
