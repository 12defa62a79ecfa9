#include "mesoscan/gui/calibrate_page.h"

#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QPainter>
#include <QPushButton>
#include <QVBoxLayout>
#include <algorithm>
#include <filesystem>

#include "mesoscan/calibration/target.h"
#include "mesoscan/gui/errors.h"
#include "mesoscan/gui/worker.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/util/error.h"

namespace mesoscan::gui {
namespace {

enum Column { kUse, kPhoto, kFound, kPoints, kRms };

}  // namespace

CalibratePage::CalibratePage(std::function<Setup()> setup, QWidget* parent)
    : QWidget(parent), setup_(std::move(setup)) {
  auto* add = new QPushButton("Add photos...");
  auto* calibrate = new QPushButton("Calibrate");
  auto* use = new QPushButton("Use in setup");
  auto* import = new QPushButton("Import OpenCV file...");
  type_ = new QComboBox;
  for (TargetType t : {TargetType::kAsymmetricCircles, TargetType::kChessboard,
                       TargetType::kCircles, TargetType::kCharuco})
    type_->addItem(QString::fromStdString(TargetTypeName(t)));
  const TargetOptions defaults;
  columns_ = new QSpinBox;
  columns_->setRange(2, 100);
  columns_->setValue(defaults.columns);
  rows_ = new QSpinBox;
  rows_->setRange(2, 100);
  rows_->setValue(defaults.rows);
  spacing_ = new QDoubleSpinBox;
  spacing_->setRange(0.1, 1000);
  spacing_->setSuffix(" mm");
  spacing_->setValue(defaults.spacing_mm);
  auto* form = new QFormLayout;
  form->addRow("target", type_);
  form->addRow("columns", columns_);
  form->addRow("rows", rows_);
  form->addRow("spacing", spacing_);
  table_ = new QTableWidget(0, 5);
  table_->setHorizontalHeaderLabels(
      {"use", "photo", "found", "points", "RMS px"});
  table_->horizontalHeader()->setSectionResizeMode(kPhoto,
                                                   QHeaderView::Stretch);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  summary_ = new QLabel(
      "Add photos of the target, then Calibrate; click a photo to see the "
      "target found in it; untick one and Calibrate again.");
  summary_->setWordWrap(true);
  view_ = new ImageView;
  auto* buttons = new QHBoxLayout;
  for (QPushButton* b : {add, calibrate, use, import}) buttons->addWidget(b);
  auto* left = new QVBoxLayout;
  left->addLayout(buttons);
  left->addLayout(form);
  left->addWidget(table_, 1);
  left->addWidget(summary_);
  // The screen's pose and the sample plane.
  screen_ = new QComboBox;
  method_ = new QComboBox;
  method_->addItems({"mirror", "bare mirror", "ball"});
  radius_ = new QDoubleSpinBox;
  radius_->setRange(1, 500);
  radius_->setValue(25);
  radius_->setSuffix(" mm");
  thickness_ = new QDoubleSpinBox;
  thickness_->setRange(0, 100);
  thickness_->setSuffix(" mm");
  auto* screen_photos = new QPushButton("Photos / place folders...");
  auto* use_screen = new QPushButton("Use screen pose");
  auto* sample_photo = new QPushButton("Sample plane from a photo...");
  screen_summary_ = new QLabel(
      "Screen by mirror: show screen-board.png (mesoscan calibrate "
      "screen-pattern) full screen, hold the mirror with its board where the "
      "sample goes, tilted so the camera sees the screen in it; one photo per "
      "tilt (3 or more for a bare mirror). By ball: one folder of the code "
      "photos per ball place.");
  screen_summary_->setWordWrap(true);
  auto* screen_form = new QFormLayout;
  screen_form->addRow("screen", screen_);
  screen_form->addRow("method", method_);
  screen_form->addRow("ball radius", radius_);
  screen_form->addRow(screen_photos, use_screen);
  screen_form->addRow("target thickness", thickness_);
  screen_form->addRow(sample_photo);
  left->addLayout(screen_form);
  left->addWidget(screen_summary_);
  auto* layout = new QHBoxLayout(this);
  layout->addLayout(left, 1);
  layout->addWidget(view_, 1);
  connect(screen_photos, &QPushButton::clicked, this, [this] {
    QStringList inputs;
    if (method_->currentText() == "ball") {
      for (;;) {  // one folder per place, until cancelled
        const QString d = QFileDialog::getExistingDirectory(
            this,
            QString("Ball place %1 (cancel: done)").arg(inputs.size() + 1));
        if (d.isEmpty()) break;
        inputs << d;
      }
    } else {
      inputs = QFileDialog::getOpenFileNames(
          this, "Mirror photos", "",
          "Images (*.png *.jpg *.jpeg *.tif *.tiff)");
    }
    if (!inputs.isEmpty())
      CalibrateScreen(method_->currentText(), inputs, radius_->value());
  });
  connect(use_screen, &QPushButton::clicked, this, [this] {
    if (screen_pose_) emit ScreenPoseReady(screen_index_, *screen_pose_);
  });
  connect(sample_photo, &QPushButton::clicked, this, [this] {
    const QString p = QFileDialog::getOpenFileName(
        this, "Photo of the target where the sample goes", "",
        "Images (*.png *.jpg *.jpeg *.tif *.tiff)");
    if (!p.isEmpty()) CalibrateSample(p, thickness_->value());
  });

  connect(add, &QPushButton::clicked, this, [this] {
    const QStringList p = QFileDialog::getOpenFileNames(
        this, "Photos of the target", "",
        "Images (*.png *.jpg *.jpeg *.tif *.tiff)");
    if (!p.isEmpty()) SetPhotos(p);
  });
  connect(calibrate, &QPushButton::clicked, this, &CalibratePage::Calibrate);
  connect(use, &QPushButton::clicked, this, [this] {
    if (calibration_) emit CameraReady(calibration_->camera);
  });
  connect(import, &QPushButton::clicked, this, [this] {
    const QString p = QFileDialog::getOpenFileName(
        this, "OpenCV calibration", "", "OpenCV (*.xml *.yml *.yaml)");
    if (!p.isEmpty()) ImportOpenCv(p);
  });
  connect(table_, &QTableWidget::cellClicked, this,
          [this](int row, int) { ShowPhoto(row); });
}

TargetOptions CalibratePage::Target() const {
  TargetOptions t;
  t.type = ParseTargetType(type_->currentText().toStdString());
  t.columns = columns_->value();
  t.rows = rows_->value();
  t.spacing_mm = spacing_->value();
  return t;
}

void CalibratePage::SetPhotos(const QStringList& paths) {
  table_->setRowCount(0);
  for (const QString& p : paths) {
    const int row = table_->rowCount();
    table_->insertRow(row);
    auto* use = new QTableWidgetItem;
    use->setCheckState(Qt::Checked);
    table_->setItem(row, kUse, use);
    table_->setItem(row, kPhoto, new QTableWidgetItem(p));
    for (int c : {kFound, kPoints, kRms})
      table_->setItem(row, c, new QTableWidgetItem(""));
  }
}

void CalibratePage::SetUsed(int row, bool used) {
  table_->item(row, kUse)->setCheckState(used ? Qt::Checked : Qt::Unchecked);
}

void CalibratePage::Calibrate() {
  std::vector<std::filesystem::path> photos;
  std::vector<int> rows;
  for (int r = 0; r < table_->rowCount(); ++r)
    if (table_->item(r, kUse)->checkState() == Qt::Checked) {
      photos.push_back(table_->item(r, kPhoto)->text().toStdString());
      rows.push_back(r);
    }
  CameraCalibrationOptions options;
  try {
    options.target = Target();
    options.Check();
  } catch (const std::exception& e) {
    ShowError(this, e.what());
    return;
  }
  summary_->setText("calibrating...");
  RunInBackground<CameraCalibration>(
      this, [photos, options] { return CalibrateCamera(photos, options); },
      [this, rows](CameraCalibration c) {
        for (int r = 0; r < table_->rowCount(); ++r)
          for (int col : {kFound, kPoints, kRms})
            table_->item(r, col)->setText("");
        for (std::size_t i = 0; i < c.images.size(); ++i) {
          const CalibrationImage& im = c.images[i];
          const int r = rows[i];
          table_->item(r, kFound)->setText(im.found ? "yes" : "no");
          table_->item(r, kPoints)->setText(QString::number(im.points));
          table_->item(r, kRms)->setText(
              im.found ? QString::number(im.rms_px, 'f', 3) : "");
        }
        const Camera& cam = c.camera;
        summary_->setText(QString("%1 x %2 px, fx %3, fy %4, cx %5, cy %6, "
                                  "k1 %7, k2 %8; RMS %9 px")
                              .arg(cam.width)
                              .arg(cam.height)
                              .arg(cam.K(0, 0), 0, 'f', 2)
                              .arg(cam.K(1, 1), 0, 'f', 2)
                              .arg(cam.K(0, 2), 0, 'f', 2)
                              .arg(cam.K(1, 2), 0, 'f', 2)
                              .arg(cam.distortion[0], 0, 'f', 4)
                              .arg(cam.distortion[1], 0, 'f', 4)
                              .arg(c.rms_px, 0, 'f', 3));
        calibration_ = std::move(c);
        emit Calibrated();
      },
      [this](QString error) {
        summary_->setText(error);
        ShowError(this, error);
      });
}

void CalibratePage::ShowPhoto(int row) {
  if (row < 0 || row >= table_->rowCount()) return;
  const std::filesystem::path path =
      table_->item(row, kPhoto)->text().toStdString();
  const TargetOptions target = Target();
  RunInBackground<QImage>(
      this,
      [path, target] {
        const Plane<uint8_t> grey = ReadGray8(path);
        QImage image = ToQImage(grey).convertToFormat(QImage::Format_RGB888);
        const auto found = DetectTarget(grey, target, DetectionOptions());
        if (found) {
          QPainter p(&image);
          p.setRenderHint(QPainter::Antialiasing);
          p.setPen(QPen(QColor(255, 60, 60), 1.5));
          for (std::size_t i = 0; i < found->image.size(); ++i) {
            const QPointF c(found->image[i].x(), found->image[i].y());
            p.drawEllipse(c, 4, 4);
            if (i > 0)
              p.drawLine(
                  QPointF(found->image[i - 1].x(), found->image[i - 1].y()), c);
          }
        }
        return image;
      },
      [this](QImage image) {
        view_->SetImage(image);
        view_->FitToWindow();
        emit PhotoShown();
      },
      [this](QString error) { ShowError(this, error); });
}

bool CalibratePage::ImportOpenCv(const QString& path) {
  try {
    const Camera camera = ReadOpenCvCalibration(path.toStdString());
    CameraCalibration c;
    c.camera = camera;
    calibration_ = c;
    summary_->setText(QString("imported %1: %2 x %3 px, fx %4")
                          .arg(path)
                          .arg(camera.width)
                          .arg(camera.height)
                          .arg(camera.K(0, 0), 0, 'f', 2));
    emit Calibrated();
  } catch (const std::exception& e) {
    ShowError(this, e.what());
    return false;
  }
  return true;
}

void CalibratePage::SetScreens(const Setup& setup) {
  const int keep = screen_->currentIndex();
  screen_->clear();
  for (std::size_t i = 0; i < setup.screens.size(); ++i)
    screen_->addItem(QString("%1 %2").arg(i).arg(
        QString::fromStdString(setup.screens[i].name)));
  if (keep >= 0 && keep < screen_->count()) screen_->setCurrentIndex(keep);
}

QString CalibratePage::screen_summary() const {
  return screen_summary_->text();
}

void CalibratePage::CalibrateScreen(const QString& method,
                                    const QStringList& inputs,
                                    double ball_radius_mm) {
  const Setup setup = setup_();
  const int index = std::max(0, screen_->currentIndex());
  if (index >= static_cast<int>(setup.screens.size())) {
    ShowError(this, "setup: no screen to calibrate");
    return;
  }
  std::vector<std::filesystem::path> paths;
  for (const QString& p : inputs) paths.push_back(p.toStdString());
  struct Result {
    Eigen::Isometry3d pose;
    QString text;
  };
  screen_summary_->setText("calibrating the screen...");
  RunInBackground<Result>(
      this,
      [setup, index, paths, method, ball_radius_mm] {
        const Screen& screen = setup.screens[index];
        Result r;
        if (method == "ball") {
          std::vector<BallCapture> places;
          for (const auto& dir : paths) {
            Require(std::filesystem::is_directory(dir), dir.string(),
                    "is not a folder of ball photos");
            std::vector<std::filesystem::path> files;
            for (const auto& e : std::filesystem::directory_iterator(dir))
              if (e.is_regular_file()) files.push_back(e.path());
            std::sort(files.begin(), files.end());
            BallCapture place;
            place.name = dir.string();
            for (const auto& f : files) place.photos.push_back(ReadGray8(f));
            places.push_back(std::move(place));
          }
          BallCalibrationOptions o;
          o.radius_mm = ball_radius_mm;
          const BallCalibration c =
              CalibrateScreenWithBall(setup.camera, screen, places, o);
          r.pose = c.camera_from_screen;
          r.text = QString("%1 places, RMS %2 mm (%3 deg)")
                       .arg(c.places.size())
                       .arg(c.rms_mm, 0, 'f', 2)
                       .arg(c.rms_deg, 0, 'f', 3);
        } else {
          std::vector<Plane<uint8_t>> photos;
          for (const auto& p : paths) photos.push_back(ReadGray8(p));
          MirrorCalibrationOptions o;
          o.mirror_target = method == "mirror";
          const MirrorCalibration c = CalibrateScreenWithMirror(
              setup.camera, screen, MakeScreenBoard(screen), photos, paths, o);
          r.pose = c.camera_from_screen;
          r.text = QString(
                       "%1 photos, RMS %2 px, spread between poses "
                       "%3 deg / %4 mm")
                       .arg(c.photos.size())
                       .arg(c.rms_px, 0, 'f', 3)
                       .arg(c.spread_deg, 0, 'f', 3)
                       .arg(c.spread_mm, 0, 'f', 2);
        }
        const Eigen::Vector3d t = r.pose.translation();
        r.text += QString("; screen corner at (%1, %2, %3) mm")
                      .arg(t.x(), 0, 'f', 1)
                      .arg(t.y(), 0, 'f', 1)
                      .arg(t.z(), 0, 'f', 1);
        return r;
      },
      [this, index](Result r) {
        screen_pose_ = r.pose;
        screen_index_ = index;
        screen_summary_->setText(r.text);
        emit ScreenCalibrated();
      },
      [this](QString error) {
        screen_summary_->setText(error);
        ShowError(this, error);
      });
}

void CalibratePage::CalibrateSample(const QString& photo, double thickness_mm) {
  const Setup setup = setup_();
  TargetOptions target;
  try {
    target = Target();
    target.Check();
  } catch (const std::exception& e) {
    ShowError(this, e.what());
    return;
  }
  const std::filesystem::path path = photo.toStdString();
  RunInBackground<SamplePoseResult>(
      this,
      [setup, path, target, thickness_mm] {
        return EstimateSamplePlane(setup.camera, path, target, thickness_mm);
      },
      [this](SamplePoseResult r) {
        SamplePlane plane;
        plane.point = r.point;
        plane.normal = r.normal;
        sample_plane_ = plane;
        screen_summary_->setText(
            QString(
                "sample plane through (%1, %2, %3) mm, normal (%4, %5, %6), "
                "PnP RMS %7 px")
                .arg(r.point.x(), 0, 'f', 2)
                .arg(r.point.y(), 0, 'f', 2)
                .arg(r.point.z(), 0, 'f', 2)
                .arg(r.normal.x(), 0, 'f', 4)
                .arg(r.normal.y(), 0, 'f', 4)
                .arg(r.normal.z(), 0, 'f', 4)
                .arg(r.rms_px, 0, 'f', 3));
        emit SampleCalibrated();
        emit SamplePlaneReady(plane);
      },
      [this](QString error) { ShowError(this, error); });
}

}  // namespace mesoscan::gui
