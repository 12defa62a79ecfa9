#include "mesoscan/gui/setup_page.h"

#include <Eigen/Geometry>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QGuiApplication>
#include <QHBoxLayout>
#include <QPushButton>
#include <QScreen>
#include <QScrollArea>
#include <QVBoxLayout>
#include <chrono>
#include <cmath>
#include <thread>

#include "mesoscan/acquisition/rig.h"
#include "mesoscan/acquisition/sdl_display.h"
#include "mesoscan/evaluation/setup_figure.h"
#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/geometry/tilt_range.h"
#include "mesoscan/gui/errors.h"
#include "mesoscan/gui/worker.h"

namespace mesoscan::gui {
namespace {

constexpr double kDeg = M_PI / 180;

// Rotation angles (deg) about x, then y, then z of camera_from_screen.
Eigen::Vector3d AnglesOf(const Eigen::Isometry3d& t) {
  return t.linear().eulerAngles(2, 1, 0).reverse() / kDeg;
}
void SetAngle(Eigen::Isometry3d* t, int axis, double deg) {
  Eigen::Vector3d a = AnglesOf(*t);
  a[axis] = deg;
  t->linear() = (Eigen::AngleAxisd(a.z() * kDeg, Eigen::Vector3d::UnitZ()) *
                 Eigen::AngleAxisd(a.y() * kDeg, Eigen::Vector3d::UnitY()) *
                 Eigen::AngleAxisd(a.x() * kDeg, Eigen::Vector3d::UnitX()))
                    .toRotationMatrix();
}

}  // namespace

SetupPage::SetupPage(QWidget* parent) : QWidget(parent) {
  auto* load = new QPushButton("Load setup.json...");
  auto* save = new QPushButton("Save setup.json...");
  screen_ = new QComboBox;
  auto* form = new QFormLayout;
  form->addRow(load, save);
  auto c = [](auto f) { return f; };
  AddField(form, "camera width", " px", 1, 100000, 0,
           c([](const Setup& s, int) { return s.camera.width; }),
           c([](Setup* s, int, double v) { s->camera.width = int(v); }));
  AddField(form, "camera height", " px", 1, 100000, 0,
           c([](const Setup& s, int) { return s.camera.height; }),
           c([](Setup* s, int, double v) { s->camera.height = int(v); }));
  AddField(form, "camera fx", " px", 1, 1e6, 2,
           c([](const Setup& s, int) { return s.camera.K(0, 0); }),
           c([](Setup* s, int, double v) { s->camera.K(0, 0) = v; }));
  AddField(form, "camera fy", " px", 1, 1e6, 2,
           c([](const Setup& s, int) { return s.camera.K(1, 1); }),
           c([](Setup* s, int, double v) { s->camera.K(1, 1) = v; }));
  AddField(form, "camera cx", " px", -1e5, 1e5, 2,
           c([](const Setup& s, int) { return s.camera.K(0, 2); }),
           c([](Setup* s, int, double v) { s->camera.K(0, 2) = v; }));
  AddField(form, "camera cy", " px", -1e5, 1e5, 2,
           c([](const Setup& s, int) { return s.camera.K(1, 2); }),
           c([](Setup* s, int, double v) { s->camera.K(1, 2) = v; }));
  const char* distortion[5] = {"k1", "k2", "p1", "p2", "k3"};
  for (int k = 0; k < 5; ++k)
    AddField(
        form, QString("camera ") + distortion[k], "", -10, 10, 6,
        [k](const Setup& s, int) { return s.camera.distortion[k]; },
        [k](Setup* s, int, double v) { s->camera.distortion[k] = v; });
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    AddField(
        form, QString("sample ") + axes[a], " mm", -1e4, 1e4, 2,
        [a](const Setup& s, int) { return s.sample.point[a]; },
        [a](Setup* s, int, double v) { s->sample.point[a] = v; });
  }
  for (int a = 0; a < 3; ++a)
    AddField(
        form, QString("sample normal ") + axes[a], "", -1, 1, 4,
        [a](const Setup& s, int) { return s.sample.normal[a]; },
        [a](Setup* s, int, double v) { s->sample.normal[a] = v; });
  form->addRow("screen", screen_);
  AddField(
      form, "screen width px", " px", 1, 100000, 0,
      c([](const Setup& s, int i) { return s.screens[i].width_px; }),
      c([](Setup* s, int i, double v) { s->screens[i].width_px = int(v); }));
  AddField(
      form, "screen height px", " px", 1, 100000, 0,
      c([](const Setup& s, int i) { return s.screens[i].height_px; }),
      c([](Setup* s, int i, double v) { s->screens[i].height_px = int(v); }));
  for (int a = 0; a < 2; ++a)
    AddField(
        form, QString("screen pitch ") + axes[a], " mm", 0.001, 10, 4,
        [a](const Setup& s, int i) { return s.screens[i].pixel_pitch_mm[a]; },
        [a](Setup* s, int i, double v) {
          s->screens[i].pixel_pitch_mm[a] = v;
        });
  for (int a = 0; a < 3; ++a)
    AddField(
        form, QString("screen corner ") + axes[a], " mm", -1e4, 1e4, 2,
        [a](const Setup& s, int i) {
          return s.screens[i].camera_from_screen.translation()[a];
        },
        [a](Setup* s, int i, double v) {
          s->screens[i].camera_from_screen.translation()[a] = v;
        });
  for (int a = 0; a < 3; ++a)
    AddField(
        form, QString("screen rotation ") + axes[a], " deg", -360, 360, 3,
        [a](const Setup& s, int i) {
          return AnglesOf(s.screens[i].camera_from_screen)[a];
        },
        [a](Setup* s, int i, double v) {
          SetAngle(&s->screens[i].camera_from_screen, a, v);
        });

  // Tape-measure numbers.
  auto* tape_box = new QGroupBox("From tape-measure numbers");
  auto* tape = new QFormLayout(tape_box);
  rig_ = new QComboBox;
  rig_->addItems({"two-screen", "camera-above-screen"});
  tape->addRow("rig", rig_);
  const TwoScreenOptions two;
  struct Tape {
    const char* name;
    const char* suffix;
    double lo, hi, value;
    int decimals;
  };
  for (const Tape& t : std::initializer_list<Tape>{
           {"camera width", " px", 16, 100000, double(two.camera_width), 0},
           {"camera height", " px", 16, 100000, double(two.camera_height), 0},
           {"field of view", " mm", 1, 5000, two.field_of_view_mm, 1},
           {"distance", " mm", 10, 10000, two.distance_mm, 1},
           {"screen width", " px", 16, 100000, double(two.screen_width_px), 0},
           {"screen height", " px", 16, 100000, double(two.screen_height_px),
            0},
           {"pixel pitch", " mm", 0.01, 5, two.pixel_pitch_mm, 4},
           {"gap", " mm", 0, 5000, two.gap_mm, 1},
           {"sample tilt", " deg", -60, 60, 0, 2}}) {
    auto* box = new QDoubleSpinBox;
    box->setRange(t.lo, t.hi);
    box->setDecimals(t.decimals);
    box->setSuffix(t.suffix);
    box->setValue(t.value);
    tape->addRow(t.name, box);
    tape_.push_back({t.name, box});
  }
  auto* make = new QPushButton("Make setup");
  tape->addRow(make);

  auto* monitor_box = new QGroupBox("Monitors");
  auto* monitor_layout = new QVBoxLayout(monitor_box);
  monitors_ = new QListWidget;
  monitors_->setMaximumHeight(80);
  auto* identify = new QPushButton("Identify");
  monitor_form_ = new QFormLayout;
  monitor_layout->addWidget(monitors_);
  monitor_layout->addWidget(identify);
  monitor_layout->addLayout(monitor_form_);

  auto* left = new QWidget;
  auto* left_layout = new QVBoxLayout(left);
  auto* form_box = new QGroupBox("setup.json");
  form_box->setLayout(form);
  left_layout->addWidget(form_box);
  left_layout->addWidget(tape_box);
  left_layout->addWidget(monitor_box);
  left_layout->addStretch();
  auto* scroll = new QScrollArea;
  scroll->setWidget(left);
  scroll->setWidgetResizable(true);
  scroll->setMinimumWidth(380);
  scroll->setMaximumWidth(440);

  drawing_ = new ImageView;
  message_ = new QLabel;
  message_->setWordWrap(true);
  auto* right = new QVBoxLayout;
  right->addWidget(drawing_, 1);
  right->addWidget(message_);
  auto* layout = new QHBoxLayout(this);
  layout->addWidget(scroll);
  layout->addLayout(right, 1);

  redraw_timer_.setSingleShot(true);
  redraw_timer_.setInterval(100);
  connect(&redraw_timer_, &QTimer::timeout, this, &SetupPage::Redraw);
  connect(screen_, &QComboBox::currentIndexChanged, this, [this] {
    if (!filling_) FillForm();
  });
  connect(load, &QPushButton::clicked, this, [this] {
    const QString p =
        QFileDialog::getOpenFileName(this, "setup.json", "", "JSON (*.json)");
    if (!p.isEmpty()) Load(p);
  });
  connect(save, &QPushButton::clicked, this, [this] {
    const QString p = QFileDialog::getSaveFileName(
        this, "setup.json", "setup.json", "JSON (*.json)");
    if (!p.isEmpty()) Save(p);
  });
  connect(make, &QPushButton::clicked, this,
          [this] { MakeFromTapeMeasure(rig_->currentText()); });
  connect(identify, &QPushButton::clicked, this, [this] { Identify(); });
  SetSetup(MakeTwoScreenSetup(TwoScreenOptions()));
}

void SetupPage::AddField(QFormLayout* form, const QString& name,
                         const QString& suffix, double lo, double hi,
                         int decimals,
                         std::function<double(const Setup&, int)> get,
                         std::function<void(Setup*, int, double)> set) {
  auto* box = new QDoubleSpinBox;
  box->setRange(lo, hi);
  box->setDecimals(decimals);
  box->setSuffix(suffix);
  box->setKeyboardTracking(false);
  box->setObjectName(name);
  form->addRow(name, box);
  bindings_.push_back({name, box, std::move(get), std::move(set)});
  connect(box, &QDoubleSpinBox::valueChanged, this, [this] {
    if (!filling_) ReadForm();
  });
}

QDoubleSpinBox* SetupPage::Field(const QString& name) const {
  for (const Binding& b : bindings_)
    if (b.name == name) return b.box;
  return nullptr;
}

QDoubleSpinBox* SetupPage::TapeField(const QString& name) const {
  for (const auto& [n, box] : tape_)
    if (n == name) return box;
  return nullptr;
}

void SetupPage::SetSetup(const Setup& setup) {
  setup_ = setup;
  filling_ = true;
  screen_->clear();
  for (std::size_t i = 0; i < setup_.screens.size(); ++i)
    screen_->addItem(QString("%1 %2").arg(i).arg(
        QString::fromStdString(setup_.screens[i].name)));
  filling_ = false;
  FillForm();
  FillMonitors();
  redraw_timer_.start();
  emit SetupChanged();
}

void SetupPage::FillForm() {
  filling_ = true;
  const int s = std::max(0, screen_->currentIndex());
  for (Binding& b : bindings_) {
    const bool screen_field = b.name.startsWith("screen");
    b.box->setEnabled(!screen_field || !setup_.screens.empty());
    if (screen_field && setup_.screens.empty()) continue;
    b.box->setValue(b.get(setup_, s));
  }
  filling_ = false;
}

void SetupPage::ReadForm() {
  const int s = std::max(0, screen_->currentIndex());
  Setup next = setup_;
  for (const Binding& b : bindings_) {
    if (b.name.startsWith("screen") && next.screens.empty()) continue;
    // Rotations are rewritten only when edited (Euler angles do not
    // round-trip every rotation exactly).
    if (b.name.startsWith("screen rotation") &&
        std::abs(b.get(next, s) - b.box->value()) < 1e-6)
      continue;
    b.set(&next, s, b.box->value());
  }
  setup_ = next;
  redraw_timer_.start();
  emit SetupChanged();
}

void SetupPage::Redraw() {
  try {
    setup_.Check();
    const TiltReport report = MeasurableTilts(setup_, TiltRangeOptions());
    drawing_->SetImage(ToQImage(MakeSetupFigure(setup_, report)));
    message_->setText("");
  } catch (const std::exception& e) {
    // Shown beside the drawing while typing, not as a dialog.
    message_->setText(QString("setup: ") + e.what());
  }
  emit Redrawn();
}

bool SetupPage::Load(const QString& path) {
  try {
    SetSetup(ReadSetup(path.toStdString()));
  } catch (const std::exception& e) {
    ShowError(this, e.what());
    return false;
  }
  return true;
}

bool SetupPage::Save(const QString& path) {
  try {
    setup_.Check(path.toStdString());
    WriteSetup(path.toStdString(), setup_);
  } catch (const std::exception& e) {
    ShowError(this, e.what());
    return false;
  }
  return true;
}

bool SetupPage::MakeFromTapeMeasure(const QString& rig) {
  auto v = [this](const char* name) { return TapeField(name)->value(); };
  // The fields both forms have, by the same names.
  auto fill = [&](auto* o) {
    o->camera_width = int(v("camera width"));
    o->camera_height = int(v("camera height"));
    o->field_of_view_mm = v("field of view");
    o->distance_mm = v("distance");
    o->screen_width_px = int(v("screen width"));
    o->screen_height_px = int(v("screen height"));
    o->pixel_pitch_mm = v("pixel pitch");
    o->sample_tilt_deg = v("sample tilt");
  };
  try {
    if (rig == "two-screen") {
      TwoScreenOptions o;
      fill(&o);
      o.gap_mm = v("gap");
      o.Check();
      SetSetup(MakeTwoScreenSetup(o));
    } else {
      CameraAboveScreenOptions o;
      fill(&o);
      o.screen_gap_mm = v("gap");
      o.Check();
      SetSetup(MakeCameraAboveScreenSetup(o));
    }
  } catch (const std::exception& e) {
    ShowError(this, e.what());
    return false;
  }
  return true;
}

void SetupPage::FillMonitors() {
  monitors_->clear();
  // SDL's monitors: the indices the capture's full-screen windows use.
  std::vector<MonitorInfo> found;
  try {
    found = ListMonitors();
  } catch (const std::exception& e) {
    monitors_->addItem(QString("no monitors: ") + e.what());
  }
  for (const MonitorInfo& m : found)
    monitors_->addItem(QString("%1: %2, %3 x %4 px at (%5, %6)")
                           .arg(m.index)
                           .arg(QString::fromStdString(m.name))
                           .arg(m.width)
                           .arg(m.height)
                           .arg(m.x)
                           .arg(m.y));
  while (monitor_form_->rowCount() > 0) monitor_form_->removeRow(0);
  monitor_of_screen_.clear();
  for (std::size_t i = 0; i < setup_.screens.size(); ++i) {
    auto* box = new QComboBox;
    for (const MonitorInfo& m : found)
      box->addItem(QString("monitor %1").arg(m.index));
    if (static_cast<int>(i) < box->count()) box->setCurrentIndex(int(i));
    monitor_form_->addRow(QString("screen %1 on").arg(i), box);
    monitor_of_screen_.push_back(box);
  }
}

void SetupPage::Identify() {
  // `mesoscan display --chart ids` for two seconds: each setup screen's
  // index, full screen, on the monitor assigned to it.
  const Setup setup = setup_;
  SdlDisplayOptions options;
  options.monitors = Monitors();
  RunInBackground<bool>(
      this,
      [setup, options] {
        SdlDisplay display(setup, options);
        display.Show(TestChart(setup, "ids"));
        std::this_thread::sleep_for(std::chrono::seconds(2));
        return true;
      },
      [this](bool) { emit Identified(); },
      [this](QString error) { ShowError(this, error); });
}

std::vector<int> SetupPage::Monitors() const {
  std::vector<int> m;
  for (const QComboBox* box : monitor_of_screen_)
    m.push_back(box->currentIndex() < 0 ? 0 : box->currentIndex());
  return m;
}

}  // namespace mesoscan::gui
