#include "core/rellis/text_numbers.h"

#include <charconv>
#include <cmath>
#include <string>

#include "core/common/error.h"

namespace wildocc {

std::vector<double> parse_numbers(std::string_view text, const std::filesystem::path& file) {
  std::vector<double> values;
  size_t pos = 0;
  while (pos < text.size()) {
    while (pos < text.size() && std::isspace(static_cast<unsigned char>(text[pos]))) ++pos;
    if (pos >= text.size()) break;
    size_t end = pos;
    while (end < text.size() && !std::isspace(static_cast<unsigned char>(text[end]))) ++end;
    const std::string_view token = text.substr(pos, end - pos);
    double value = 0;
    const char* first = token.data();
    if (!token.empty() && token.front() == '+') ++first;
    auto [ptr, ec] = std::from_chars(first, token.data() + token.size(), value);
    if (ec != std::errc() || ptr != token.data() + token.size())
      throw DataError(file, "'" + std::string(token) + "' is not a number");
    if (!std::isfinite(value)) throw DataError(file, "'" + std::string(token) + "' is not finite");
    values.push_back(value);
    pos = end;
  }
  return values;
}

}  // namespace wildocc
