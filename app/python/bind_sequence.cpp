// wildocc.Sequence: a RELLIS-3D sequence folder, or a dataset root with
// @split, as a list of scans.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>

#include "app/python/bindings.h"
#include "core/ontology/ontology.h"
#include "core/rellis/dataset.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence.h"

namespace wildocc::python {
namespace fs = std::filesystem;

namespace {
class PySequence {
 public:
  explicit PySequence(const std::string& text) : selection_(select_dataset(text)) {
    for (size_t s = 0; s < selection_.sequences.size(); ++s) {
      sequences_.push_back(std::make_unique<Sequence>(selection_.open(s, Ontology::default_ontology())));
      for (size_t scan : selection_.scans_of(s, *sequences_.back())) items_.emplace_back(s, scan);
    }
  }
  size_t size() const { return items_.size(); }

  // "SEQ/NNNNNN" for a dataset, "NNNNNN" for one sequence.
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (size_t i = 0; i < items_.size(); ++i) out.push_back(name(i));
    return out;
  }

  py::dict scan(py::ssize_t index) const {
    const auto& [s, i] = item(index);
    const Sequence& seq = *sequences_[s];
    Scan scan;
    {
      py::gil_scoped_release free;
      scan = seq.load_scan(i);
    }
    py::dict out;
    std::vector<float> points(scan.points.size() * 4);
    std::memcpy(points.data(), scan.points.data(), points.size() * sizeof(float));  // LidarPoint: x, y, z, intensity
    const auto n = static_cast<py::ssize_t>(scan.points.size());
    out["points"] = to_numpy(std::move(points), {n, 4});
    out["labels"] = scan.labelled ? py::object(to_numpy(std::move(scan.labels), {n})) : py::object(py::none());
    out["pose"] = Eigen::Matrix4d(seq.poses().at(i).matrix());
    const auto image = seq.image_path(i);
    out["image_path"] = image ? py::object(py::str(image->string())) : py::object(py::none());
    out["frame"] = seq.frame(i);
    out["name"] = name(static_cast<size_t>(index < 0 ? index + static_cast<py::ssize_t>(size()) : index));
    return out;
  }

  py::dict calibration(size_t s) const {
    if (s >= sequences_.size()) throw py::index_error("no such sequence");
    const Calibration& c = sequences_[s]->calibration();
    Eigen::Matrix3d k = Eigen::Matrix3d::Identity();
    k(0, 0) = c.camera.fx, k(1, 1) = c.camera.fy, k(0, 2) = c.camera.cx, k(1, 2) = c.camera.cy;
    py::dict out;
    out["intrinsics"] = k;
    out["distortion"] = Eigen::Matrix<double, 5, 1>(c.camera.distortion.data());
    out["image_size"] = py::make_tuple(c.camera.width, c.camera.height);
    out["lidar_to_camera"] = Eigen::Matrix4d(c.lidar_to_camera().matrix());
    out["camera_ready"] = c.camera_ready();
    out["camera_missing"] = c.camera_missing();
    return out;
  }

  std::vector<std::string> sequence_folders() const {
    std::vector<std::string> out;
    for (const auto& seq : sequences_) out.push_back(seq->root().string());
    return out;
  }

 private:
  const std::pair<size_t, size_t>& item(py::ssize_t index) const {
    const auto n = static_cast<py::ssize_t>(items_.size());
    if (index < 0) index += n;
    if (index < 0 || index >= n) throw py::index_error("scan index out of range");
    return items_[static_cast<size_t>(index)];
  }
  std::string name(size_t index) const {
    const auto& [s, i] = items_[index];
    const std::string stem = layout::frame_name(sequences_[s]->frame(i));
    return selection_.whole_root ? sequences_[s]->name() + "/" + stem : stem;
  }

  DatasetSelection selection_;
  std::vector<std::unique_ptr<Sequence>> sequences_;
  std::vector<std::pair<size_t, size_t>> items_;  // (sequence, scan)
};
}  // namespace

void bind_sequence(py::module_& m) {
  py::class_<PySequence>(m, "Sequence", R"(A RELLIS-3D sequence, or a dataset root's sequences, as a list of scans.

Sequence("Rellis-3D/00000"), Sequence("Rellis-3D@pt_val.lst"), Sequence("Rellis-3D/00000@train").
len(s) scans; s.names their names; s.scan(i) a dict:
  points (N, 4) float32 x, y, z, intensity in the os1 frame (records with no return dropped),
  labels (N,) uint16 raw RELLIS-3D ids or None, pose (4, 4) float64 scan -> map,
  image_path str or None, frame int, name str.
s.calibration(k=0): the k-th sequence's intrinsics (3, 3), distortion (5,), image_size,
lidar_to_camera (4, 4), camera_ready, camera_missing.)")
      .def(py::init<const std::string&>(), py::arg("path"))
      .def("__len__", &PySequence::size)
      .def_property_readonly("names", &PySequence::names, "The scans' names (NNNNNN, or SEQ/NNNNNN for a dataset).")
      .def_property_readonly("folders", &PySequence::sequence_folders, "The sequence folders, in order.")
      .def("scan", &PySequence::scan, py::arg("index"), "Scan `index` (negative counts from the end) as a dict.")
      .def("__getitem__", &PySequence::scan, py::arg("index"))
      .def("calibration", &PySequence::calibration, py::arg("sequence") = 0,
           "The calibration of the `sequence`-th sequence folder as numpy arrays.");
}

}  // namespace wildocc::python
