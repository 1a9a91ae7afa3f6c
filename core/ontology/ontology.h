#pragma once
// The dataset ontology (raw RELLIS-3D classes) and the WildOcc occupancy
// classes, loaded from a YAML data file and validated on load.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace wildocc {

using Rgb = std::array<uint8_t, 3>;

// Occupancy ids used everywhere in grids (SPEC §1: 0 empty, 1..7, 8 other, 255 ignore).
inline constexpr uint8_t kEmpty = 0;
inline constexpr uint8_t kIgnore = 255;

struct RawClass {
  uint16_t id = 0;
  std::string name;
  Rgb color{};
  uint8_t occupancy = kIgnore;  // WildOcc class this raw class maps to
  bool dynamic = false;         // moves between scans: left out of aggregation
};

struct OccupancyClass {
  uint8_t id = 0;
  std::string name;
  Rgb color{};
  bool evaluated = false;  // enters mIoU
};

class Ontology {
 public:
  // The ontology compiled into the library (resources/ontology/rellis3d.yaml).
  static const Ontology& default_ontology();
  static Ontology load(const std::filesystem::path& yaml_file);
  // `origin` names the text in error messages.
  static Ontology parse(std::string_view yaml_text, const std::filesystem::path& origin);

  const std::string& name() const { return name_; }
  const std::vector<RawClass>& raw_classes() const { return raw_; }
  const std::vector<OccupancyClass>& occupancy_classes() const { return occupancy_; }

  const RawClass* find_raw(uint16_t id) const;
  const RawClass* find_raw(std::string_view name) const;
  const OccupancyClass* find_occupancy(uint8_t id) const;
  const OccupancyClass* find_occupancy(std::string_view name) const;
  bool is_known_raw(uint16_t id) const { return raw_lookup_[id] != kUnknown; }
  bool is_known_occupancy(uint8_t id) const { return occupancy_lookup_[id] != kUnknown; }

  // Raw label → occupancy id; unknown raw ids map to ignore.
  uint8_t to_occupancy(uint16_t raw_id) const;
  // Raw id of a class name; throws Error if the ontology lacks it.
  uint16_t raw_id(std::string_view name) const;
  std::vector<uint8_t> evaluated_ids() const;

 private:
  static constexpr uint16_t kUnknown = 0xFFFF;
  void build_lookups();
  std::string name_;
  std::vector<RawClass> raw_;
  std::vector<OccupancyClass> occupancy_;
  std::vector<uint16_t> raw_lookup_;              // raw id → index in raw_, 65536 entries
  std::array<uint16_t, 256> occupancy_lookup_{};  // occupancy id → index in occupancy_
};

}  // namespace wildocc
