// Calibrate: camera intrinsics from photos of a target (each photo's
// detected target drawn over it, a per-photo RMS table, photos left out and
// recomputed), an OpenCV calibration file imported, and the sample plane
// from one photo of the target laid where the sample goes.
#pragma once

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QSpinBox>
#include <QTableWidget>
#include <QWidget>
#include <optional>

#include "mesoscan/calibration/camera_calibration.h"
#include "mesoscan/gui/widgets.h"

namespace mesoscan::gui {

class CalibratePage : public QWidget {
  Q_OBJECT
 public:
  explicit CalibratePage(QWidget* parent = nullptr);
  void SetPhotos(const QStringList& paths);
  int num_photos() const { return table_->rowCount(); }
  void SetUsed(int row, bool used);  // the table's "use" box
  void Calibrate();                  // with the photos marked for use
  void ShowPhoto(int row);           // the photo with its detected target
  bool ImportOpenCv(const QString& path);
  const std::optional<CameraCalibration>& calibration() const {
    return calibration_;
  }
  QTableWidget* table() { return table_; }
  ImageView* photo_view() { return view_; }
  TargetOptions Target() const;

 signals:
  void Calibrated();                       // calibration() is set
  void CameraReady(const Camera& camera);  // "use in setup"
  void PhotoShown();

 private:
  QTableWidget* table_;
  QComboBox* type_;
  QSpinBox *columns_, *rows_;
  QDoubleSpinBox* spacing_;
  QLabel* summary_;
  ImageView* view_;
  std::optional<CameraCalibration> calibration_;
};

}  // namespace mesoscan::gui
