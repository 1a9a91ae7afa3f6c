#include "core/ontology/ontology.h"

#include <yaml-cpp/yaml.h>

#include <set>

#include "core/common/atomic_file.h"
#include "core/common/error.h"

namespace wildocc {
extern const std::string_view embedded_default_ontology;

namespace {

Rgb parse_color(const YAML::Node& node, const std::filesystem::path& origin, const std::string& who) {
  if (!node || !node.IsSequence() || node.size() != 3)
    throw DataError(origin, who + ": color must be a list of 3 numbers 0..255");
  Rgb rgb{};
  for (size_t c = 0; c < 3; ++c) {
    int v = node[c].as<int>();
    if (v < 0 || v > 255) throw DataError(origin, who + ": color component " + std::to_string(v) + " out of 0..255");
    rgb[c] = static_cast<uint8_t>(v);
  }
  return rgb;
}

std::string required_name(const YAML::Node& entry, const std::filesystem::path& origin, const std::string& who) {
  if (!entry["name"]) throw DataError(origin, who + ": missing name");
  auto name = entry["name"].as<std::string>();
  if (name.empty()) throw DataError(origin, who + ": empty name");
  return name;
}

std::vector<OccupancyClass> parse_occupancy(const YAML::Node& list, const std::filesystem::path& origin) {
  if (!list || !list.IsSequence() || list.size() == 0)
    throw DataError(origin, "occupancy_classes: missing or empty list");
  std::vector<OccupancyClass> out;
  std::set<int> ids;
  std::set<std::string> names;
  for (const auto& entry : list) {
    if (!entry["id"]) throw DataError(origin, "occupancy_classes: entry without id");
    int id = entry["id"].as<int>();
    std::string who = "occupancy class " + std::to_string(id);
    if (id < 0 || id > 255) throw DataError(origin, who + ": id outside 0..255");
    if (!ids.insert(id).second) throw DataError(origin, who + ": duplicate id");
    OccupancyClass cls{static_cast<uint8_t>(id), required_name(entry, origin, who),
                       parse_color(entry["color"], origin, who),
                       entry["evaluated"] ? entry["evaluated"].as<bool>() : false};
    if (!names.insert(cls.name).second) throw DataError(origin, who + ": duplicate name " + cls.name);
    out.push_back(cls);
  }
  if (!ids.count(kEmpty)) throw DataError(origin, "occupancy_classes: class 0 (empty) is required");
  if (!ids.count(kIgnore)) throw DataError(origin, "occupancy_classes: class 255 (ignore) is required");
  return out;
}

uint8_t parse_target(const YAML::Node& node, const std::vector<OccupancyClass>& occupancy,
                     const std::filesystem::path& origin, const std::string& who) {
  if (!node) throw DataError(origin, who + ": missing occupancy");
  auto target = node.as<std::string>();
  for (const auto& cls : occupancy)
    if (cls.name == target || std::to_string(cls.id) == target) return cls.id;
  throw DataError(origin, who + ": occupancy '" + target + "' is not an occupancy class");
}

std::vector<RawClass> parse_raw(const YAML::Node& list, const std::vector<OccupancyClass>& occupancy,
                                const std::filesystem::path& origin) {
  if (!list || !list.IsSequence() || list.size() == 0)
    throw DataError(origin, "raw_classes: missing or empty list");
  std::vector<RawClass> out;
  std::set<int> ids;
  for (const auto& entry : list) {
    if (!entry["id"]) throw DataError(origin, "raw_classes: entry without id");
    int id = entry["id"].as<int>();
    std::string who = "raw class " + std::to_string(id);
    if (id < 0 || id >= 0xFFFF) throw DataError(origin, who + ": id outside 0..65534");
    if (!ids.insert(id).second) throw DataError(origin, who + ": duplicate id");
    RawClass cls;
    cls.id = static_cast<uint16_t>(id);
    cls.name = required_name(entry, origin, who);
    cls.color = parse_color(entry["color"], origin, who);
    cls.occupancy = parse_target(entry["occupancy"], occupancy, origin, who);
    cls.dynamic = entry["dynamic"] ? entry["dynamic"].as<bool>() : false;
    if (cls.occupancy == kEmpty) throw DataError(origin, who + ": a labelled point cannot map to empty");
    out.push_back(cls);
  }
  return out;
}

}  // namespace

const Ontology& Ontology::default_ontology() {
  static const Ontology ontology = parse(embedded_default_ontology, "<built-in rellis3d.yaml>");
  return ontology;
}

Ontology Ontology::load(const std::filesystem::path& yaml_file) { return parse(read_file(yaml_file), yaml_file); }

Ontology Ontology::parse(std::string_view yaml_text, const std::filesystem::path& origin) {
  Ontology ontology;
  try {
    YAML::Node root = YAML::Load(std::string(yaml_text));
    if (!root.IsMap()) throw DataError(origin, "not a YAML mapping");
    ontology.name_ = root["name"] ? root["name"].as<std::string>() : origin.stem().string();
    ontology.occupancy_ = parse_occupancy(root["occupancy_classes"], origin);
    ontology.raw_ = parse_raw(root["raw_classes"], ontology.occupancy_, origin);
  } catch (const YAML::Exception& e) {
    throw DataError(origin, std::string("invalid YAML: ") + e.what());
  }
  ontology.build_lookups();
  return ontology;
}

void Ontology::build_lookups() {
  raw_lookup_.assign(65536, kUnknown);
  for (size_t i = 0; i < raw_.size(); ++i) raw_lookup_[raw_[i].id] = static_cast<uint16_t>(i);
  occupancy_lookup_.fill(kUnknown);
  for (size_t i = 0; i < occupancy_.size(); ++i) occupancy_lookup_[occupancy_[i].id] = static_cast<uint16_t>(i);
}

const RawClass* Ontology::find_raw(uint16_t id) const {
  return raw_lookup_[id] == kUnknown ? nullptr : &raw_[raw_lookup_[id]];
}
const RawClass* Ontology::find_raw(std::string_view name) const {
  for (const auto& cls : raw_)
    if (cls.name == name) return &cls;
  return nullptr;
}
const OccupancyClass* Ontology::find_occupancy(uint8_t id) const {
  return occupancy_lookup_[id] == kUnknown ? nullptr : &occupancy_[occupancy_lookup_[id]];
}
const OccupancyClass* Ontology::find_occupancy(std::string_view name) const {
  for (const auto& cls : occupancy_)
    if (cls.name == name) return &cls;
  return nullptr;
}

uint8_t Ontology::to_occupancy(uint16_t raw_id) const {
  const RawClass* cls = find_raw(raw_id);
  return cls ? cls->occupancy : kIgnore;
}

uint16_t Ontology::raw_id(std::string_view name) const {
  const RawClass* cls = find_raw(name);
  if (!cls) throw Error("ontology " + name_ + " has no class '" + std::string(name) + "'");
  return cls->id;
}

std::vector<uint8_t> Ontology::evaluated_ids() const {
  std::vector<uint8_t> ids;
  for (const auto& cls : occupancy_)
    if (cls.evaluated) ids.push_back(cls.id);
  return ids;
}

}  // namespace wildocc
