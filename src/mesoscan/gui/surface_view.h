// The height map as a shaded 3D surface to orbit (drag: turn, wheel: zoom),
// drawn by OpenGL through QOpenGLWidget.
#pragma once

#include <QMatrix4x4>
#include <QOpenGLBuffer>
#include <QOpenGLFunctions>
#include <QOpenGLShaderProgram>
#include <QOpenGLWidget>
#include <QPointF>
#include <memory>

#include "mesoscan/surface/mesh.h"

namespace mesoscan::gui {

class SurfaceView : public QOpenGLWidget, protected QOpenGLFunctions {
  Q_OBJECT
 public:
  explicit SurfaceView(QWidget* parent = nullptr);
  ~SurfaceView() override;
  // Sample-frame mesh (mm); an empty one clears the view.
  void SetMesh(const Mesh& mesh);
  int triangles() const { return index_count_ / 3; }
  void Orbit(double yaw_deg, double pitch_deg);
  double yaw() const { return yaw_; }
  double pitch() const { return pitch_; }
  void SetHeightScale(double scale);  // exaggeration of the relief

 protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;
  void wheelEvent(QWheelEvent*) override;

 private:
  void Upload();

  std::vector<float> interleaved_;  // x y z nx ny nz, centred
  std::vector<unsigned> indices_;
  bool dirty_ = false;
  int index_count_ = 0;
  float radius_ = 1;
  double yaw_ = 20, pitch_ = -50, distance_ = 2.5, height_scale_ = 1;
  QPointF last_;
  std::unique_ptr<QOpenGLShaderProgram> program_;
  QOpenGLBuffer vertices_{QOpenGLBuffer::VertexBuffer};
  QOpenGLBuffer elements_{QOpenGLBuffer::IndexBuffer};
};

}  // namespace mesoscan::gui
