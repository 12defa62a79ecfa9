// mesoscan-gui [FOLDER]: the desktop program; FOLDER opens at start.
#include <QApplication>

#include "mesoscan/gui/main_window.h"

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  mesoscan::gui::MainWindow window;
  window.show();
  const QStringList args = app.arguments();
  if (args.size() > 1) window.OpenFolder(args[1]);
  return app.exec();
}
