// wildocc.read_labels / write_labels / read_masks, and the errors.
#include <pybind11/stl.h>

#include "app/python/bindings.h"
#include "core/common/error.h"
#include "core/formats/labels_folder.h"
#include "core/formats/npz.h"
#include "core/ontology/ontology.h"

namespace wildocc::python {
namespace fs = std::filesystem;

void bind_errors(py::module_& m) {
  static py::exception<Error> error(m, "Error", PyExc_RuntimeError);
  static py::exception<DataError> data_error(m, "DataError", error.ptr());
  error.doc() = "A wildocc failure, with the CLI's one-line message.";
  data_error.doc() = "A file or folder wildocc cannot use; the message names it and says why.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Cancelled&) {
      PyErr_SetNone(PyExc_KeyboardInterrupt);
    } catch (const DataError& e) {
      data_error(e.what());
    } catch (const Error& e) {
      error(e.what());
    }
  });
}

namespace {
// A folder's grid.yaml as read last, kept while the file is unchanged: a
// training script reads thousands of grids of one folder, and parsing the
// YAML twice a read cost as much as the grid itself (0.63 against 0.30 ms).
struct FolderRecord {
  std::optional<GridSpec> grid;
  std::optional<OccupancyFormat> format;
};
const FolderRecord& folder_record(const fs::path& folder) {
  static std::map<std::string, std::pair<std::string, FolderRecord>> cache;  // folder -> (stamp, record)
  std::error_code ec;
  const fs::path file = folder / kLabelsFolderFile;
  const auto time = fs::last_write_time(file, ec);
  const std::string stamp = ec ? "none" : std::to_string(time.time_since_epoch().count()) + "/" + std::to_string(fs::file_size(file, ec));
  auto& [kept, record] = cache[folder.string()];
  if (kept != stamp || stamp == "none") {
    record = {recorded_grid(folder, std::nullopt), folder_format(folder, std::nullopt)};
    kept = stamp;
  }
  return record;
}
}  // namespace

GridSpec grid_argument(const py::object& grid, const fs::path& folder) {
  if (!grid.is_none()) return GridSpec::from_name_or_file(py::str(grid));
  if (!folder.empty())
    if (const std::optional<GridSpec>& recorded = folder_record(folder).grid) return *recorded;
  return GridSpec::paper_default();
}

OccupancyFormat format_argument(const py::object& format, const fs::path& file) {
  if (!format.is_none()) return parse_format(py::str(format));
  if (const auto& recorded = folder_record(file.parent_path()).format) return *recorded;
  return guess_format(file).value_or(OccupancyFormat::WildOcc);
}

py::array_t<uint8_t> labels_array(OccupancyGrid&& grid) {
  const VoxelIndex dims = grid.dims();
  return to_numpy(std::move(grid.labels()), {dims[0], dims[1], dims[2]});
}

OccupancyGrid grid_from_array(const py::array& array, const GridSpec& spec, const char* what) {
  const auto dense = py::array_t<uint8_t, py::array::c_style | py::array::forcecast>::ensure(array);
  if (!dense || dense.ndim() != 3 || dense.shape(0) != spec.dims[0] || dense.shape(1) != spec.dims[1] ||
      dense.shape(2) != spec.dims[2])
    throw py::value_error(std::string(what) + ": a uint8 array of shape (" + std::to_string(spec.dims[0]) + ", " +
                          std::to_string(spec.dims[1]) + ", " + std::to_string(spec.dims[2]) + ") for the grid " +
                          spec.describe());
  OccupancyGrid grid(spec.dims);
  std::copy(dense.data(), dense.data() + dense.size(), grid.labels().begin());
  return grid;
}

namespace {
py::array_t<uint8_t> read_labels(const fs::path& path, const py::object& format, const py::object& grid) {
  const OccupancyFormat f = format_argument(format, path);
  const GridSpec spec = grid_argument(grid, path.parent_path());
  OccupancyIoOptions options;
  options.masks.emplace();  // read_masks reads them
  OccupancyGrid labels;
  {
    py::gil_scoped_release free;
    labels = read_occupancy(path, f, spec, Ontology::default_ontology(), options);
  }
  return labels_array(std::move(labels));
}

void write_labels(const fs::path& path, const py::array& array, const std::string& format, const py::object& grid,
                  const py::object& masks) {
  const GridSpec spec = grid_argument(grid, path.parent_path());
  OccupancyGrid labels = grid_from_array(array, spec, "write_labels");
  if (!masks.is_none())
    for (const auto& [name, mask] : masks.cast<py::dict>()) {
      const OccupancyGrid m = grid_from_array(mask.cast<py::array>(), spec, "write_labels mask");
      labels.set_mask(py::str(name), m.labels());
    }
  const OccupancyFormat f = parse_format(format);
  const bool beside = f == OccupancyFormat::WildOcc || f == OccupancyFormat::NuScenes;
  if (!labels.masks().empty() && !beside && f != OccupancyFormat::Occ3D)
    throw py::value_error("write_labels: masks go with the wildocc and nuscenes formats (NNNNNN_masks.npz beside) or occ3d (in labels.npz)");
  py::gil_scoped_release free;
  write_occupancy(path, labels, f, spec, Ontology::default_ontology());
  if (beside && !labels.masks().empty()) {  // where generate writes them, and every reader looks
    const std::vector<size_t> shape{static_cast<size_t>(spec.dims[0]), static_cast<size_t>(spec.dims[1]),
                                    static_cast<size_t>(spec.dims[2])};
    std::map<std::string, NpyArray> arrays;
    for (const auto& [name, mask] : labels.masks()) arrays[name] = make_npy("|u1", shape, mask);
    write_npz(masks_file_beside(path), arrays);
  }
}

// The masks beside a labels file (NNNNNN_masks.npz), in an Occ3D labels.npz,
// or in a masks archive named directly: every member whose name starts with "mask".
py::dict read_masks(const fs::path& path) {
  const bool archive = path.extension() == ".npz";
  const fs::path file = archive ? path : masks_file_beside(path);
  py::dict out;
  if (!fs::exists(file)) {
    if (!fs::exists(path)) throw DataError(path, "no such file");
    return out;  // a labels file without masks: none
  }
  std::map<std::string, NpyArray> arrays;
  {
    py::gil_scoped_release free;
    arrays = read_npz(file, [](const std::string& name) { return name.starts_with("mask"); });
  }
  for (auto& [name, array] : arrays) {
    if (array.item_size() != 1) throw DataError(file, name + ": a mask is one byte a voxel (dtype " + array.dtype + ")");
    std::vector<py::ssize_t> shape(array.shape.begin(), array.shape.end());
    std::vector<uint8_t> bytes(array.data.begin(), array.data.end());
    py::array_t<uint8_t> a = to_numpy(std::move(bytes), shape);
    if (array.fortran_order) a = py::array_t<uint8_t>(a.attr("reshape")(py::tuple(py::cast(std::vector<py::ssize_t>(shape.rbegin(), shape.rend())))).attr("T"));
    out[py::str(name)] = a;
  }
  return out;
}
}  // namespace

void bind_grids(py::module_& m) {
  m.def("read_labels", &read_labels, py::arg("path"), py::arg("format") = py::none(), py::arg("grid") = py::none(),
        R"(Read one occupancy grid file as a dense uint8 array of shape (X, Y, Z), C order.

0 is empty, 255 ignore, other values the ontology's occupancy classes.
path:   a grid file (NNNNNN.npy, an Occ3D labels.npz, SemanticKITTI's NNNNNN.bin/.label, ...).
format: None (the folder's grid.yaml, else from the extension) or one of
        wildocc, nuscenes, semantickitti, occ3d, wildocc-v1.
grid:   None (the folder's grid.yaml, else the paper's 100x100x40 at 0.2 m),
        a preset name ("paper", "wildocc-v1") or the path of a grid.yaml.
Raises wildocc.DataError naming the file for anything it cannot read.)");
  m.def("write_labels", &write_labels, py::arg("path"), py::arg("array"), py::arg("format") = "wildocc",
        py::arg("grid") = py::none(), py::arg("masks") = py::none(),
        R"(Write a (X, Y, Z) uint8 grid to `path` atomically (a temporary file, then a rename).

format: wildocc (default), nuscenes, semantickitti, occ3d, ply or pcd.
masks:  optional {name: (X, Y, Z) uint8 array}, e.g. {"mask_lidar": m}; the wildocc
        format writes them to NNNNNN_masks.npz beside the grid, occ3d into labels.npz.)");
  m.def("read_masks", &read_masks, py::arg("path"),
        R"(The visibility masks of a grid: {"mask_lidar": array, "mask_camera": array, ...}.

path: a labels file (its NNNNNN_masks.npz beside it is read), an Occ3D labels.npz,
      or a masks archive. A labels file without masks gives {}.)");
}

}  // namespace wildocc::python
