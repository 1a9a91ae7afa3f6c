#include "core/formats/point_table.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "core/common/error.h"

namespace wildocc {
namespace fs = std::filesystem;

void PointTable::add_column(std::string name, ScalarType type, uint32_t count) {
  Column column{std::move(name), type, count, stride};
  stride += column.bytes();
  columns.push_back(std::move(column));
}

const Column* PointTable::find(std::string_view name) const {
  for (const auto& c : columns)
    if (c.name == name) return &c;
  return nullptr;
}

double PointTable::value(size_t point, const Column& column, size_t element) const {
  return load_number(rows.data() + point * stride + column.offset + element * column.type.bytes, column.type);
}

uint32_t PointTable::raw_bits(size_t point, const Column& column) const {
  uint32_t bits = 0;
  std::memcpy(&bits, rows.data() + point * stride + column.offset, sizeof bits);
  return bits;
}

namespace {

template <typename T>
void put(uint8_t* out, T value) {
  std::memcpy(out, &value, sizeof value);
}

template <typename T>
T take(const uint8_t* in) {
  T value;
  std::memcpy(&value, in, sizeof value);
  return value;
}

template <typename T, typename Wide>
bool store_if_fits(Wide value, uint8_t* out) {
  if (value < static_cast<Wide>(std::numeric_limits<T>::min()) || value > static_cast<Wide>(std::numeric_limits<T>::max()))
    return false;
  put(out, static_cast<T>(value));
  return true;
}

template <typename Wide>
bool parse_whole(std::string_view token, Wide& value) {
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  return error == std::errc() && end == token.data() + token.size();
}

// A whole number as the integer type of `bytes` bytes (Wide for 8).
template <typename Wide, typename T1, typename T2, typename T4>
bool store_whole(std::string_view token, uint8_t bytes, uint8_t* out) {
  Wide value = 0;
  if (!parse_whole(token, value)) return false;
  switch (bytes) {
    case 1: return store_if_fits<T1>(value, out);
    case 2: return store_if_fits<T2>(value, out);
    case 4: return store_if_fits<T4>(value, out);
    default: put(out, value); return true;
  }
}

}  // namespace

bool store_number(std::string_view token, ScalarType type, uint8_t* out) {
  switch (type.kind) {
    case ScalarKind::Float: {
      double value = 0;
      // from_chars reads "nan" and "inf" too; coordinates are checked later.
      if (!parse_whole(token, value)) return false;
      type.bytes == 4 ? put(out, static_cast<float>(value)) : put(out, value);
      return true;
    }
    case ScalarKind::Signed: return store_whole<int64_t, int8_t, int16_t, int32_t>(token, type.bytes, out);
    case ScalarKind::Unsigned: return store_whole<uint64_t, uint8_t, uint16_t, uint32_t>(token, type.bytes, out);
  }
  return false;
}

double load_number(const uint8_t* in, ScalarType type) {
  switch (type.kind) {
    case ScalarKind::Float: return type.bytes == 4 ? take<float>(in) : take<double>(in);
    case ScalarKind::Signed:
      switch (type.bytes) {
        case 1: return take<int8_t>(in);
        case 2: return take<int16_t>(in);
        case 4: return take<int32_t>(in);
        default: return static_cast<double>(take<int64_t>(in));
      }
    case ScalarKind::Unsigned:
      switch (type.bytes) {
        case 1: return take<uint8_t>(in);
        case 2: return take<uint16_t>(in);
        case 4: return take<uint32_t>(in);
        default: return static_cast<double>(take<uint64_t>(in));
      }
  }
  return 0;
}

namespace {

const Column& single_value(const Column& c, const fs::path& file) {
  if (c.count != 1) throw DataError(file, "field '" + c.name + "' has " + std::to_string(c.count) + " values per point, not 1");
  return c;
}

// A whole number in [0, max] from an integer column.
uint32_t whole_value(const PointTable& t, size_t point, const Column& c, double max, const fs::path& file) {
  const double v = t.value(point, c);
  if (v < 0 || v > max) {
    // As a double: an int64_t cast of a uint64 label past 2^63 is undefined (fuzz_pcd, F12).
    char shown[48];
    std::snprintf(shown, sizeof shown, "%.0f", v);
    throw DataError(file, "point " + std::to_string(point) + ": " + c.name + " " + shown + " is outside 0.." +
                              std::to_string(static_cast<uint64_t>(max)));
  }
  return static_cast<uint32_t>(v);
}

const Column* integer_column(const PointTable& t, std::string_view name, const fs::path& file) {
  const Column* c = t.find(name);
  if (c && c->type.kind == ScalarKind::Float) throw DataError(file, "field '" + c->name + "' is not an integer");
  return c ? &single_value(*c, file) : nullptr;
}

void read_positions(const PointTable& t, PointCloud& out, const fs::path& file) {
  const Column* axes[3] = {t.find("x"), t.find("y"), t.find("z")};
  for (const Column* a : axes)
    if (!a) throw DataError(file, "cloud has no x, y, z fields");
  for (const Column* a : axes) single_value(*a, file);
  out.positions.resize(t.points);
  for (size_t p = 0; p < t.points; ++p)
    for (size_t a = 0; a < 3; ++a) {
      const float v = static_cast<float>(t.value(p, *axes[a]));
      if (!std::isfinite(v)) throw DataError(file, "point " + std::to_string(p) + " has a NaN or infinite coordinate");
      out.positions[p][a] = v;
    }
}

uint8_t colour_channel(double v, ScalarKind kind) {
  // Float channels are 0..1 (as MeshLab writes them); integer channels 0..255.
  const double scaled = kind == ScalarKind::Float ? v * 255.0 : v;
  return static_cast<uint8_t>(std::clamp(std::isnan(scaled) ? 0.0 : std::round(scaled), 0.0, 255.0));
}

void read_colours(const PointTable& t, PointCloud& out, const fs::path& file) {
  const Column* channels[3] = {t.find("red"), t.find("green"), t.find("blue")};
  const int present = (channels[0] != nullptr) + (channels[1] != nullptr) + (channels[2] != nullptr);
  if (present == 3) {
    for (const Column* c : channels) single_value(*c, file);
    out.colors.resize(t.points);
    for (size_t p = 0; p < t.points; ++p)
      for (size_t k = 0; k < 3; ++k) out.colors[p][k] = colour_channel(t.value(p, *channels[k]), channels[k]->type.kind);
    return;
  }
  if (present != 0) throw DataError(file, "colour needs all of red, green and blue");
  const Column* packed = t.find("rgb");
  if (!packed) packed = t.find("rgba");
  if (!packed) return;
  if (single_value(*packed, file).type.bytes != 4) throw DataError(file, "field '" + packed->name + "' is not 4 bytes");
  out.colors.resize(t.points);
  for (size_t p = 0; p < t.points; ++p) {  // PCL's packing: 0x(AA)RRGGBB
    const uint32_t bits = t.raw_bits(p, *packed);
    out.colors[p] = {static_cast<uint8_t>(bits >> 16), static_cast<uint8_t>(bits >> 8), static_cast<uint8_t>(bits)};
  }
}

}  // namespace

PointCloud cloud_from_table(const PointTable& t, const fs::path& file) {
  PointCloud out;
  read_positions(t, out, file);
  if (const Column* c = t.find("intensity")) {
    single_value(*c, file);
    out.intensity.resize(t.points);
    for (size_t p = 0; p < t.points; ++p) out.intensity[p] = static_cast<float>(t.value(p, *c));
  }
  read_colours(t, out, file);
  if (const Column* c = integer_column(t, "label", file)) {
    out.labels.resize(t.points);
    for (size_t p = 0; p < t.points; ++p) out.labels[p] = static_cast<uint16_t>(whole_value(t, p, *c, 65535, file));
  }
  if (const Column* c = integer_column(t, "scan", file)) {
    out.source_scan.resize(t.points);
    for (size_t p = 0; p < t.points; ++p) out.source_scan[p] = whole_value(t, p, *c, 4294967295.0, file);
  }
  return out;
}

}  // namespace wildocc
