// The samples of OFFOcc's C++ dataset (core/offocc/dataset.h) as numpy
// arrays; wildocc.torch.OccupancyDataset wraps them for PyTorch. No LibTorch
// here: `import wildocc` stays light.
#include <pybind11/stl.h>

#include <memory>

#include "app/python/bindings.h"
#include "core/offocc/dataset.h"
#include "core/offocc/offocc_config.h"

namespace wildocc::python {
namespace fs = std::filesystem;

namespace {
class PySamples {
 public:
  PySamples(const std::string& source, int sweeps, bool temporal, const std::string& config) {
    sources_ = DataSource::parse_all(source);
    config_ = OffoccConfig::named(config);
    config_.sweeps = sweeps;
    config_.temporal = temporal;
    const GridSpec grid = model_grid_of(sources_);
    config_.grid = grid.dims;
    dataset_ = std::make_unique<OffoccDataset>(sources_, config_, grid);
  }
  size_t size() const { return dataset_->size(); }

  py::dict get(py::ssize_t index) const {
    const auto n = static_cast<py::ssize_t>(size());
    if (index < 0) index += n;
    if (index < 0 || index >= n) throw py::index_error("sample index out of range");
    OffoccSample s;
    {
      py::gil_scoped_release free;  // DataLoader workers are processes; threads still overlap reading
      s = dataset_->get(static_cast<size_t>(index), config_.temporal);
    }
    py::dict out = frame_dict(std::move(s.current));
    py::list previous, warps;
    for (FrameArrays& f : s.previous) previous.append(frame_dict(std::move(f)));
    for (auto& w : s.warp) {
      const auto v = static_cast<py::ssize_t>(w.size());
      warps.append(to_numpy(std::move(w), {v}));
    }
    out["previous"] = previous;
    out["warp"] = warps;
    const auto& g = config_.grid;
    out["labels"] = s.labels.empty() ? py::object(py::none()) : py::object(to_numpy(std::move(s.labels), {g[0], g[1], g[2]}));
    const Sequence& seq = dataset_->sequence_of(static_cast<size_t>(index));
    out["sequence"] = seq.root().string();
    out["frame"] = seq.frame(dataset_->scan_of(static_cast<size_t>(index)));
    out["labels_folder"] = labels_folder(s.sequence);
    return out;
  }

  py::dict shapes() const {
    const auto& g = config_.grid;
    py::dict d;
    d["lidar"] = py::make_tuple(4, g[0], g[1], g[2]);
    d["image"] = py::make_tuple(3, config_.image_height, config_.image_width);
    d["frustum"] = py::make_tuple(config_.depth_bins(), config_.feature_height(), config_.feature_width());
    d["depth"] = py::make_tuple(config_.feature_height(), config_.feature_width());
    d["labels"] = py::make_tuple(g[0], g[1], g[2]);
    return d;
  }

 private:
  py::dict frame_dict(FrameArrays&& f) const {
    const auto& g = config_.grid;
    const int hf = config_.feature_height(), wf = config_.feature_width();
    py::dict d;
    d["lidar"] = to_numpy(std::move(f.lidar), {4, g[0], g[1], g[2]});
    d["image"] = to_numpy(std::move(f.image), {3, config_.image_height, config_.image_width});
    d["depth"] = to_numpy(std::move(f.depth), {hf, wf});
    std::vector<int64_t> frustum = *f.frustum;  // shared by the sequence's frames: each sample its own copy
    d["frustum"] = to_numpy(std::move(frustum), {config_.depth_bins(), hf, wf});
    return d;
  }
  py::object labels_folder(size_t source) const {
    const auto& labels = sources_.at(source).labels;
    return labels ? py::object(py::str(labels->string())) : py::object(py::none());
  }

  std::vector<DataSource> sources_;
  OffoccConfig config_;
  std::unique_ptr<OffoccDataset> dataset_;
};
}  // namespace

void bind_dataset(py::module_& m) {
  py::class_<PySamples>(m, "Samples", R"(OFFOcc's training samples as numpy arrays (core/offocc/dataset.h).

Samples("SEQ:LABELS", sweeps=10, temporal=False, config="tiny"); SEQ may be a dataset root
with @split. len(s); s[i] a dict: lidar (4, X, Y, Z) float32 (the sweeps voxelized),
image (3, H, W) float32, depth (Hf, Wf) float32 metres (0 unknown), frustum (D, Hf, Wf) int64
(the LSS frustum -> feature-volume voxel, -1 outside), labels (X, Y, Z) uint8 or None,
previous / warp (the temporal frames), sequence, frame, labels_folder.
wildocc.torch.OccupancyDataset wraps it as a torch Dataset.)")
      .def(py::init<const std::string&, int, bool, const std::string&>(), py::arg("source"), py::arg("sweeps") = 10,
           py::arg("temporal") = false, py::arg("config") = "tiny")
      .def("__len__", &PySamples::size)
      .def("__getitem__", &PySamples::get, py::arg("index"))
      .def_property_readonly("shapes", &PySamples::shapes, "Each array's shape, as the config gives it.");
}

}  // namespace wildocc::python
