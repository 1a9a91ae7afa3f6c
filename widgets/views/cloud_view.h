#pragma once
// A 3D view of one LiDAR scan (VTK in a QVTKOpenGLNativeWidget), coloured by
// class, intensity or height. Points are shown in the ego frame (+x ahead).
#include <QWidget>
#include <memory>

#include "core/rellis/scan.h"

class QImage;

namespace wildocc {

class Ontology;
class GridSpec;

enum class CloudColoring { Class, Intensity, Height };

class CloudView : public QWidget {
  Q_OBJECT
 public:
  explicit CloudView(QWidget* parent = nullptr);
  ~CloudView() override;

  // `sensor_to_ego` places the points; the ontology colours the classes.
  void show_scan(const Scan& scan, const GridSpec& grid, const Ontology& ontology);
  void set_coloring(CloudColoring coloring);
  CloudColoring coloring() const { return coloring_; }
  // The camera behind and above the sensor, looking ahead along ego +x.
  void reset_camera();
  size_t point_count() const;
  // Renders now and returns the frame (for screenshots and tests).
  QImage grab_frame();

 private:
  void rebuild_colors();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  CloudColoring coloring_ = CloudColoring::Class;
};

}  // namespace wildocc
