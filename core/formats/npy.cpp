#include "core/formats/npy.h"

#include <charconv>
#include <cstring>
#include <fstream>
#include <limits>
#include <numeric>
#include <optional>

#include "core/common/atomic_file.h"
#include "core/common/error.h"

namespace wildocc {

namespace {
constexpr char kMagic[] = "\x93NUMPY";

std::string header_value(const std::string& header, const std::string& key, const std::filesystem::path& origin) {
  const auto pos = header.find("'" + key + "'");
  if (pos == std::string::npos) throw DataError(origin, "npy header lacks '" + key + "'");
  auto colon = header.find(':', pos);
  if (colon == std::string::npos) throw DataError(origin, "npy header malformed near '" + key + "'");
  return header.substr(colon + 1);
}

std::string parse_descr(const std::string& rest, const std::filesystem::path& origin) {
  const auto q1 = rest.find('\'');
  const auto q2 = q1 == std::string::npos ? q1 : rest.find('\'', q1 + 1);
  if (q2 == std::string::npos) throw DataError(origin, "npy header: descr is not a string");
  return rest.substr(q1 + 1, q2 - q1 - 1);
}

std::vector<size_t> parse_shape(const std::string& rest, const std::filesystem::path& origin) {
  const auto open = rest.find('('), close = rest.find(')');
  if (open == std::string::npos || close == std::string::npos || close < open)
    throw DataError(origin, "npy header: shape is not a tuple");
  std::vector<size_t> shape;
  const std::string inner = rest.substr(open + 1, close - open - 1);
  size_t pos = 0;
  while (pos < inner.size()) {
    while (pos < inner.size() && (inner[pos] == ' ' || inner[pos] == ',')) ++pos;
    if (pos >= inner.size()) break;
    size_t end = pos;
    while (end < inner.size() && std::isdigit(static_cast<unsigned char>(inner[end]))) ++end;
    size_t value = 0;
    const auto [stop, failed] = std::from_chars(inner.data() + pos, inner.data() + end, value);
    if (end == pos || failed != std::errc() || stop != inner.data() + end)
      throw DataError(origin, "npy header: bad shape '" + inner + "'");
    shape.push_back(value);
    pos = end;
  }
  return shape;
}

// Kind letter (b, i, u, f, c) and a whole byte count after the byte-order mark.
size_t checked_item_size(const std::string& dtype, const std::filesystem::path& origin) {
  size_t size = 0;
  const char* digits = dtype.data() + 2;
  const auto [stop, failed] = std::from_chars(digits, dtype.data() + dtype.size(), size);
  const bool known_kind = dtype.size() >= 3 && std::strchr("biufc", dtype[1]) != nullptr && dtype[1] != '\0';
  if (!known_kind || failed != std::errc() || stop != dtype.data() + dtype.size() || size == 0 || size > 16)
    throw DataError(origin, "dtype '" + dtype + "' is not a plain numeric type");
  return size;
}

// Bytes the shape needs, or nullopt when that does not fit a size_t.
std::optional<size_t> data_bytes_of(const std::vector<size_t>& shape, size_t item_size) {
  size_t bytes = item_size;
  for (size_t extent : shape)
    if (__builtin_mul_overflow(bytes, extent, &bytes)) return std::nullopt;
  return bytes;
}
}  // namespace

size_t NpyArray::element_count() const {
  return std::accumulate(shape.begin(), shape.end(), size_t{1}, std::multiplies<>());
}

size_t NpyArray::item_size() const {
  size_t size = 0;
  if (dtype.size() < 3) return 0;
  std::from_chars(dtype.data() + 2, dtype.data() + dtype.size(), size);
  return size;
}

std::string shape_string(const std::vector<size_t>& shape) {
  std::string s = "(";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  if (shape.size() == 1) s += ",";
  return s + ")";
}

namespace {
// The header of a .npy whose first bytes are `head` (at least the magic, the
// version, the header's length and the header) and whose size is `total`:
// the array without its data, and where the data starts.
std::pair<NpyArray, size_t> parse_npy_header(std::string_view head, size_t total, const std::filesystem::path& origin) {
  if (head.size() < 10 || std::memcmp(head.data(), kMagic, 6) != 0) throw DataError(origin, "not a .npy file (bad magic)");
  const int major = static_cast<unsigned char>(head[6]);
  size_t header_len = 0, offset = 0;
  if (major == 1) {
    header_len = static_cast<unsigned char>(head[8]) | (static_cast<size_t>(static_cast<unsigned char>(head[9])) << 8);
    offset = 10;
  } else if (major == 2 || major == 3) {
    if (head.size() < 12) throw DataError(origin, "truncated .npy header");
    for (int b = 0; b < 4; ++b) header_len |= static_cast<size_t>(static_cast<unsigned char>(head[8 + b])) << (8 * b);
    offset = 12;
  } else {
    throw DataError(origin, "unsupported .npy version " + std::to_string(major));
  }
  if (offset + header_len > head.size()) throw DataError(origin, "truncated .npy header");
  const std::string header(head.substr(offset, header_len));
  NpyArray array;
  array.dtype = parse_descr(header_value(header, "descr", origin), origin);
  array.fortran_order = header_value(header, "fortran_order", origin).find("True") < 6;
  array.shape = parse_shape(header_value(header, "shape", origin), origin);
  if (array.dtype.size() < 3 || (array.dtype[0] != '<' && array.dtype[0] != '|'))
    throw DataError(origin, "dtype '" + array.dtype + "' is not a little-endian plain type");
  const std::optional<size_t> needed = data_bytes_of(array.shape, checked_item_size(array.dtype, origin));
  if (!needed) throw DataError(origin, "shape " + shape_string(array.shape) + " of " + array.dtype + " overflows any size");
  const size_t start = offset + header_len;
  if (total - start != *needed)
    throw DataError(origin, "data is " + std::to_string(total - start) + " bytes, shape " + shape_string(array.shape) +
                                " of " + array.dtype + " needs " + std::to_string(*needed));
  return {std::move(array), start};
}
}  // namespace

NpyArray parse_npy(std::string_view bytes, const std::filesystem::path& origin) {
  auto [array, start] = parse_npy_header(bytes, bytes.size(), origin);
  array.data.assign(bytes.begin() + static_cast<std::ptrdiff_t>(start), bytes.end());
  return array;
}

// The header first, then the data straight into the array: one copy of the
// bytes, not two (eval reads two .npy a scan).
NpyArray read_npy(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::error_code ec;
  const uintmax_t size = std::filesystem::file_size(file, ec);
  if (!in || ec) throw DataError(file, "cannot read the file");
  std::string head(static_cast<size_t>(std::min<uintmax_t>(size, 12)), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  if (head.size() >= 10 && std::memcmp(head.data(), kMagic, 6) == 0) {
    const int major = static_cast<unsigned char>(head[6]);
    size_t header_end = 10 + (static_cast<unsigned char>(head[8]) | (static_cast<size_t>(static_cast<unsigned char>(head[9])) << 8));
    if (major != 1 && head.size() == 12) {
      header_end = 12;
      for (int b = 0; b < 4; ++b) header_end += static_cast<size_t>(static_cast<unsigned char>(head[8 + b])) << (8 * b);
    }
    const size_t have = head.size();
    head.resize(static_cast<size_t>(std::min<uintmax_t>(size, header_end)));
    in.read(head.data() + have, static_cast<std::streamsize>(head.size() - have));
  }
  auto [array, start] = parse_npy_header(head, static_cast<size_t>(size), file);
  in.seekg(static_cast<std::streamoff>(start));
  array.data.resize(static_cast<size_t>(size) - start);
  in.read(array.data.data(), static_cast<std::streamsize>(array.data.size()));
  if (!in) throw DataError(file, "truncated while reading its data");
  return array;
}

std::string serialize_npy(const NpyArray& array) {
  std::string header = "{'descr': '" + array.dtype + "', 'fortran_order': " + (array.fortran_order ? "True" : "False") +
                       ", 'shape': " + shape_string(array.shape) + ", }";
  // Pad with spaces so the data starts on a 64-byte boundary, newline last.
  const size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header += '\n';
  std::string out(kMagic, 6);
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(header.size() & 0xFF);
  out += static_cast<char>((header.size() >> 8) & 0xFF);
  out += header;
  out.append(array.data.begin(), array.data.end());
  return out;
}

void write_npy(const std::filesystem::path& file, const NpyArray& array) {
  write_file_atomically(file, serialize_npy(array));
}

}  // namespace wildocc
