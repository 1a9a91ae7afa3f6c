#include "core/formats/cloud_header_check.h"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/common/error.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
constexpr size_t kMaxHeaderLines = 1000;
constexpr size_t kMaxCount = size_t(1) << 31;  // elements or points a header may declare

std::vector<std::string> words_of(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// A header line as a message may show it: 60 characters, no control bytes.
std::string shown(const std::string& line) {
  std::string out = line.substr(0, 60);
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7F) c = '?';
  return out;
}

// Printable ASCII, first character not a space; a trailing CR (a file from
// Windows) is allowed.
bool plain_header_line(const std::string& line) {
  const size_t end = !line.empty() && line.back() == '\r' ? line.size() - 1 : line.size();
  if (end == 0 || line[0] == ' ') return false;
  for (size_t i = 0; i < end; ++i)
    if (static_cast<unsigned char>(line[i]) < 0x20 || static_cast<unsigned char>(line[i]) > 0x7E) return false;
  return true;
}

// Bytes after the header just read (0 when the header was the whole file).
size_t body_bytes(std::ifstream& in, const fs::path& file) {
  const std::streamoff at = in.tellg();
  const auto size = static_cast<std::streamoff>(fs::file_size(file));
  return at < 0 || at > size ? 0 : static_cast<size_t>(size - at);
}

bool whole_number(const std::string& text, size_t& value) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size();
}

// Bytes of a PLY scalar type, 0 for an unknown one.
size_t ply_type_size(const std::string& t) {
  static const std::map<std::string, size_t> sizes = {
      {"char", 1},  {"uchar", 1},  {"int8", 1},  {"uint8", 1},   {"short", 2},   {"ushort", 2},  {"int16", 2},
      {"uint16", 2}, {"int", 4},   {"uint", 4},  {"int32", 4},   {"uint32", 4},  {"float", 4},   {"float32", 4},
      {"double", 8}, {"float64", 8}};
  const auto it = sizes.find(t);
  return it == sizes.end() ? 0 : it->second;
}

struct PlyElement {
  std::string name;
  size_t count = 0;
  std::vector<std::string> properties;
  size_t stride = 0;     // bytes per element when no property is a list
  bool has_list = false;
};

void check_vertex_properties(const PlyElement& vertex, const fs::path& file) {
  const auto& p = vertex.properties;
  const std::set<std::string> names(p.begin(), p.end());
  if (names.size() != p.size()) throw DataError(file, "PLY header: a vertex property is declared twice");
  for (const char* axis : {"x", "y", "z"})
    if (!names.count(axis)) throw DataError(file, std::string("PLY header: the vertex element has no '") + axis + "'");
  // PCL packs red, green, blue (and alpha) into one field as they come: they must come together, in order.
  for (size_t i = 0; i < p.size(); ++i) {
    const bool colour = p[i] == "red" || p[i] == "green" || p[i] == "blue" || p[i] == "alpha";
    const bool starts_rgb = p[i] == "red" && i + 2 < p.size() && p[i + 1] == "green" && p[i + 2] == "blue";
    if (colour && !starts_rgb) throw DataError(file, "PLY header: colour properties must be red, green, blue (alpha), in that order");
    if (starts_rgb) i += 2 + (i + 3 < p.size() && p[i + 3] == "alpha");
  }
}

void check_ply_element(const PlyElement& e, bool mesh, const fs::path& file) {
  if (e.name == "vertex") {
    if (e.has_list) throw DataError(file, "PLY header: the vertex element has a list property");
    check_vertex_properties(e, file);
  } else if (e.name == "face") {
    if (!mesh) return;  // a cloud's faces are not read
    if (e.properties.size() != 1 || (e.properties[0] != "vertex_indices" && e.properties[0] != "vertex_index") || !e.has_list)
      throw DataError(file, "PLY header: the face element must hold one list, vertex_indices");
  } else {
    throw DataError(file, "PLY header: element '" + e.name + "' is not read here (vertex and face only)");
  }
}
}  // namespace

void check_ply_header(const fs::path& file, bool mesh) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || words_of(line) != std::vector<std::string>{"ply"}) throw DataError(file, "not a PLY file (no 'ply' magic)");
  std::string format;
  std::vector<PlyElement> elements;
  std::optional<size_t> cols, rows;
  bool ended = false;
  for (size_t n = 0; n < kMaxHeaderLines && std::getline(in, line); ++n) {
    const auto w = words_of(line);
    if (w.empty() || w[0] == "comment") continue;
    // PCL's parser asserts that an obj_info line starts with its keyword, and
    // splits on other whitespace than we do (form feeds, NULs: fuzz_ply_cloud):
    // a header line is printable ASCII that starts with its keyword.
    if (!plain_header_line(line)) throw DataError(file, "PLY header: line '" + shown(line) + "' is not plain ASCII words");
    if (w[0] == "end_header" && w.size() == 1) {
      ended = true;
      break;
    }
    if (w[0] == "format") {
      if (w.size() != 3 || w[2] != "1.0" || (w[1] != "ascii" && w[1] != "binary_little_endian" && w[1] != "binary_big_endian"))
        throw DataError(file, "PLY header: bad format line '" + shown(line) + "'");
      format = w[1];
    } else if (w[0] == "element") {
      PlyElement e;
      if (w.size() != 3 || !whole_number(w[2], e.count) || e.count > kMaxCount)
        throw DataError(file, "PLY header: bad element line '" + shown(line) + "'");
      e.name = w[1];
      elements.push_back(e);
    } else if (w[0] == "property") {
      if (elements.empty()) throw DataError(file, "PLY header: a property before any element");
      PlyElement& e = elements.back();
      const bool list = w.size() == 5 && w[1] == "list";
      if (list ? (!ply_type_size(w[2]) || !ply_type_size(w[3])) : (w.size() != 3 || !ply_type_size(w[1])))
        throw DataError(file, "PLY header: bad property line '" + shown(line) + "'");
      e.properties.push_back(w.back());
      e.has_list = e.has_list || list;
      if (!list) e.stride += ply_type_size(w[1]);
    } else if (w[0] == "obj_info") {
      // PCL reads num_cols / num_rows as an organized cloud's shape and
      // asserts when they do not match the vertex count; other obj_info
      // lines (CloudCompare's "Generated by …") are free text.
      if (w.size() >= 2 && (w[1] == "num_cols" || w[1] == "num_rows")) {
        size_t value = 0;
        if (w.size() != 3 || !whole_number(w[2], value)) throw DataError(file, "PLY header: bad line '" + shown(line) + "'");
        (w[1] == "num_cols" ? cols : rows) = value;
      }
    } else {
      throw DataError(file, "PLY header: line '" + shown(line) + "' is not read here");
    }
  }
  if (!ended) throw DataError(file, "PLY header has no end_header");
  if (format.empty()) throw DataError(file, "PLY header has no format line");
  if (elements.empty() || elements[0].name != "vertex") throw DataError(file, "PLY header: the first element must be vertex");
  if ((cols || rows) && (!cols || !rows || *cols == 0 || *rows > elements[0].count / *cols || *cols * *rows != elements[0].count))
    throw DataError(file, "PLY header: obj_info num_cols × num_rows is not the vertex count");
  std::set<std::string> seen;
  for (const auto& e : elements) {
    if (!seen.insert(e.name).second) throw DataError(file, "PLY header: element '" + e.name + "' twice");
    check_ply_element(e, mesh, file);
  }
  if (format == "ascii") return;
  // The vertices' bytes, at least, must be there (faces vary in length).
  const size_t body = body_bytes(in, file);
  const PlyElement& vertex = elements[0];
  if (vertex.count > body / std::max<size_t>(vertex.stride, 1))
    throw DataError(file, "PLY body is " + std::to_string(body) + " bytes, shorter than its " + std::to_string(vertex.count) +
                              " vertices of " + std::to_string(vertex.stride) + " bytes");
}

void check_pcd_header(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  std::map<std::string, std::vector<std::string>> keys;
  static const std::set<std::string> known = {"VERSION", "FIELDS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
  for (size_t n = 0; n < kMaxHeaderLines && std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    auto w = words_of(line);
    if (w.empty()) continue;
    if (!known.count(w[0])) throw DataError(file, "PCD header: unknown line '" + shown(line) + "'");
    if (keys.count(w[0])) throw DataError(file, "PCD header: " + w[0] + " twice");
    const std::string key = w[0];
    w.erase(w.begin());
    keys[key] = w;
    if (key == "DATA") break;
  }
  for (const char* key : {"FIELDS", "SIZE", "TYPE", "WIDTH", "HEIGHT", "DATA"})
    if (!keys.count(key)) throw DataError(file, std::string("not a PCD file: header lacks ") + key);
  const size_t fields = keys["FIELDS"].size();
  if (fields == 0 || fields > 256 || keys["SIZE"].size() != fields || keys["TYPE"].size() != fields ||
      (keys.count("COUNT") && keys["COUNT"].size() != fields))
    throw DataError(file, "PCD header: FIELDS, SIZE, TYPE and COUNT differ in length");
  size_t point_bytes = 0;
  for (size_t f = 0; f < fields; ++f) {
    size_t size = 0, count = 1;
    const std::string& type = keys["TYPE"][f];
    if (!whole_number(keys["SIZE"][f], size) || (size != 1 && size != 2 && size != 4 && size != 8) ||
        (type != "I" && type != "U" && type != "F") || (type == "F" && size < 4))
      throw DataError(file, "PCD header: field " + keys["FIELDS"][f] + " has a bad SIZE or TYPE");
    if (keys.count("COUNT") && (!whole_number(keys["COUNT"][f], count) || count == 0 || count > 4096))
      throw DataError(file, "PCD header: field " + keys["FIELDS"][f] + " has a bad COUNT");
    point_bytes += size * count;
  }
  size_t width = 0, height = 0, points = 0;
  if (keys["WIDTH"].size() != 1 || !whole_number(keys["WIDTH"][0], width) || keys["HEIGHT"].size() != 1 ||
      !whole_number(keys["HEIGHT"][0], height) || width == 0 || height == 0 || width > kMaxCount / height)
    throw DataError(file, "PCD header: WIDTH and HEIGHT must be positive whole numbers");
  if (keys.count("POINTS") && (keys["POINTS"].size() != 1 || !whole_number(keys["POINTS"][0], points) || points != width * height))
    throw DataError(file, "PCD header: POINTS is not WIDTH × HEIGHT");
  if (keys["DATA"].size() != 1) throw DataError(file, "PCD header: DATA has no kind");
  const std::string& kind = keys["DATA"][0];
  if (kind != "ascii" && kind != "binary" && kind != "binary_compressed")
    throw DataError(file, "PCD header: unknown DATA kind '" + kind + "'");
  if (kind != "binary") return;
  const size_t body = body_bytes(in, file);
  if (width * height > body / point_bytes)
    throw DataError(file, "PCD body is " + std::to_string(body) + " bytes, shorter than its " +
                              std::to_string(width * height) + " points of " + std::to_string(point_bytes) + " bytes");
}

}  // namespace wildocc
