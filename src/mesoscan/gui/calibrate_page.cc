#include "mesoscan/gui/calibrate_page.h"

#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QPainter>
#include <QPushButton>
#include <QVBoxLayout>

#include "mesoscan/calibration/target.h"
#include "mesoscan/gui/errors.h"
#include "mesoscan/gui/worker.h"
#include "mesoscan/io/image_io.h"

namespace mesoscan::gui {
namespace {

enum Column { kUse, kPhoto, kFound, kPoints, kRms };

}  // namespace

CalibratePage::CalibratePage(QWidget* parent) : QWidget(parent) {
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
      "Add photos of the target, then Calibrate. The screen "
      "by mirror or chrome ball: `mesoscan calibrate "
      "screen` on the command line.");
  summary_->setWordWrap(true);
  view_ = new ImageView;
  auto* buttons = new QHBoxLayout;
  for (QPushButton* b : {add, calibrate, use, import}) buttons->addWidget(b);
  auto* left = new QVBoxLayout;
  left->addLayout(buttons);
  left->addLayout(form);
  left->addWidget(table_, 1);
  left->addWidget(summary_);
  auto* layout = new QHBoxLayout(this);
  layout->addLayout(left, 1);
  layout->addWidget(view_, 1);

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

}  // namespace mesoscan::gui
