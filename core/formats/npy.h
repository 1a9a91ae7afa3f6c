#pragma once
// NumPy .npy arrays (format versions 1.0–3.0), read and written byte-exact.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace wildocc {

struct NpyArray {
  std::string dtype;           // NumPy descr, e.g. "<i8", "|u1", "<u2"
  std::vector<size_t> shape;
  bool fortran_order = false;
  std::vector<char> data;      // raw little-endian bytes, C order unless fortran_order

  size_t element_count() const;
  size_t item_size() const;
  template <typename T>
  const T* as() const { return reinterpret_cast<const T*>(data.data()); }
};

// Throws DataError naming `origin` for anything that is not a valid .npy.
NpyArray parse_npy(std::string_view bytes, const std::filesystem::path& origin);
NpyArray read_npy(const std::filesystem::path& file);
std::string serialize_npy(const NpyArray& array);
void write_npy(const std::filesystem::path& file, const NpyArray& array);  // atomic

template <typename T>
NpyArray make_npy(std::string dtype, std::vector<size_t> shape, const std::vector<T>& values) {
  NpyArray a{std::move(dtype), std::move(shape), false, {}};
  a.data.assign(reinterpret_cast<const char*>(values.data()),
                reinterpret_cast<const char*>(values.data()) + values.size() * sizeof(T));
  return a;
}

std::string shape_string(const std::vector<size_t>& shape);

}  // namespace wildocc
