#include "core/formats/ply_reader.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <optional>
#include <set>

#include "core/common/error.h"
#include "core/formats/header_text.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
constexpr size_t kMaxElements = size_t(1) << 31;  // instances one element may declare
constexpr size_t kMaxListLength = 1 << 16;         // items in one list (a face's corners)

enum class Encoding { Ascii, LittleEndian, BigEndian };

struct Property {
  std::string name;
  ScalarType type;             // the items' type for a list
  std::optional<ScalarType> length_type;  // set for a list
};

struct Element {
  std::string name;
  size_t count = 0;
  std::vector<Property> properties;
  bool has_list() const {
    return std::any_of(properties.begin(), properties.end(), [](const Property& p) { return p.length_type.has_value(); });
  }
};

struct Header {
  Encoding encoding = Encoding::Ascii;
  std::vector<Element> elements;
};

std::optional<ScalarType> ply_scalar(const std::string& name) {
  using K = ScalarKind;
  static const std::map<std::string, ScalarType> types = {
      {"char", {K::Signed, 1}},    {"int8", {K::Signed, 1}},     {"uchar", {K::Unsigned, 1}},  {"uint8", {K::Unsigned, 1}},
      {"short", {K::Signed, 2}},   {"int16", {K::Signed, 2}},    {"ushort", {K::Unsigned, 2}}, {"uint16", {K::Unsigned, 2}},
      {"int", {K::Signed, 4}},     {"int32", {K::Signed, 4}},    {"uint", {K::Unsigned, 4}},   {"uint32", {K::Unsigned, 4}},
      {"float", {K::Float, 4}},    {"float32", {K::Float, 4}},   {"double", {K::Float, 8}},    {"float64", {K::Float, 8}}};
  const auto it = types.find(name);
  return it == types.end() ? std::nullopt : std::optional(it->second);
}

Property parse_property(const std::vector<std::string>& w, const std::string& line, const fs::path& file) {
  const auto bad = [&] { return DataError(file, "PLY header: bad property line '" + shown(line) + "'"); };
  if (w.size() == 5 && w[1] == "list") {
    const auto length = ply_scalar(w[2]), item = ply_scalar(w[3]);
    if (!length || !item || length->kind == ScalarKind::Float) throw bad();
    return {w[4], *item, length};
  }
  const auto type = w.size() == 3 ? ply_scalar(w[1]) : std::nullopt;
  if (!type) throw bad();
  return {w[2], *type, std::nullopt};
}

void parse_header_line(const std::string& line, Header& h, std::optional<Encoding>& encoding, const fs::path& file) {
  const auto w = words_of(line);
  if (w.empty() || w[0] == "comment" || w[0] == "obj_info") return;  // obj_info is free text (CloudCompare, PCL)
  if (w[0] == "format") {
    if (w.size() != 3 || w[2] != "1.0") throw DataError(file, "PLY header: bad format line '" + shown(line) + "'");
    if (w[1] == "ascii") encoding = Encoding::Ascii;
    else if (w[1] == "binary_little_endian") encoding = Encoding::LittleEndian;
    else if (w[1] == "binary_big_endian") encoding = Encoding::BigEndian;
    else throw DataError(file, "PLY header: unknown format '" + shown(w[1]) + "'");
  } else if (w[0] == "element") {
    Element e;
    if (w.size() != 3 || !whole_number(w[2], e.count) || e.count > kMaxElements)
      throw DataError(file, "PLY header: bad element line '" + shown(line) + "'");
    e.name = w[1];
    for (const auto& other : h.elements)
      if (other.name == e.name) throw DataError(file, "PLY header: element '" + shown(e.name) + "' twice");
    h.elements.push_back(std::move(e));
  } else if (w[0] == "property") {
    if (h.elements.empty()) throw DataError(file, "PLY header: a property before any element");
    h.elements.back().properties.push_back(parse_property(w, line, file));
  } else {
    throw DataError(file, "PLY header: line '" + shown(line) + "' is not PLY");
  }
}

const Element& vertex_element(const Header& h, const fs::path& file) {
  for (const auto& e : h.elements) {
    if (e.name != "vertex") continue;
    if (e.has_list()) throw DataError(file, "PLY header: the vertex element has a list property");
    std::set<std::string> names;
    for (const auto& p : e.properties)
      if (!names.insert(p.name).second) throw DataError(file, "PLY header: vertex property '" + shown(p.name) + "' twice");
    return e;
  }
  throw DataError(file, "PLY header has no vertex element");
}

Header read_header(std::istream& in, const fs::path& file) {
  std::string line;
  if (!read_header_line(in, line, file) || line != "ply") throw DataError(file, "not a PLY file (no 'ply' magic)");
  Header h;
  std::optional<Encoding> encoding;
  for (size_t n = 0; n < kMaxHeaderLines; ++n) {
    if (!read_header_line(in, line, file)) break;
    if (words_of(line) == std::vector<std::string>{"end_header"}) {
      if (!encoding) throw DataError(file, "PLY header has no format line");
      h.encoding = *encoding;
      for (const auto& e : h.elements)
        if (e.count > 0 && e.properties.empty()) throw DataError(file, "PLY header: element '" + shown(e.name) + "' has no properties");
      vertex_element(h, file);
      return h;
    }
    parse_header_line(line, h, encoding, file);
  }
  throw DataError(file, "PLY header has no end_header");
}

// Reads the body element by element, in the header's order.
class BodyReader {
 public:
  BodyReader(std::istream& in, const Header& h, const fs::path& file)
      : in_(in), encoding_(h.encoding), file_(file), left_(bytes_left(in, file)), tokens_(in, file) {}

  // One scalar of `type` into `out`; the element's name and index only name
  // where a short body ended.
  void scalar(ScalarType type, uint8_t* out, const Element& e, size_t index) {
    if (encoding_ == Encoding::Ascii) {
      if (!tokens_.next(token_)) throw ended_inside(e, index);
      if (!store_number(token_, type, out))
        throw DataError(file_, "element '" + e.name + "' " + std::to_string(index) + ": '" + shown(token_) + "' is not a fitting number");
      return;
    }
    bytes(out, type.bytes, e, index);
    if (encoding_ == Encoding::BigEndian) std::reverse(out, out + type.bytes);
  }

  uint64_t list_length(const Property& p, const Element& e, size_t index) {
    uint8_t raw[8] = {};
    scalar(*p.length_type, raw, e, index);
    const double length = load_number(raw, *p.length_type);
    if (length < 0 || length > kMaxListLength)
      throw DataError(file_, "element '" + e.name + "' " + std::to_string(index) + ": list length " +
                                 std::to_string(static_cast<int64_t>(length)) + " is outside 0.." + std::to_string(kMaxListLength));
    return static_cast<uint64_t>(length);
  }

  // A vertex element's rows straight into the table (binary), or value by value (ASCII).
  void vertices(const Element& e, PointTable& t) {
    if (encoding_ != Encoding::Ascii && e.count > left_ / std::max<size_t>(t.stride, 1))
      throw DataError(file_, "PLY body is " + std::to_string(left_) + " bytes, shorter than its " + std::to_string(e.count) +
                                 " vertices of " + std::to_string(t.stride) + " bytes");
    // An ASCII value takes at least two bytes (digit and separator).
    if (encoding_ == Encoding::Ascii && e.count > (left_ / 2 + 1) / std::max<size_t>(t.columns.size(), 1))
      throw DataError(file_, "PLY body is " + std::to_string(left_) + " bytes, too short for its " + std::to_string(e.count) + " vertices");
    t.points = e.count;
    t.rows.resize(t.points * t.stride);
    if (encoding_ == Encoding::LittleEndian) return bytes(t.rows.data(), t.rows.size(), e, 0);
    for (size_t v = 0; v < e.count; ++v)
      for (const Column& c : t.columns) scalar(c.type, t.row(v) + c.offset, e, v);
  }

  void skip_scalars(const Element& e) {
    size_t stride = 0;
    for (const auto& p : e.properties) stride += p.type.bytes;
    if (encoding_ == Encoding::Ascii || e.has_list()) return skip_one_by_one(e);
    if (e.count > left_ / std::max<size_t>(stride, 1)) throw ended_inside(e, left_ / std::max<size_t>(stride, 1));
    in_.ignore(static_cast<std::streamsize>(e.count * stride));
    left_ -= e.count * stride;
  }

  // After the last element: nothing but whitespace may follow an ASCII body.
  void finish() {
    if (encoding_ == Encoding::Ascii && tokens_.next(token_))
      throw DataError(file_, "PLY body has values after its last element ('" + shown(token_) + "')");
  }

 private:
  void bytes(uint8_t* out, size_t n, const Element& e, size_t index) {
    if (n > left_ || !in_.read(reinterpret_cast<char*>(out), static_cast<std::streamsize>(n))) throw ended_inside(e, index);
    left_ -= n;
  }

  void skip_one_by_one(const Element& e) {
    uint8_t scratch[8];
    for (size_t i = 0; i < e.count; ++i)
      for (const auto& p : e.properties) {
        const uint64_t items = p.length_type ? list_length(p, e, i) : 1;
        for (uint64_t k = 0; k < items; ++k) scalar(p.type, scratch, e, i);
      }
  }

  DataError ended_inside(const Element& e, size_t index) const {
    return DataError(file_, "PLY body ends inside element '" + e.name + "' " + std::to_string(index) + " of " + std::to_string(e.count));
  }

  std::istream& in_;
  Encoding encoding_;
  const fs::path& file_;
  size_t left_;
  TokenReader tokens_;
  std::string token_;
};

PointTable vertex_table(const Element& vertex) {
  PointTable t;
  for (const auto& p : vertex.properties) t.add_column(p.name, p.type);
  return t;
}

bool is_index_list(const Property& p) {
  return p.length_type && (p.name == "vertex_indices" || p.name == "vertex_index") && p.type.kind != ScalarKind::Float;
}

// The face element's triangles; its other properties are read past.
std::vector<std::array<uint32_t, 3>> read_faces(BodyReader& body, const Element& e, const fs::path& file) {
  const auto indices = std::find_if(e.properties.begin(), e.properties.end(), is_index_list);
  if (indices == e.properties.end()) throw DataError(file, "PLY header: the face element has no vertex_indices list of integers");
  std::vector<std::array<uint32_t, 3>> faces;
  faces.reserve(std::min<size_t>(e.count, 1 << 20));
  uint8_t raw[8];
  for (size_t f = 0; f < e.count; ++f) {
    std::array<uint32_t, 3> face{};
    for (auto p = e.properties.begin(); p != e.properties.end(); ++p) {
      const uint64_t items = p->length_type ? body.list_length(*p, e, f) : 1;
      if (p == indices && items != 3) throw DataError(file, "face " + std::to_string(f) + " is not a triangle");
      for (uint64_t k = 0; k < items; ++k) {
        body.scalar(p->type, raw, e, f);
        if (p != indices) continue;
        const double index = load_number(raw, p->type);
        if (index < 0 || index > 4294967295.0) throw DataError(file, "face " + std::to_string(f) + " refers to a missing vertex");
        face[k] = static_cast<uint32_t>(index);
      }
    }
    faces.push_back(face);
  }
  return faces;
}

}  // namespace

PlyContents read_ply(const fs::path& file, bool with_faces) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw DataError(file, "cannot open the file");
  const Header header = read_header(in, file);
  BodyReader body(in, header, file);
  PlyContents out;
  for (const Element& e : header.elements) {
    if (e.name == "vertex") {
      out.vertices = vertex_table(e);
      body.vertices(e, out.vertices);
    } else if (e.name == "face" && with_faces) {
      out.faces = read_faces(body, e, file);
    } else {
      body.skip_scalars(e);
    }
  }
  body.finish();
  for (size_t f = 0; f < out.faces.size(); ++f)
    for (uint32_t v : out.faces[f])
      if (v >= out.vertices.points) throw DataError(file, "face " + std::to_string(f) + " refers to a missing vertex");
  return out;
}

}  // namespace wildocc
