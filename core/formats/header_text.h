#pragma once
// Text helpers shared by the PLY and PCD readers: header lines read with a
// length cap, their words, numbers in them, and a whitespace token stream for
// ASCII bodies. Everything here refuses rather than guesses: a hostile file
// gets a DataError naming it, never an unbounded read.
#include <cstddef>
#include <filesystem>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

namespace wildocc {

constexpr size_t kMaxHeaderLineBytes = 4096;
constexpr size_t kMaxHeaderLines = 1000;

// The next header line without its '\n' (and a trailing '\r'); false at the
// end of the file. Throws DataError for a line over kMaxHeaderLineBytes.
bool read_header_line(std::istream& in, std::string& line, const std::filesystem::path& file);

// Words split on spaces and tabs.
std::vector<std::string> words_of(std::string_view line);

// A line as a message may show it: 60 characters, control bytes as '?'.
std::string shown(std::string_view line);

// A decimal number and nothing else.
bool whole_number(std::string_view text, size_t& value);

// Bytes from the stream's position to the end of `file`.
size_t bytes_left(std::istream& in, const std::filesystem::path& file);

// Whitespace-separated tokens of an ASCII body, each at most 127 characters.
class TokenReader {
 public:
  TokenReader(std::istream& in, const std::filesystem::path& file) : in_(in), file_(file) {}
  // False at the end of the body; throws DataError for an overlong token.
  bool next(std::string& token);

 private:
  std::istream& in_;
  const std::filesystem::path& file_;
};

}  // namespace wildocc
