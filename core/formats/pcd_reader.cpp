#include "core/formats/pcd_reader.h"

#include <lzf.h>  // liblzf, the LZF of PCL's binary_compressed

#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <set>

#include "core/common/error.h"
#include "core/formats/header_text.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
constexpr size_t kMaxPoints = size_t(1) << 31;
constexpr size_t kMaxFields = 256;
constexpr size_t kMaxFieldCount = 4096;
// LZF turns at most 3 bytes into 264 (a long back reference), so no honest
// body decompresses to more than 88 times its size.
constexpr size_t kMaxLzfRatio = 88;

using Keys = std::map<std::string, std::vector<std::string>>;

Keys read_header(std::istream& in, const fs::path& file) {
  static const std::set<std::string> known = {"VERSION", "FIELDS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
  Keys keys;
  std::string line;
  for (size_t n = 0; n < kMaxHeaderLines && read_header_line(in, line, file);) {
    auto w = words_of(line);
    if (w.empty() || w[0][0] == '#') continue;
    ++n;
    if (!known.count(w[0])) throw DataError(file, "PCD header: unknown line '" + shown(line) + "'");
    if (keys.count(w[0])) throw DataError(file, "PCD header: " + w[0] + " twice");
    const std::string key = w[0];
    w.erase(w.begin());
    keys[key] = std::move(w);
    if (key == "DATA") return keys;
  }
  throw DataError(file, keys.empty() ? "not a PCD file" : "PCD header has no DATA line");
}

ScalarType pcd_type(const std::string& size_text, const std::string& type, const std::string& field, const fs::path& file) {
  size_t size = 0;
  const bool ok = whole_number(size_text, size) && (size == 1 || size == 2 || size == 4 || size == 8) &&
                  (type == "I" || type == "U" || (type == "F" && size >= 4));
  if (!ok) throw DataError(file, "PCD header: field " + shown(field) + " has a bad SIZE or TYPE");
  const ScalarKind kind = type == "F" ? ScalarKind::Float : type == "I" ? ScalarKind::Signed : ScalarKind::Unsigned;
  return {kind, static_cast<uint8_t>(size)};
}

PointTable columns_of(Keys& keys, const fs::path& file) {
  for (const char* key : {"FIELDS", "SIZE", "TYPE", "WIDTH", "HEIGHT"})
    if (!keys.count(key)) throw DataError(file, std::string("PCD header lacks ") + key);
  const auto& names = keys["FIELDS"];
  const size_t fields = names.size();
  if (fields == 0 || fields > kMaxFields || keys["SIZE"].size() != fields || keys["TYPE"].size() != fields ||
      (keys.count("COUNT") && keys["COUNT"].size() != fields))
    throw DataError(file, "PCD header: FIELDS, SIZE, TYPE and COUNT differ in length");
  PointTable t;
  std::set<std::string> seen;
  for (size_t f = 0; f < fields; ++f) {
    if (names[f] != "_" && !seen.insert(names[f]).second) throw DataError(file, "PCD header: field " + shown(names[f]) + " twice");
    size_t count = 1;
    if (keys.count("COUNT") && (!whole_number(keys["COUNT"][f], count) || count == 0 || count > kMaxFieldCount))
      throw DataError(file, "PCD header: field " + shown(names[f]) + " has a bad COUNT");
    t.add_column(names[f], pcd_type(keys["SIZE"][f], keys["TYPE"][f], names[f], file), static_cast<uint32_t>(count));
  }
  return t;
}

size_t point_count(Keys& keys, const fs::path& file) {
  size_t width = 0, height = 0, points = 0;
  if (keys["WIDTH"].size() != 1 || !whole_number(keys["WIDTH"][0], width) || keys["HEIGHT"].size() != 1 ||
      !whole_number(keys["HEIGHT"][0], height) || (height != 0 && width > kMaxPoints / height))
    throw DataError(file, "PCD header: WIDTH and HEIGHT must be whole numbers with a product up to 2^31");
  if (keys.count("POINTS") && (keys["POINTS"].size() != 1 || !whole_number(keys["POINTS"][0], points) || points != width * height))
    throw DataError(file, "PCD header: POINTS is not WIDTH × HEIGHT");
  return width * height;
}

void read_binary(std::istream& in, PointTable& t, size_t left, const fs::path& file) {
  if (t.points > left / t.stride)
    throw DataError(file, "PCD body is " + std::to_string(left) + " bytes, shorter than its " + std::to_string(t.points) +
                              " points of " + std::to_string(t.stride) + " bytes");
  t.rows.resize(t.points * t.stride);
  if (!in.read(reinterpret_cast<char*>(t.rows.data()), static_cast<std::streamsize>(t.rows.size())))
    throw DataError(file, "PCD body could not be read");
}

uint32_t read_u32(std::istream& in) {
  uint32_t v = 0;
  in.read(reinterpret_cast<char*>(&v), sizeof v);
  return v;
}

// PCL's binary_compressed: compressed and raw sizes (uint32 each), then LZF
// data that unpacks to each field's values for all points, field after field;
// padding fields ("_") are left out of it.
void read_compressed(std::istream& in, PointTable& t, size_t left, const fs::path& file) {
  if (left < 8) throw DataError(file, "PCD body has no compressed sizes");
  const size_t packed = read_u32(in), raw = read_u32(in);
  size_t unpadded = 0;
  for (const Column& c : t.columns) unpadded += c.name == "_" ? 0 : c.bytes();
  const size_t expected = t.points * unpadded;
  if (raw != expected)
    throw DataError(file, "PCD body unpacks to " + std::to_string(raw) + " bytes, not the " + std::to_string(expected) + " its points need");
  if (packed > left - 8) throw DataError(file, "PCD body is shorter than its " + std::to_string(packed) + " compressed bytes");
  if (raw > packed * kMaxLzfRatio) throw DataError(file, "PCD body claims more than LZF can unpack from its size");
  t.rows.assign(t.points * t.stride, 0);
  if (raw == 0) return;
  std::vector<char> compressed(packed);
  if (!in.read(compressed.data(), static_cast<std::streamsize>(packed))) throw DataError(file, "PCD body could not be read");
  std::vector<uint8_t> fields(raw);
  const unsigned got = lzf_decompress(compressed.data(), static_cast<unsigned>(packed), fields.data(), static_cast<unsigned>(raw));
  if (got != raw) throw DataError(file, "PCD body is not valid LZF data");
  size_t block = 0;
  for (const Column& c : t.columns) {
    if (c.name == "_") continue;
    for (size_t p = 0; p < t.points; ++p) std::memcpy(t.row(p) + c.offset, fields.data() + block + p * c.bytes(), c.bytes());
    block += t.points * c.bytes();
  }
}

bool is_packed_colour(const Column& c) {
  return (c.name == "rgb" || c.name == "rgba") && c.type.bytes == 4 && c.count == 1;
}

void read_ascii(std::istream& in, PointTable& t, size_t left, const fs::path& file) {
  size_t values_per_point = 0;
  for (const Column& c : t.columns) values_per_point += c.count;
  // A value takes at least two bytes (digit and separator).
  if (t.points > (left / 2 + 1) / values_per_point)
    throw DataError(file, "PCD body is " + std::to_string(left) + " bytes, too short for its " + std::to_string(t.points) + " points");
  t.rows.resize(t.points * t.stride);
  TokenReader tokens(in, file);
  std::string token;
  for (size_t p = 0; p < t.points; ++p)
    for (const Column& c : t.columns)
      for (uint32_t k = 0; k < c.count; ++k) {
        if (!tokens.next(token)) throw DataError(file, "PCD body ends inside point " + std::to_string(p) + " of " + std::to_string(t.points));
        uint8_t* out = t.row(p) + c.offset + size_t(k) * c.type.bytes;
        // PCL writes a float rgb field as the integer of its bits.
        const bool ok = (is_packed_colour(c) && store_number(token, {ScalarKind::Unsigned, 4}, out)) || store_number(token, c.type, out);
        if (!ok) throw DataError(file, "point " + std::to_string(p) + ": '" + shown(token) + "' is not a fitting " + c.name);
      }
  if (tokens.next(token)) throw DataError(file, "PCD body has values after its last point ('" + shown(token) + "')");
}

}  // namespace

PointTable read_pcd(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw DataError(file, "cannot open the file");
  Keys keys = read_header(in, file);
  PointTable t = columns_of(keys, file);
  t.points = point_count(keys, file);
  if (keys["DATA"].size() != 1) throw DataError(file, "PCD header: DATA has no kind");
  const std::string& kind = keys["DATA"][0];
  const size_t left = bytes_left(in, file);
  if (kind == "binary") read_binary(in, t, left, file);
  else if (kind == "binary_compressed") read_compressed(in, t, left, file);
  else if (kind == "ascii") read_ascii(in, t, left, file);
  else throw DataError(file, "PCD header: unknown DATA kind '" + shown(kind) + "'");
  return t;
}

}  // namespace wildocc
