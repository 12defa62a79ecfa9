#include "mesoscan/gui/widgets.h"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

namespace mesoscan::gui {

QImage ToQImage(const Plane<Rgb8>& rgb) {
  QImage image(rgb.width(), rgb.height(), QImage::Format_RGB888);
  for (int y = 0; y < rgb.height(); ++y)
    std::copy_n(rgb.Row(y)->data(), 3 * rgb.width(), image.scanLine(y));
  return image;
}

QImage ToQImage(const Plane<uint8_t>& grey) {
  QImage image(grey.width(), grey.height(), QImage::Format_Grayscale8);
  for (int y = 0; y < grey.height(); ++y)
    std::copy_n(grey.Row(y), grey.width(), image.scanLine(y));
  return image;
}

ImageView::ImageView(QWidget* parent) : QWidget(parent) {
  setMinimumSize(200, 150);
  setMouseTracking(false);
  setAttribute(Qt::WA_OpaquePaintEvent);
}

void ImageView::SetImage(const QImage& image, QSize logical) {
  if (logical.isEmpty()) logical = image.size();
  const bool size_changed = logical != logical_;
  image_ = image;
  logical_ = logical;
  if (size_changed || !fitted_) FitToWindow();
  update();
}

void ImageView::FitToWindow() {
  if (image_.isNull() || width() == 0 || height() == 0) return;
  zoom_ = std::min(double(width()) / logical_.width(),
                   double(height()) / logical_.height());
  offset_ = QPointF((width() - zoom_ * logical_.width()) / 2,
                    (height() - zoom_ * logical_.height()) / 2);
  fitted_ = true;
  update();
  emit ViewChanged(zoom_, offset_);
}

void ImageView::ZoomAt(double factor, QPointF at) {
  const double z = std::clamp(zoom_ * factor, 0.01, 64.0);
  // The image point under `at` stays there.
  offset_ = at - (at - offset_) * (z / zoom_);
  zoom_ = z;
  update();
  emit ViewChanged(zoom_, offset_);
}

void ImageView::PanBy(QPointF d) {
  offset_ += d;
  update();
  emit ViewChanged(zoom_, offset_);
}

void ImageView::SetView(double zoom, QPointF offset) {
  if (zoom == zoom_ && offset == offset_) return;
  zoom_ = zoom;
  offset_ = offset;
  fitted_ = true;
  update();
}

QPoint ImageView::PixelAt(QPointF p) const {
  const QPointF q = (p - offset_) / zoom_;
  return QPoint(static_cast<int>(std::floor(q.x())),
                static_cast<int>(std::floor(q.y())));
}

QPointF ImageView::WidgetPointOf(QPointF c) const {
  return offset_ + c * zoom_;
}

void ImageView::SetMarker(QPoint pixel) {
  marker_ = pixel;
  update();
}

void ImageView::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), QColor(40, 40, 40));
  if (image_.isNull()) return;
  // Only the visible part is scaled (a 13.5 MP image at any zoom).
  const QRectF target(offset_, QSizeF(logical_) * zoom_);
  const QRectF visible = target.intersected(QRectF(rect()));
  if (visible.isEmpty()) return;
  // Image pixels per logical pixel (below 1 for a preview).
  const double sx = double(image_.width()) / logical_.width(),
               sy = double(image_.height()) / logical_.height();
  const QPointF corner = (visible.topLeft() - offset_) / zoom_;
  const QRectF source(corner.x() * sx, corner.y() * sy,
                      visible.width() / zoom_ * sx,
                      visible.height() / zoom_ * sy);
  painter.setRenderHint(QPainter::SmoothPixmapTransform, zoom_ < 1);
  painter.drawImage(visible, image_, source);
  if (marker_.x() >= 0) {
    const QPointF c = WidgetPointOf(QPointF(marker_) + QPointF(0.5, 0.5));
    painter.setPen(QPen(Qt::white, 1));
    painter.drawLine(c - QPointF(8, 0), c + QPointF(8, 0));
    painter.drawLine(c - QPointF(0, 8), c + QPointF(0, 8));
  }
}

void ImageView::wheelEvent(QWheelEvent* e) {
  ZoomAt(std::pow(1.0015, e->angleDelta().y()), e->position());
}

void ImageView::mousePressEvent(QMouseEvent* e) {
  press_ = last_ = e->position();
  dragged_ = false;
}

void ImageView::mouseMoveEvent(QMouseEvent* e) {
  if (!(e->buttons() & Qt::LeftButton)) return;
  if ((e->position() - press_).manhattanLength() > 3) dragged_ = true;
  if (dragged_) PanBy(e->position() - last_);
  last_ = e->position();
}

void ImageView::mouseReleaseEvent(QMouseEvent* e) {
  if (dragged_) return;
  const QPoint p = PixelAt(e->position());
  if (p.x() >= 0 && p.y() >= 0 && p.x() < logical_.width() &&
      p.y() < logical_.height())
    emit PixelClicked(p.x(), p.y());
}

void ImageView::resizeEvent(QResizeEvent*) {
  if (!fitted_) FitToWindow();
}

PlotWidget::PlotWidget(QWidget* parent) : QWidget(parent) {
  setMinimumHeight(140);
}

void PlotWidget::SetValues(const QVector<double>& values,
                           const QStringList& labels, const QString& title) {
  values_ = values;
  labels_ = labels;
  title_ = title;
  update();
}

void PlotWidget::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(250, 250, 250));
  p.setPen(Qt::black);
  p.drawText(QRect(4, 2, width() - 8, 16), Qt::AlignLeft, title_);
  const QRectF area(36, 20, width() - 44, height() - 40);
  p.setPen(QColor(180, 180, 180));
  p.drawRect(area);
  for (double v : {0.0, 0.5, 1.0}) {
    const double y = area.bottom() - v * area.height();
    p.drawText(QRectF(0, y - 8, 32, 16), Qt::AlignRight | Qt::AlignVCenter,
               QString::number(v, 'f', 1));
  }
  if (values_.isEmpty()) return;
  const int n = values_.size();
  auto at = [&](int i) {
    const double x =
        area.left() + (n == 1 ? 0.5 : double(i) / (n - 1)) * area.width();
    return QPointF(
        x, area.bottom() - std::clamp(values_[i], 0.0, 1.0) * area.height());
  };
  QPainterPath path(at(0));
  for (int i = 1; i < n; ++i) path.lineTo(at(i));
  p.setRenderHint(QPainter::Antialiasing);
  p.setPen(QPen(QColor(30, 90, 200), 1.5));
  p.drawPath(path);
  p.setBrush(QColor(30, 90, 200));
  for (int i = 0; i < n; ++i) p.drawEllipse(at(i), 2, 2);
  p.setPen(Qt::darkGray);
  if (!labels_.isEmpty())
    p.drawText(QRectF(area.left(), area.bottom() + 2, area.width(), 16),
               Qt::AlignLeft, labels_.front() + " ... " + labels_.back());
}

HistogramWidget::HistogramWidget(QWidget* parent) : QWidget(parent) {
  setMinimumSize(200, 100);
}

void HistogramWidget::SetCounts(const std::vector<long>& counts,
                                const QString& caption) {
  counts_ = counts;
  caption_ = caption;
  update();
}

void HistogramWidget::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(250, 250, 250));
  p.setPen(Qt::black);
  p.drawText(QRect(4, 2, width() - 8, 16), Qt::AlignLeft, caption_);
  if (counts_.empty()) return;
  // Square-root heights: the highlights' few pixels stay visible.
  const long most = *std::max_element(counts_.begin(), counts_.end());
  const QRectF area(4, 20, width() - 8, height() - 24);
  const double w = area.width() / counts_.size();
  for (std::size_t i = 0; i < counts_.size(); ++i) {
    const double h =
        most > 0 ? area.height() * std::sqrt(double(counts_[i]) / most) : 0;
    const bool clipped = i + 1 == counts_.size() && counts_[i] > 0;
    p.fillRect(QRectF(area.left() + i * w, area.bottom() - h, w, h),
               clipped ? QColor(220, 40, 40) : QColor(90, 90, 90));
  }
}

HemisphereWidget::HemisphereWidget(QWidget* parent) : QWidget(parent) {
  setMinimumSize(120, 120);
  light_.normalize();
}

void HemisphereWidget::SetLight(const Eigen::Vector3d& d) {
  light_ = d.normalized();
  update();
  emit LightChanged();
}

Eigen::Vector3d HemisphereWidget::LightAt(QPointF p) const {
  const double r = 0.5 * std::min(width(), height()) - 4;
  double x = (p.x() - width() / 2.0) / r, y = -(p.y() - height() / 2.0) / r;
  const double len = std::hypot(x, y);
  if (len > 0.999) {
    x *= 0.999 / len;
    y *= 0.999 / len;
  }
  return Eigen::Vector3d(x, y, std::sqrt(std::max(0.0, 1 - x * x - y * y)));
}

void HemisphereWidget::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  const double r = 0.5 * std::min(width(), height()) - 4;
  const QPointF c(width() / 2.0, height() / 2.0);
  QRadialGradient g(c, r);
  g.setColorAt(0, QColor(235, 235, 235));
  g.setColorAt(1, QColor(150, 150, 150));
  p.setBrush(g);
  p.setPen(Qt::gray);
  p.drawEllipse(c, r, r);
  const QPointF l = c + QPointF(light_.x(), -light_.y()) * r;
  p.setBrush(QColor(255, 210, 0));
  p.setPen(Qt::black);
  p.drawEllipse(l, 6, 6);
}

void HemisphereWidget::mousePressEvent(QMouseEvent* e) {
  SetLight(LightAt(e->position()));
}

void HemisphereWidget::mouseMoveEvent(QMouseEvent* e) {
  if (e->buttons() & Qt::LeftButton) SetLight(LightAt(e->position()));
}

}  // namespace mesoscan::gui
