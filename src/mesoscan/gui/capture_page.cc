#include "mesoscan/gui/capture_page.h"

#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QVBoxLayout>
#include <algorithm>
#include <filesystem>

#include "mesoscan/acquisition/capture.h"
#include "mesoscan/acquisition/exposure.h"
#include "mesoscan/acquisition/rig.h"
#include "mesoscan/gui/errors.h"
#include "mesoscan/gui/worker.h"
#include "mesoscan/illumination/model_io.h"
#include "mesoscan/illumination/patterns.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/recovery/capture_recovery.h"
#include "mesoscan/simulation/samples.h"

namespace mesoscan::gui {
namespace fs = std::filesystem;
namespace {

// An 8-bit thumbnail of a 16-bit photo, at most 96 pixels wide.
QImage Thumbnail(const Plane<uint16_t>& photo) {
  return ToQImage(ToGray8(Subsample(photo, std::max(1, photo.width() / 96))));
}

}  // namespace

PreviewPicture MakePreviewPicture(const Plane<uint16_t>& photo) {
  PreviewPicture p;
  p.view = QImage(photo.width(), photo.height(), QImage::Format_RGB888);
  const uint16_t clip =
      static_cast<uint16_t>(std::ceil(kSaturatedLevel * 65535));
  for (int y = 0; y < photo.height(); ++y) {
    uchar* row = p.view.scanLine(y);
    const uint16_t* in = photo.Row(y);
    for (int x = 0; x < photo.width(); ++x) {
      const uint16_t v = in[x];
      const uchar g = static_cast<uchar>(v >> 8);
      row[3 * x] = v >= clip ? 255 : g;
      row[3 * x + 1] = row[3 * x + 2] = v >= clip ? 0 : g;
    }
  }
  p.histogram = LevelHistogram(photo, 64);
  p.clipped = SaturatedShare(photo);
  return p;
}

CapturePage::CapturePage(std::function<Setup()> setup,
                         std::function<std::vector<int>()> monitors,
                         QWidget* parent)
    : QWidget(parent),
      setup_(std::move(setup)),
      monitors_(std::move(monitors)) {
  camera_ = new QComboBox;
  camera_->setEditable(true);
  camera_->addItems({"sim", "webcam:0", "gphoto2"});
  sample_ = new QComboBox;
  for (const std::string& s : BuiltInSampleNames())
    sample_->addItem(QString::fromStdString(s));
  material_ = new QComboBox;
  material_->addItems({"mirror", "metal", "dielectric"});
  model_file_ = new QLineEdit;
  model_file_->setPlaceholderText("(none: the material's recommended model)");
  auto* model_browse = new QPushButton("...");
  auto* model_save = new QPushButton("Save as...");
  folder_ = new QLineEdit("mesoscan-scan");
  auto* folder_browse = new QPushButton("...");
  auto* form = new QFormLayout;
  form->addRow("camera", camera_);
  form->addRow("sim sample", sample_);
  form->addRow("material", material_);
  auto* model_row = new QHBoxLayout;
  model_row->addWidget(model_file_);
  model_row->addWidget(model_browse);
  model_row->addWidget(model_save);
  form->addRow("model file", model_row);
  auto* folder_row = new QHBoxLayout;
  folder_row->addWidget(folder_);
  folder_row->addWidget(folder_browse);
  form->addRow("scan folder", folder_row);

  start_ = new QPushButton("Start");
  pause_ = new QPushButton("Pause");
  cancel_ = new QPushButton("Cancel");
  recover_ = new QPushButton("Recover");
  auto* buttons = new QHBoxLayout;
  for (QPushButton* b : {start_, pause_, cancel_, recover_})
    buttons->addWidget(b);
  buttons->addStretch();
  progress_ = new QProgressBar;
  status_ = new QLabel(
      "The patterns go full screen on the setup's monitors; "
      "the sim camera needs none.");
  status_->setWordWrap(true);
  thumbs_ = new QListWidget;
  thumbs_->setViewMode(QListView::IconMode);
  thumbs_->setIconSize(QSize(96, 72));
  thumbs_->setResizeMode(QListView::Adjust);

  preview_ = new QCheckBox("Live preview (white screens)");
  preview_view_ = new ImageView;
  histogram_ = new HistogramWidget;
  auto* left = new QVBoxLayout;
  left->addLayout(form);
  left->addLayout(buttons);
  left->addWidget(progress_);
  left->addWidget(status_);
  left->addWidget(thumbs_, 1);
  auto* right = new QVBoxLayout;
  right->addWidget(preview_);
  right->addWidget(preview_view_, 1);
  right->addWidget(histogram_);
  auto* layout = new QHBoxLayout(this);
  layout->addLayout(left, 1);
  layout->addLayout(right, 1);
  connect(preview_, &QCheckBox::toggled, this, &CapturePage::SetPreview);

  connect(model_browse, &QPushButton::clicked, this, [this] {
    const QString p =
        QFileDialog::getOpenFileName(this, "Model", "", "Model XML (*.xml)");
    if (!p.isEmpty()) model_file_->setText(p);
  });
  connect(model_save, &QPushButton::clicked, this, [this] {
    const QString p = QFileDialog::getSaveFileName(
        this, "Save model", "model.xml", "Model XML (*.xml)");
    if (!p.isEmpty()) SaveModel(p);
  });
  connect(folder_browse, &QPushButton::clicked, this, [this] {
    const QString d = QFileDialog::getExistingDirectory(this, "Scan folder");
    if (!d.isEmpty()) folder_->setText(d);
  });
  connect(start_, &QPushButton::clicked, this, &CapturePage::Start);
  connect(pause_, &QPushButton::clicked, this, &CapturePage::Pause);
  connect(cancel_, &QPushButton::clicked, this, &CapturePage::Cancel);
  connect(recover_, &QPushButton::clicked, this, &CapturePage::Recover);
  SetState(State::kIdle);
}

CapturePage::~CapturePage() {
  if (stop_) *stop_ = true;
  if (preview_stop_) *preview_stop_ = true;
}

RigOptions CapturePage::Devices() const {
  RigOptions rig;
  rig.camera = camera_->currentText().toStdString();
  rig.sample = sample_->currentText().toStdString();
  rig.sdl.monitors = monitors_();
  return rig;
}

void CapturePage::SetScanFolder(const QString& dir) { folder_->setText(dir); }

std::optional<Model> CapturePage::CurrentModel() {
  try {
    if (!model_file_->text().isEmpty())
      return ReadModel(model_file_->text().toStdString());
    const ModelRecommendation m = RecommendedModel(
        ParseMaterial(material_->currentText().toStdString(), "material"));
    if (m.type == ModelType::kPhaseShift)
      return CreatePhaseShiftModel(m.periods, m.steps);
    return CreateModel(m.type, 64, 64);
  } catch (const std::exception& e) {
    ShowError(this, e.what());
    return std::nullopt;
  }
}

bool CapturePage::SaveModel(const QString& path) {
  const std::optional<Model> model = CurrentModel();
  if (!model) return false;
  try {
    WriteModel(path.toStdString(), *model);
  } catch (const std::exception& e) {
    ShowError(this, e.what());
    return false;
  }
  model_file_->setText(path);
  return true;
}

void CapturePage::SetState(State state) {
  state_ = state;
  const bool running = state == State::kRunning;
  start_->setEnabled(!running);
  start_->setText(state == State::kPaused ? "Resume" : "Start");
  pause_->setEnabled(running);
  cancel_->setEnabled(running || state == State::kPaused);
  recover_->setEnabled(state == State::kDone);
  for (QWidget* w : std::initializer_list<QWidget*>{camera_, sample_, material_,
                                                    model_file_, folder_})
    w->setEnabled(!running && state != State::kPaused);
}

void CapturePage::Start() {
  if (state_ == State::kRunning) return;
  preview_->setChecked(false);  // the capture needs the camera
  const std::optional<Model> model = CurrentModel();
  if (!model) return;
  const Setup setup = setup_();
  const RigOptions rig = Devices();
  const fs::path dir = fs::path(folder_->text().toStdString()) / "capture";
  if (state_ != State::kPaused) thumbs_->clear();
  stop_ = std::make_shared<std::atomic<bool>>(false);
  cancelling_ = false;
  SetState(State::kRunning);
  status_->setText("capturing into " + QString::fromStdString(dir.string()));
  auto stop = stop_;
  QPointer<CapturePage> self(this);
  RunInBackground<CaptureReport>(
      this,
      [=] {
        RigOptions r = rig;
        r.stop = stop.get();
        Rig devices(setup, r);
        CaptureOptions options;
        options.stop = stop.get();
        options.settle = std::chrono::milliseconds(
            rig.camera == "sim" ? 0 : options.settle.count());
        options.on_frame = [self](const CaptureStep& step) {
          const QImage thumb = Thumbnail(*step.photo);
          const QString file = QString::fromStdString(step.file);
          QMetaObject::invokeMethod(
              self,
              [self, step, thumb, file] {
                if (self)
                  self->OnFrame(step.frame, step.frames, file, thumb,
                                step.seconds_left);
              },
              Qt::QueuedConnection);
        };
        return CaptureScan(dir, *model, setup, devices.display(),
                           devices.camera(), options);
      },
      [this, dir](CaptureReport report) {
        SetState(State::kDone);
        status_->setText(QString("captured %1 frames (%2 kept from before) "
                                 "into %3")
                             .arg(report.taken)
                             .arg(report.resumed)
                             .arg(QString::fromStdString(dir.string())));
        emit CaptureFinished();
      },
      [this](QString error) {
        if (stop_ && stop_->load()) {
          // Paused or cancelled: the folder keeps its photos and resumes.
          SetState(cancelling_ ? State::kIdle : State::kPaused);
          status_->setText(error);
          emit CaptureStopped();
          return;
        }
        SetState(State::kIdle);
        status_->setText(error);
        ShowError(this, error);
      });
}

void CapturePage::Pause() {
  if (stop_) *stop_ = true;
}

void CapturePage::Cancel() {
  cancelling_ = true;
  if (state_ == State::kPaused) {
    SetState(State::kIdle);
    emit CaptureStopped();
  } else if (stop_) {
    *stop_ = true;
  }
}

void CapturePage::OnFrame(int frame, int frames, const QString& file,
                          const QImage& thumb, double seconds_left) {
  progress_->setRange(0, frames);
  progress_->setValue(frame + 1);
  status_->setText(QString("%1/%2 %3, %4 s left")
                       .arg(frame + 1)
                       .arg(frames)
                       .arg(file)
                       .arg(seconds_left, 0, 'f', 0));
  thumbs_->addItem(new QListWidgetItem(QIcon(QPixmap::fromImage(thumb)), file));
}

void CapturePage::Recover() {
  const fs::path scan = folder_->text().toStdString();
  recover_->setEnabled(false);
  status_->setText("recovering...");
  RunInBackground<bool>(
      this,
      [scan] {
        const Recovery r = RecoverCapture(scan / "capture", RecoverOptions());
        WriteRecovery(scan / "result", r);
        return true;
      },
      [this, scan](bool) {
        recover_->setEnabled(true);
        status_->setText("normals written to " +
                         QString::fromStdString((scan / "result").string()));
        emit RecoveryWritten(QString::fromStdString(scan.string()));
      },
      [this](QString error) {
        recover_->setEnabled(true);
        status_->setText(error);
        ShowError(this, error);
      });
}

void CapturePage::SetPreview(bool on) {
  if (preview_->isChecked() != on) {
    preview_->setChecked(on);  // comes back here through toggled
    return;
  }
  if (!on) {
    if (preview_stop_) *preview_stop_ = true;
    return;
  }
  if (state_ == State::kRunning) {
    preview_->setChecked(false);
    return;
  }
  const Setup setup = setup_();
  const RigOptions rig = Devices();
  auto stop = preview_stop_ = std::make_shared<std::atomic<bool>>(false);
  auto busy = preview_busy_ = std::make_shared<std::atomic<bool>>(false);
  QPointer<CapturePage> self(this);
  RunInBackground<bool>(
      this,
      [=] {
        RigOptions r = rig;
        r.stop = stop.get();
        Rig devices(setup, r);
        devices.display()->Show(UniformScreenImages(setup, 255));
        while (!stop->load()) {
          const Plane<uint16_t> photo = devices.camera()->Grab();
          if (busy->load()) continue;  // the GUI has not shown the last one
          PreviewPicture picture = MakePreviewPicture(photo);
          *busy = true;
          QMetaObject::invokeMethod(
              self,
              [self, picture, busy] {
                *busy = false;
                if (!self) return;
                self->preview_view_->SetImage(picture.view);
                self->histogram_->SetCounts(
                    picture.histogram,
                    QString("clipped: %1 % of the pixels")
                        .arg(100 * picture.clipped, 0, 'f', 2));
                ++self->preview_frames_;
                emit self->PreviewFrame();
              },
              Qt::QueuedConnection);
        }
        return true;
      },
      [](bool) {},
      [this](QString error) {
        preview_->setChecked(false);
        ShowError(this, error);
      });
}

}  // namespace mesoscan::gui
