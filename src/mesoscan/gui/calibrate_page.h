// Calibrate: camera intrinsics from photos of a target (each photo's
// detected target drawn over it, a per-photo RMS table, photos left out and
// recomputed), an OpenCV calibration file imported, and the sample plane
// from one photo of the target laid where the sample goes.
#pragma once

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QSpinBox>
#include <QTableWidget>
#include <QWidget>
#include <functional>
#include <optional>

#include "mesoscan/calibration/ball_calibration.h"
#include "mesoscan/calibration/camera_calibration.h"
#include "mesoscan/calibration/mirror_calibration.h"
#include "mesoscan/gui/widgets.h"

namespace mesoscan::gui {

class CalibratePage : public QWidget {
  Q_OBJECT
 public:
  // `setup` gives the setup the screen and sample calibrations start from.
  explicit CalibratePage(std::function<Setup()> setup,
                         QWidget* parent = nullptr);
  // The setup's screens, to choose the one to calibrate.
  void SetScreens(const Setup& setup);
  // The screen's pose: "mirror" (a board on the mirror), "bare mirror" (3+
  // tilts) or "ball" (one folder of code photos per place, `ball_radius_mm`).
  void CalibrateScreen(const QString& method, const QStringList& inputs,
                       double ball_radius_mm = 0);
  const std::optional<Eigen::Isometry3d>& screen_pose() const {
    return screen_pose_;
  }
  QString screen_summary() const;
  // The sample plane from one photo of the target laid where the sample
  // goes, printed face `thickness_mm` above the plane.
  void CalibrateSample(const QString& photo, double thickness_mm);
  const std::optional<SamplePlane>& sample_plane() const {
    return sample_plane_;
  }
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
  void Calibrated();        // calibration() is set
  void ScreenCalibrated();  // screen_pose() is set
  void SampleCalibrated();  // sample_plane() is set
  void ScreenPoseReady(int screen, const Eigen::Isometry3d& camera_from_screen);
  void SamplePlaneReady(const mesoscan::SamplePlane& plane);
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
  std::function<Setup()> setup_;
  QComboBox* screen_;
  QComboBox* method_;
  QDoubleSpinBox* radius_;
  QDoubleSpinBox* thickness_;
  QLabel* screen_summary_;
  std::optional<Eigen::Isometry3d> screen_pose_;
  int screen_index_ = 0;
  std::optional<SamplePlane> sample_plane_;
};

}  // namespace mesoscan::gui
