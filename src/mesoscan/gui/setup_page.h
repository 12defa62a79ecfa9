// Setup: setup.json's numbers with units and ranges, a to-scale drawing of
// camera, screens and sample (from above and from the side) that follows
// every change, the setup from tape-measure numbers, and the monitors that
// show the screens.
#pragma once

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QListWidget>
#include <QTimer>
#include <QWidget>
#include <functional>
#include <vector>

#include "mesoscan/geometry/setup.h"
#include "mesoscan/gui/widgets.h"

namespace mesoscan::gui {

class SetupPage : public QWidget {
  Q_OBJECT
 public:
  explicit SetupPage(QWidget* parent = nullptr);
  const Setup& setup() const { return setup_; }
  void SetSetup(const Setup& setup);
  bool Load(const QString& path);  // a dialog and no change on failure
  bool Save(const QString& path);  // atomically; a dialog on failure
  // The form's field for `name` (e.g. "camera fx", "sample z", "screen
  // width px"), for tests and scripting; null when none.
  QDoubleSpinBox* Field(const QString& name) const;
  // Tape-measure numbers -> setup: rig "two-screen" or "camera-above-screen".
  bool MakeFromTapeMeasure(const QString& rig);
  QDoubleSpinBox* TapeField(const QString& name) const;
  // SDL monitor index per setup screen, as assigned here.
  std::vector<int> Monitors() const;
  // Each screen's index in big digits on its monitor for two seconds.
  void Identify();
  QListWidget* monitor_list() { return monitors_; }
  ImageView* drawing() { return drawing_; }
  QString drawing_message() const { return message_->text(); }

 signals:
  void SetupChanged();
  void Redrawn();
  void Identified();

 private:
  struct Binding {
    QString name;
    QDoubleSpinBox* box;
    std::function<double(const Setup&, int screen)> get;
    std::function<void(Setup*, int screen, double)> set;
  };
  void AddField(QFormLayout* form, const QString& name, const QString& suffix,
                double lo, double hi, int decimals,
                std::function<double(const Setup&, int)> get,
                std::function<void(Setup*, int, double)> set);
  void FillForm();
  void ReadForm();
  void Redraw();
  void FillMonitors();

  Setup setup_;
  std::vector<Binding> bindings_;
  std::vector<std::pair<QString, QDoubleSpinBox*>> tape_;
  QComboBox* screen_;
  QComboBox* rig_;
  QListWidget* monitors_;
  std::vector<QComboBox*> monitor_of_screen_;
  QFormLayout* monitor_form_;
  ImageView* drawing_;
  QLabel* message_;
  QTimer redraw_timer_;
  bool filling_ = false;
};

}  // namespace mesoscan::gui
