#pragma once
// The `wildocc` Python module (issue 40; docs/python.md): a thin layer over
// core, one file per concern. Arrays cross as numpy arrays; core's errors as
// wildocc.Error / wildocc.DataError with the CLI's one-line messages; a
// cancelled job (Ctrl+C in Python) as KeyboardInterrupt.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/formats/occupancy_io.h"
#include "core/grid/grid_spec.h"
#include "core/grid/occupancy_grid.h"

namespace wildocc::python {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_grids(py::module_& m);
void bind_sequence(py::module_& m);
void bind_eval(py::module_& m);
void bind_generate(py::module_& m);
void bind_dataset(py::module_& m);

// A grid argument: None (the grid.yaml of `folder`, else the paper's grid),
// a preset's name ("paper", "wildocc-v1"), or the path of a grid.yaml.
GridSpec grid_argument(const py::object& grid, const std::filesystem::path& folder);
// A format argument: None (the folder's recorded format, else from the file's
// extension, else wildocc) or a name (wildocc, nuscenes, semantickitti, occ3d, wildocc-v1).
OccupancyFormat format_argument(const py::object& format, const std::filesystem::path& file);

// A vector handed to numpy without a copy: the array owns it.
template <class T>
py::array_t<T> to_numpy(std::vector<T>&& values, std::vector<py::ssize_t> shape) {
  auto* owned = new std::vector<T>(std::move(values));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, owned->data(), free_when_done);
}
// A grid's labels as a (X, Y, Z) uint8 array, C order.
py::array_t<uint8_t> labels_array(OccupancyGrid&& grid);
// A (X, Y, Z) uint8 array (any layout) as a grid of `spec`; ValueError for another shape.
OccupancyGrid grid_from_array(const py::array& array, const GridSpec& spec, const char* what);

}  // namespace wildocc::python
