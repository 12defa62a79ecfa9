#include "mesoscan/gui/surface_view.h"

#include <QMouseEvent>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

namespace mesoscan::gui {
namespace {

constexpr char kVertex[] = R"(
attribute vec3 position;
attribute vec3 normal;
uniform mat4 mvp;
uniform float height_scale;
varying vec3 n;
void main() {
  n = normalize(vec3(normal.xy * height_scale, normal.z));
  gl_Position = mvp * vec4(position.xy, position.z * height_scale, 1.0);
})";

// A grey surface lit from above left, with a little ambient.
constexpr char kFragment[] = R"(
varying vec3 n;
void main() {
  vec3 l = normalize(vec3(-0.5, 0.6, 1.0));
  float d = max(dot(normalize(n), l), 0.0);
  gl_FragColor = vec4(vec3(0.12 + 0.85 * d), 1.0);
})";

}  // namespace

SurfaceView::SurfaceView(QWidget* parent) : QOpenGLWidget(parent) {
  setMinimumSize(200, 150);
}

SurfaceView::~SurfaceView() {
  makeCurrent();
  vertices_.destroy();
  elements_.destroy();
  program_.reset();
  doneCurrent();
}

void SurfaceView::SetMesh(const Mesh& mesh) {
  interleaved_.clear();
  indices_.clear();
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY),
                  hi = Eigen::Vector3f::Constant(-INFINITY);
  for (const Eigen::Vector3f& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3f centre = 0.5f * (lo + hi);
  radius_ = mesh.vertices.empty()
                ? 1.f
                : std::max(1e-6f, 0.5f * (hi - lo).head<2>().norm());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3f p = (mesh.vertices[i] - centre) / radius_;
    const Eigen::Vector3f n =
        mesh.normals.empty() ? Eigen::Vector3f::UnitZ() : mesh.normals[i];
    interleaved_.insert(interleaved_.end(),
                        {p.x(), p.y(), p.z(), n.x(), n.y(), n.z()});
  }
  for (const Eigen::Vector3i& t : mesh.triangles)
    indices_.insert(indices_.end(),
                    {unsigned(t.x()), unsigned(t.y()), unsigned(t.z())});
  index_count_ = static_cast<int>(indices_.size());
  dirty_ = true;
  update();
}

void SurfaceView::Orbit(double yaw_deg, double pitch_deg) {
  yaw_ += yaw_deg;
  pitch_ = std::clamp(pitch_ + pitch_deg, -89.0, 89.0);
  update();
}

void SurfaceView::SetHeightScale(double scale) {
  height_scale_ = scale;
  update();
}

void SurfaceView::initializeGL() {
  initializeOpenGLFunctions();
  program_ = std::make_unique<QOpenGLShaderProgram>();
  program_->addShaderFromSourceCode(QOpenGLShader::Vertex, kVertex);
  program_->addShaderFromSourceCode(QOpenGLShader::Fragment, kFragment);
  program_->bindAttributeLocation("position", 0);
  program_->bindAttributeLocation("normal", 1);
  program_->link();
  vertices_.create();
  elements_.create();
  glEnable(GL_DEPTH_TEST);
  dirty_ = true;
}

void SurfaceView::Upload() {
  vertices_.bind();
  vertices_.allocate(interleaved_.data(),
                     static_cast<int>(interleaved_.size() * sizeof(float)));
  elements_.bind();
  elements_.allocate(indices_.data(),
                     static_cast<int>(indices_.size() * sizeof(unsigned)));
  dirty_ = false;
}

void SurfaceView::resizeGL(int, int) {}

void SurfaceView::paintGL() {
  glClearColor(0.16f, 0.16f, 0.18f, 1.f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (!program_ || !program_->isLinked()) return;
  if (dirty_) Upload();
  if (index_count_ == 0) return;
  QMatrix4x4 projection, view;
  projection.perspective(35.f, float(width()) / std::max(1, height()), 0.05f,
                         50.f);
  view.translate(0, 0, -float(distance_));
  view.rotate(float(pitch_), 1, 0, 0);
  view.rotate(float(yaw_), 0, 0, 1);
  program_->bind();
  program_->setUniformValue("mvp", projection * view);
  program_->setUniformValue("height_scale", float(height_scale_));
  vertices_.bind();
  elements_.bind();
  program_->enableAttributeArray(0);
  program_->enableAttributeArray(1);
  program_->setAttributeBuffer(0, GL_FLOAT, 0, 3, 6 * sizeof(float));
  program_->setAttributeBuffer(1, GL_FLOAT, 3 * sizeof(float), 3,
                               6 * sizeof(float));
  glDrawElements(GL_TRIANGLES, index_count_, GL_UNSIGNED_INT, nullptr);
  program_->release();
}

void SurfaceView::mousePressEvent(QMouseEvent* e) { last_ = e->position(); }

void SurfaceView::mouseMoveEvent(QMouseEvent* e) {
  if (!(e->buttons() & Qt::LeftButton)) return;
  const QPointF d = e->position() - last_;
  last_ = e->position();
  Orbit(0.4 * d.x(), 0.4 * d.y());
}

void SurfaceView::wheelEvent(QWheelEvent* e) {
  distance_ =
      std::clamp(distance_ * std::pow(0.999, e->angleDelta().y()), 0.3, 20.0);
  update();
}

}  // namespace mesoscan::gui
