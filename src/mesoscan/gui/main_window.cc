#include "mesoscan/gui/main_window.h"

#include <QFileDialog>
#include <QMenuBar>
#include <QStatusBar>
#include <QThreadPool>
#include <algorithm>
#include <filesystem>

#include "mesoscan/gui/errors.h"

namespace mesoscan::gui {
namespace fs = std::filesystem;

MainWindow::MainWindow() {
  setWindowTitle("mesoscan");
  // A live preview holds a worker for as long as it runs: room for the rest.
  QThreadPool* pool = QThreadPool::globalInstance();
  pool->setMaxThreadCount(std::max(4, pool->maxThreadCount()));
  tabs_ = new QTabWidget;
  setup_ = new SetupPage;
  calibrate_ = new CalibratePage([this] { return setup_->setup(); });
  capture_ = new CapturePage([this] { return setup_->setup(); },
                             [this] { return setup_->Monitors(); });
  results_ = new ResultsPage;
  tabs_->addTab(setup_, "Setup");
  tabs_->addTab(calibrate_, "Calibrate");
  tabs_->addTab(capture_, "Capture");
  tabs_->addTab(results_, "Results");
  setCentralWidget(tabs_);
  resize(1200, 800);

  QMenu* file = menuBar()->addMenu("&File");
  file->addAction("&Open folder...", this, [this] {
    const QString d = QFileDialog::getExistingDirectory(this, "Open folder");
    if (!d.isEmpty()) OpenFolder(d);
  });
  file->addAction("&Quit", this, &QWidget::close);

  connect(calibrate_, &CalibratePage::CameraReady, this,
          [this](const Camera& camera) {
            Setup s = setup_->setup();
            s.camera = camera;
            setup_->SetSetup(s);
            statusBar()->showMessage("camera set in the setup");
          });
  // The sample plane replaces the setup's when found; a screen pose when
  // the user takes it ("Use screen pose").
  connect(calibrate_, &CalibratePage::SamplePlaneReady, this,
          [this](const SamplePlane& plane) {
            Setup s = setup_->setup();
            s.sample = plane;
            setup_->SetSetup(s);
            statusBar()->showMessage("sample plane set in the setup");
          });
  connect(calibrate_, &CalibratePage::ScreenPoseReady, this,
          [this](int screen, const Eigen::Isometry3d& pose) {
            Setup s = setup_->setup();
            s.screens[screen].camera_from_screen = pose;
            setup_->SetSetup(s);
            statusBar()->showMessage("screen pose set in the setup");
          });
  connect(setup_, &SetupPage::SetupChanged, this,
          [this] { calibrate_->SetScreens(setup_->setup()); });
  calibrate_->SetScreens(setup_->setup());
  connect(capture_, &CapturePage::RecoveryWritten, this,
          [this](const QString& scan) {
            if (results_->Open(scan)) tabs_->setCurrentWidget(results_);
          });
  connect(results_, &ResultsPage::Opened, this, [this](const QString& d) {
    statusBar()->showMessage("opened " + d);
  });
}

bool MainWindow::OpenFolder(const QString& dir) {
  const fs::path d = dir.toStdString();
  if (fs::exists(d / "normals.npy") ||
      fs::exists(d / "result" / "normals.npy")) {
    if (!results_->Open(dir)) return false;
    // The folder's setup is the one to edit next (a scan of the same rig).
    auto* once = new QObject(this);
    connect(results_, &ResultsPage::Opened, once, [this, once] {
      once->deleteLater();
      if (results_->result().setup) setup_->SetSetup(*results_->result().setup);
    });
    tabs_->setCurrentWidget(results_);
    return true;
  }
  if (fs::exists(d / "setup.json")) {
    if (!setup_->Load(QString::fromStdString((d / "setup.json").string())))
      return false;
    tabs_->setCurrentWidget(setup_);
    return true;
  }
  ShowError(this, dir +
                      ": neither a result (normals.npy) nor a capture "
                      "(setup.json) folder");
  return false;
}

}  // namespace mesoscan::gui
