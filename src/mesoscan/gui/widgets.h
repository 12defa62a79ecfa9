// The GUI's own widgets: a zoomable image view, a line plot and a
// hemisphere to drag a light over. Drawing only; no algorithm.
#pragma once

#include <Eigen/Core>
#include <QImage>
#include <QPointF>
#include <QString>
#include <QTransform>
#include <QVector>
#include <QWidget>
#include <vector>

#include "mesoscan/evaluation/visualize.h"
#include "mesoscan/util/image.h"

namespace mesoscan::gui {

// A copy of an RGB8 or grey plane as a QImage.
QImage ToQImage(const Plane<Rgb8>& rgb);
QImage ToQImage(const Plane<uint8_t>& grey);

// An image shown at any zoom (mouse wheel, about the cursor) and pan (drag);
// a click reports the image pixel under it. Views may share one zoom and pan.
class ImageView : public QWidget {
  Q_OBJECT
 public:
  explicit ImageView(QWidget* parent = nullptr);
  // Keeps the zoom and pan. `logical` is the size of what the image shows
  // (a preview at a lower resolution covers the full image); empty: its own.
  void SetImage(const QImage& image, QSize logical = QSize());
  const QImage& image() const { return image_; }
  // Whole image fitted to the widget.
  void FitToWindow();
  // Zoom by `factor` about widget point `at`.
  void ZoomAt(double factor, QPointF at);
  void PanBy(QPointF widget_delta);
  double zoom() const { return zoom_; }
  QPointF offset() const { return offset_; }
  void SetView(double zoom, QPointF offset);
  // The image pixel under widget point `p` (may lie outside the image).
  QPoint PixelAt(QPointF p) const;
  QPointF WidgetPointOf(QPointF pixel_centre) const;
  void SetMarker(QPoint pixel);  // a cross over this pixel; (-1, -1): none

 signals:
  void PixelClicked(int x, int y);
  void ViewChanged(double zoom, QPointF offset);

 protected:
  void paintEvent(QPaintEvent*) override;
  void wheelEvent(QWheelEvent*) override;
  void mousePressEvent(QMouseEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;
  void mouseReleaseEvent(QMouseEvent*) override;
  void resizeEvent(QResizeEvent*) override;

 private:
  QImage image_;
  QSize logical_;    // pixels of what the image shows (zoom and clicks)
  double zoom_ = 1;  // widget pixels per image pixel
  QPointF offset_;   // widget position of the image's corner
  bool fitted_ = false;
  QPointF press_, last_;
  bool dragged_ = false;
  QPoint marker_{-1, -1};
};

// A polyline of values against their index, labelled below.
class PlotWidget : public QWidget {
  Q_OBJECT
 public:
  explicit PlotWidget(QWidget* parent = nullptr);
  void SetValues(const QVector<double>& values, const QStringList& labels,
                 const QString& title);
  const QVector<double>& values() const { return values_; }

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  QVector<double> values_;
  QStringList labels_;
  QString title_;
};

// Bars of a histogram (counts per band, left to right) with a caption; the
// last band drawn red when it holds clipped pixels.
class HistogramWidget : public QWidget {
  Q_OBJECT
 public:
  explicit HistogramWidget(QWidget* parent = nullptr);
  void SetCounts(const std::vector<long>& counts, const QString& caption);
  const std::vector<long>& counts() const { return counts_; }

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  std::vector<long> counts_;
  QString caption_;
};

// The hemisphere of light directions seen from above: dragging puts the
// light at the point (x, y, sqrt(1 - x^2 - y^2)) of the unit hemisphere.
class HemisphereWidget : public QWidget {
  Q_OBJECT
 public:
  explicit HemisphereWidget(QWidget* parent = nullptr);
  Eigen::Vector3d light() const { return light_; }
  void SetLight(const Eigen::Vector3d& direction);  // normalised
  QSize sizeHint() const override { return {160, 160}; }
  // The light for widget point `p`.
  Eigen::Vector3d LightAt(QPointF p) const;

 signals:
  void LightChanged();

 protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;

 private:
  Eigen::Vector3d light_{-0.5, 0.5, 0.707};
};

}  // namespace mesoscan::gui
