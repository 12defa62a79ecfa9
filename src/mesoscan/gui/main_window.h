// The application window: Setup, Calibrate, Capture and Results pages. A
// scan is a folder as on the command line; any folder the CLI wrote opens.
#pragma once

#include <QMainWindow>
#include <QTabWidget>

#include "mesoscan/gui/calibrate_page.h"
#include "mesoscan/gui/capture_page.h"
#include "mesoscan/gui/results_page.h"
#include "mesoscan/gui/setup_page.h"

namespace mesoscan::gui {

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  MainWindow();
  // A result (or demo) folder into Results; a capture folder's setup into
  // Setup. False (and a dialog) when it is neither.
  bool OpenFolder(const QString& dir);
  QTabWidget* tabs() { return tabs_; }
  SetupPage* setup_page() { return setup_; }
  CalibratePage* calibrate_page() { return calibrate_; }
  CapturePage* capture_page() { return capture_; }
  ResultsPage* results_page() { return results_; }

 private:
  QTabWidget* tabs_;
  SetupPage* setup_;
  CalibratePage* calibrate_;
  CapturePage* capture_;
  ResultsPage* results_;
};

}  // namespace mesoscan::gui
