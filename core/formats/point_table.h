#pragma once
// The points of a PLY vertex element or a PCD body as their file lays them
// out: one row of `stride` bytes per point, each column a scalar type at an
// offset, in this machine's byte order. The PLY and PCD readers fill one;
// cloud_from_table turns it into a PointCloud, the same way for both formats.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/formats/cloud_io.h"

namespace wildocc {

enum class ScalarKind : uint8_t { Signed, Unsigned, Float };

struct ScalarType {
  ScalarKind kind = ScalarKind::Float;
  uint8_t bytes = 4;  // 1, 2, 4 or 8; a Float is 4 or 8
};

struct Column {
  std::string name;
  ScalarType type;
  uint32_t count = 1;  // values per point (PCD's COUNT)
  size_t offset = 0;   // within a row
  size_t bytes() const { return size_t(type.bytes) * count; }
};

struct PointTable {
  std::vector<Column> columns;
  size_t stride = 0;
  size_t points = 0;
  std::vector<uint8_t> rows;  // points × stride bytes

  void add_column(std::string name, ScalarType type, uint32_t count = 1);
  // The first column of that name, or null.
  const Column* find(std::string_view name) const;
  uint8_t* row(size_t point) { return rows.data() + point * stride; }
  double value(size_t point, const Column& column, size_t element = 0) const;
  uint32_t raw_bits(size_t point, const Column& column) const;  // a 4-byte column as stored
};

// Reads the number `token` as `type` into `out` (type.bytes bytes); false
// when it is not a number of that type or does not fit it.
bool store_number(std::string_view token, ScalarType type, uint8_t* out);
double load_number(const uint8_t* in, ScalarType type);

// x, y, z (any numeric type), intensity, colour (red/green/blue or a packed
// rgb/rgba), label and scan. Throws DataError naming `file` for a missing
// axis, a non-finite coordinate, or a label or scan that is not a fitting
// whole number.
PointCloud cloud_from_table(const PointTable& table, const std::filesystem::path& file);

}  // namespace wildocc
