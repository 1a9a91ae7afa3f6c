#include "core/formats/header_text.h"

#include <charconv>
#include <iomanip>

#include "core/common/error.h"

namespace wildocc {
namespace fs = std::filesystem;

bool read_header_line(std::istream& in, std::string& line, const fs::path& file) {
  line.clear();
  for (int c = in.get(); c != std::char_traits<char>::eof(); c = in.get()) {
    if (c == '\n') break;
    if (line.size() == kMaxHeaderLineBytes)
      throw DataError(file, "header line longer than " + std::to_string(kMaxHeaderLineBytes) + " bytes");
    line.push_back(static_cast<char>(c));
  }
  if (line.empty() && !in) return false;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

std::vector<std::string> words_of(std::string_view line) {
  std::vector<std::string> words;
  size_t at = 0;
  while (at < line.size()) {
    const size_t begin = line.find_first_not_of(" \t", at);
    if (begin == std::string_view::npos) break;
    const size_t end = std::min(line.find_first_of(" \t", begin), line.size());
    words.emplace_back(line.substr(begin, end - begin));
    at = end;
  }
  return words;
}

std::string shown(std::string_view line) {
  std::string out(line.substr(0, 60));
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7F) c = '?';
  return out;
}

bool whole_number(std::string_view text, size_t& value) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size();
}

size_t bytes_left(std::istream& in, const fs::path& file) {
  const std::streamoff at = in.tellg();
  std::error_code ec;
  const auto size = static_cast<std::streamoff>(fs::file_size(file, ec));
  return ec || at < 0 || at > size ? 0 : static_cast<size_t>(size - at);
}

bool TokenReader::next(std::string& token) {
  constexpr size_t kWidth = 128;
  if (!(in_ >> std::setw(static_cast<int>(kWidth)) >> token)) return false;
  if (token.size() >= kWidth) throw DataError(file_, "a value in the body is longer than 127 characters");
  return true;
}

}  // namespace wildocc
