// Capture: the camera and model, a scan folder (capture/ and result/ in it,
// as `mesoscan demo` lays them out), start, pause, resume and cancel with a
// progress bar, time left and a thumbnail of each photo; then recover.
// The sim camera gives a dry run with no hardware.
#pragma once

#include <QCheckBox>
#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QProgressBar>
#include <QPushButton>
#include <QWidget>
#include <atomic>
#include <functional>
#include <memory>

#include "mesoscan/acquisition/rig.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/gui/widgets.h"
#include "mesoscan/illumination/model.h"

namespace mesoscan::gui {

// What the live preview shows of one photo: 8-bit grey with the clipped
// pixels red, its 64-band histogram and the clipped share.
struct PreviewPicture {
  QImage view;
  std::vector<long> histogram;
  double clipped = 0;
};
PreviewPicture MakePreviewPicture(const Plane<uint16_t>& photo);

class CapturePage : public QWidget {
  Q_OBJECT
 public:
  // `setup` gives the setup (and the monitors) at the time a capture starts.
  CapturePage(std::function<Setup()> setup,
              std::function<std::vector<int>()> monitors,
              QWidget* parent = nullptr);
  ~CapturePage() override;  // stops a capture or preview at its next photo
  enum class State { kIdle, kRunning, kPaused, kDone };
  State state() const { return state_; }
  void SetScanFolder(const QString& dir);
  QString scan_folder() const { return folder_->text(); }
  QComboBox* camera() { return camera_; }
  QComboBox* sample() { return sample_; }
  QComboBox* material() { return material_; }
  // The model the page would capture now (a dialog and nullopt if invalid).
  std::optional<Model> CurrentModel();
  // Writes CurrentModel() as a model file (and its matrices) to `path`, then
  // captures with that file; false and a dialog on failure.
  bool SaveModel(const QString& path);
  void Start();    // also resumes a paused capture
  void Pause();    // stops before the next photo, keeping the photos
  void Cancel();   // the same, then back to idle
  void Recover();  // recovers capture/ into result/
  int thumbnails() const { return thumbs_->count(); }
  // Live preview: the camera's photos under white screens, as fast as it
  // takes them, with their histogram and the clipped pixels in red.
  void SetPreview(bool on);
  int preview_frames() const { return preview_frames_; }
  ImageView* preview_view() { return preview_view_; }
  HistogramWidget* histogram() { return histogram_; }
  QProgressBar* progress() { return progress_; }

 signals:
  void CaptureFinished();  // manifest.json written
  void CaptureStopped();   // paused or cancelled
  void RecoveryWritten(const QString& scan_folder);
  void PreviewFrame();  // a preview photo is shown

 private:
  void SetState(State state);
  // The camera, sim sample and monitors the page names.
  RigOptions Devices() const;
  void OnFrame(int frame, int frames, const QString& file, const QImage& thumb,
               double seconds_left);

  std::function<Setup()> setup_;
  std::function<std::vector<int>()> monitors_;
  QComboBox* camera_;
  QComboBox* sample_;
  QComboBox* material_;
  QLineEdit* model_file_;
  QLineEdit* folder_;
  QPushButton *start_, *pause_, *cancel_, *recover_;
  QProgressBar* progress_;
  QLabel* status_;
  QListWidget* thumbs_;
  State state_ = State::kIdle;
  bool cancelling_ = false;
  std::shared_ptr<std::atomic<bool>> stop_;
  QCheckBox* preview_;
  ImageView* preview_view_;
  HistogramWidget* histogram_;
  std::shared_ptr<std::atomic<bool>> preview_stop_;
  std::shared_ptr<std::atomic<bool>> preview_busy_;  // a frame not yet shown
  int preview_frames_ = 0;
};

}  // namespace mesoscan::gui
