#include "mesoscan/gui/results_page.h"

#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QMenu>
#include <QPushButton>
#include <QSpinBox>
#include <QSplitter>
#include <QTabWidget>
#include <QToolButton>
#include <QVBoxLayout>

#include "mesoscan/gui/errors.h"
#include "mesoscan/gui/worker.h"
#include "mesoscan/illumination/model_io.h"
#include "mesoscan/io/capture_manifest.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/simulation/simulated_capture.h"
#include "mesoscan/surface/integrate.h"
#include "mesoscan/surface/mesh.h"
#include "mesoscan/surface/relight.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/image.h"

namespace mesoscan::gui {
namespace {

constexpr char kRelit[] = "relit";
constexpr char kPredicted[] = "predicted photo";

// The capture's model and its photo of `pattern` (-1 black, -2 white).
struct CapturePhoto {
  Model model;
  Plane<uint16_t> photo;
};
CapturePhoto ReadCapturePhoto(const std::filesystem::path& capture,
                              int pattern) {
  const CaptureManifest m = ReadCaptureManifest(capture);
  CapturePhoto c{ReadModel(m.model), {}};
  const std::filesystem::path path =
      pattern >= 0 ? (pattern < static_cast<int>(m.images.size())
                          ? m.images[pattern]
                          : std::filesystem::path())
                   : (pattern == kBlackPattern ? m.black : m.white);
  Require(!path.empty(), (capture / "manifest.json").string(),
          "has no photo of pattern " + std::to_string(pattern));
  c.photo = ReadIntensity(path);
  return c;
}

QString Number(double v, int digits) {
  return std::isfinite(v) ? QString::number(v, 'f', digits) : "-";
}

QString Vector(const Eigen::Vector3f& v, int digits) {
  if (!v.allFinite()) return "-";
  return QString("(%1, %2, %3)")
      .arg(v.x(), 0, 'f', digits)
      .arg(v.y(), 0, 'f', digits)
      .arg(v.z(), 0, 'f', digits);
}

}  // namespace

ResultsPage::ResultsPage(QWidget* parent) : QWidget(parent) {
  auto* open = new QPushButton("Open result...");
  auto* compare = new QPushButton("Compare with...");
  auto* fit = new QPushButton("Fit");
  auto* save = new QToolButton;
  save->setText("Export");
  save->setPopupMode(QToolButton::InstantPopup);
  auto* export_menu = new QMenu(save);
  save->setMenu(export_menu);
  auto* integrate = new QPushButton("Integrate");
  layers_ = new QComboBox;
  layers_->setObjectName("layers");
  title_ = new QLabel("No result open: File > Open, or run a scan.");
  auto* bar = new QHBoxLayout;
  bar->addWidget(open);
  bar->addWidget(compare);
  bar->addWidget(new QLabel("Layer:"));
  bar->addWidget(layers_);
  bar->addWidget(fit);
  bar->addWidget(save);
  bar->addWidget(integrate);
  bar->addStretch();

  view_ = new ImageView;
  second_view_ = new ImageView;
  second_view_->hide();
  auto* views = new QSplitter(Qt::Horizontal);
  views->addWidget(view_);
  views->addWidget(second_view_);

  inspector_ = new QLabel("Click a pixel.");
  inspector_->setObjectName("inspector");
  inspector_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  inspector_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  inspector_->setMinimumWidth(260);
  plot_ = new PlotWidget;
  hemisphere_ = new HemisphereWidget;
  auto* relight_box = new QGroupBox("Relight (drag the light)");
  auto* relight_layout = new QVBoxLayout(relight_box);
  relight_layout->addWidget(hemisphere_, 0, Qt::AlignHCenter);
  auto* predict_box = new QGroupBox("Predicted photo (left) vs photo (right)");
  auto* predict_layout = new QHBoxLayout(predict_box);
  pattern_ = new QSpinBox;
  pattern_->setRange(-2, 9999);
  pattern_->setValue(-2);
  pattern_->setToolTip("pattern index; -1 black, -2 white");
  auto* predict = new QPushButton("Render");
  auto* predict_model = new QPushButton("Model...");
  predict_model->setToolTip(
      "render another model's pattern (none: the capture's)");
  predict_layout->addWidget(new QLabel("pattern"));
  predict_layout->addWidget(pattern_);
  predict_layout->addWidget(predict);
  predict_layout->addWidget(predict_model);
  auto* side = new QVBoxLayout;
  side->addWidget(inspector_, 1);
  side->addWidget(plot_);
  side->addWidget(relight_box);
  side->addWidget(predict_box);
  auto* side_widget = new QWidget;
  side_widget->setLayout(side);
  side_widget->setMaximumWidth(340);

  // The OpenGL view is made when its tab is first shown (a page that never
  // shows it needs no OpenGL).
  auto* surface_page = new QWidget;
  surface_layout_ = new QVBoxLayout(surface_page);
  auto* surface_layout = surface_layout_;
  auto* exaggeration = new QDoubleSpinBox;
  exaggeration->setRange(0.1, 100);
  exaggeration->setValue(1);
  exaggeration->setPrefix("relief x ");
  exaggeration_ = exaggeration;
  surface_layout->addWidget(exaggeration);
  centre_ = new QTabWidget;
  centre_->addTab(views, "Image");
  centre_->addTab(surface_page, "3D surface (integrate first)");
  connect(centre_, &QTabWidget::currentChanged, this, [this](int tab) {
    if (tab == 1) surface_view();
  });
  auto* body = new QHBoxLayout;
  body->addWidget(centre_, 1);
  body->addWidget(side_widget);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(bar);
  layout->addWidget(title_);
  layout->addLayout(body, 1);

  connect(open, &QPushButton::clicked, this, [this] {
    const QString d = QFileDialog::getExistingDirectory(this, "Result folder");
    if (!d.isEmpty()) Open(d);
  });
  connect(compare, &QPushButton::clicked, this, [this] {
    const QString d =
        QFileDialog::getExistingDirectory(this, "Second result folder");
    if (!d.isEmpty()) OpenSecond(d);
  });
  connect(fit, &QPushButton::clicked, view_, &ImageView::FitToWindow);
  connect(save, &QPushButton::clicked, this, [this] {
    const QString p =
        QFileDialog::getSaveFileName(this, "Export layer", "", "PNG (*.png)");
    if (!p.isEmpty()) ExportLayer(p);
  });
  connect(layers_, &QComboBox::currentTextChanged, this,
          [this] { ShowCurrentLayer(); });
  connect(view_, &ImageView::PixelClicked, this, &ResultsPage::Inspect);
  connect(second_view_, &ImageView::PixelClicked, this, &ResultsPage::Inspect);
  // The two views pan and zoom together.
  connect(view_, &ImageView::ViewChanged, second_view_, &ImageView::SetView);
  connect(second_view_, &ImageView::ViewChanged, view_, &ImageView::SetView);
  connect(hemisphere_, &HemisphereWidget::LightChanged, this,
          &ResultsPage::RequestRelight);
}

bool ResultsPage::Open(const QString& dir) {
  // What can be told at once is; the files are read by workers, so the
  // window never waits on 500 MB of a 13.5 MP result: the normals, then the
  // other layers (Opened, then LayersLoaded). Should a file fail to read,
  // a dialog, and the result shown before stays.
  const std::filesystem::path d = dir.toStdString();
  try {
    Require(std::filesystem::is_directory(d), d.string(), "is not a folder");
    Require(std::filesystem::exists(d / "normals.npy") ||
                std::filesystem::exists(d / "result" / "normals.npy"),
            d.string(),
            "holds no normals.npy (not a result folder of mesoscan recover)");
  } catch (const std::exception& e) {
    ShowError(this, e.what());
    return false;
  }
  const int generation = ++open_generation_;
  auto previous = result_;
  auto failed = [this, generation, previous](QString error) {
    if (generation != open_generation_) return;
    if (previous && previous != result_) Show(previous, true);
    ShowError(this, error);
  };
  title_->setText("reading " + dir + " ...");
  RunInBackground<std::shared_ptr<const ResultFolder>>(
      this,
      [d] {
        return std::make_shared<const ResultFolder>(
            ReadResultFolder(d, ResultParts::kNormals));
      },
      [this, generation, dir,
       failed](std::shared_ptr<const ResultFolder> normals) {
        if (generation != open_generation_) return;
        Show(normals, true);
        emit Opened(dir);
        RunInBackground<std::shared_ptr<const ResultFolder>>(
            this,
            [normals] {
              auto full = std::make_shared<ResultFolder>();
              full->dir = normals->dir;
              full->capture_dir = normals->capture_dir;
              full->setup = normals->setup;
              full->normals = normals->normals.Clone();
              ReadResultLayers(full.get());
              return std::shared_ptr<const ResultFolder>(std::move(full));
            },
            [this, generation](std::shared_ptr<const ResultFolder> full) {
              if (generation != open_generation_) return;
              Show(full, false);
              emit LayersLoaded();
            },
            failed);
      },
      failed);
  return true;
}

void ResultsPage::Show(std::shared_ptr<const ResultFolder> result, bool fresh) {
  result_ = std::move(result);
  const QString current = layers_->currentText();
  layers_->blockSignals(true);
  layers_->clear();
  for (ResultLayer l : AllResultLayers())
    if (HasResultLayer(*result_, l))
      layers_->addItem(QString::fromStdString(ResultLayerName(l)));
  layers_->addItem(kRelit);
  if (result_->setup) layers_->addItem(kPredicted);
  const int keep = layers_->findText(current);
  layers_->setCurrentIndex(keep >= 0 ? keep : 0);
  layers_->blockSignals(false);
  title_->setText(
      QString("%1  (%2 x %3)%4")
          .arg(QString::fromStdString(result_->dir.string()))
          .arg(result_->width())
          .arg(result_->height_px())
          .arg(result_->capture_dir.empty()
                   ? "  no capture found"
                   : "  capture: " + QString::fromStdString(
                                         result_->capture_dir.string())));
  // At most about 512 vertices along the longer side: a 4500 x 3000 result
  // orbits as smoothly as a small one.
  const int step = std::max(
      1, (std::max(result_->width(), result_->height_px()) + 511) / 512);
  view_mesh_ = ViewMesh(*result_, step);
  if (surface_) surface_->SetMesh(view_mesh_);
  centre_->setTabText(1, result_->height.empty()
                             ? "3D surface (integrate first)"
                             : "3D surface");
  if (!fresh) {
    // The same normals with their layers: keep the view, the relit image
    // and the inspected pixel (now with every value).
    ShowCurrentLayer();
    if (inspected_) {
      inspected_ = InspectPixel(*result_, inspected_->x, inspected_->y);
      inspector_->setText(InspectorText());
    }
    return;
  }
  inspected_.reset();
  inspector_->setText("Click a pixel.");
  plot_->SetValues({}, {}, "");
  view_->SetMarker({-1, -1});
  relit_ = Plane<uint8_t>();
  predicted_ = Plane<uint16_t>();
  predicted_image_ = photo_image_ = QImage();
  ShowCurrentLayer();
  view_->FitToWindow();
  RequestRelight();
}

bool ResultsPage::OpenSecond(const QString& dir) {
  const std::filesystem::path d = dir.toStdString();
  try {
    Require(std::filesystem::is_directory(d), d.string(), "is not a folder");
  } catch (const std::exception& e) {
    ShowError(this, e.what());
    return false;
  }
  RunInBackground<std::shared_ptr<const ResultFolder>>(
      this,
      [d] { return std::make_shared<const ResultFolder>(ReadResultFolder(d)); },
      [this, dir](std::shared_ptr<const ResultFolder> r) {
        if (result_ && (r->width() != result_->width() ||
                        r->height_px() != result_->height_px())) {
          ShowError(this, dir + QString(": its normals are %1 x %2, the open "
                                        "result's %3 x %4")
                                    .arg(r->width())
                                    .arg(r->height_px())
                                    .arg(result_->width())
                                    .arg(result_->height_px()));
          return;
        }
        second_ = std::move(r);
        second_view_->show();
        ShowCurrentLayer();
        second_view_->SetView(view_->zoom(), view_->offset());
        emit SecondOpened();
      },
      [this](QString error) { ShowError(this, error); });
  return true;
}

QStringList ResultsPage::LayerNames() const {
  QStringList names;
  for (int i = 0; i < layers_->count(); ++i) names << layers_->itemText(i);
  return names;
}

bool ResultsPage::ShowLayer(const QString& name) {
  const int i = layers_->findText(name);
  if (i < 0) return false;
  layers_->setCurrentIndex(i);
  ShowCurrentLayer();
  return true;
}

QString ResultsPage::layer() const { return layers_->currentText(); }

QImage ResultsPage::LayerImage(const ResultFolder& r,
                               const QString& name) const {
  if (name == kRelit)
    return &r == result_.get() && !relit_.empty() ? ToQImage(relit_) : QImage();
  for (ResultLayer l : AllResultLayers())
    if (QString::fromStdString(ResultLayerName(l)) == name)
      return ToQImage(ResultLayerImage(r, l));
  return QImage();
}

void ResultsPage::ShowCurrentLayer() {
  if (!result_) return;
  const QImage image = LayerImage(*result_, layer());
  if (!image.isNull()) view_->SetImage(image);
  if (layer() == kPredicted && !photo_image_.isNull()) {
    second_view_->show();
    second_view_->SetImage(photo_image_);
  } else if (second_) {
    // The second result's relit image is not computed: its normals instead.
    const QString name =
        layer() == kRelit || layer() == kPredicted ? "normals" : layer();
    second_view_->SetImage(LayerImage(*second_, name));
  } else {
    second_view_->hide();
  }
}

void ResultsPage::Inspect(int x, int y) {
  if (!result_ || x < 0 || y < 0 || x >= result_->width() ||
      y >= result_->height_px())
    return;
  inspected_ = InspectPixel(*result_, x, y);
  view_->SetMarker({x, y});
  second_view_->SetMarker({x, y});
  inspector_->setText(InspectorText());
  // The photos are read off the GUI thread; only the latest click shows.
  plot_->SetValues({}, {}, "reading the photos...");
  if (result_->capture_dir.empty()) {
    plot_->SetValues({}, {}, "no capture: no photo values");
    return;
  }
  const int request = ++photo_request_;
  const std::filesystem::path capture = result_->capture_dir;
  RunInBackground<std::vector<PhotoValue>>(
      this, [capture, x, y] { return PhotoValuesAt(capture, x, y); },
      [this, request, x, y](std::vector<PhotoValue> v) {
        if (request != photo_request_) return;
        QVector<double> values;
        QStringList labels;
        for (const PhotoValue& p : v) {
          values << p.value;
          labels << QString::fromStdString(p.name);
        }
        plot_->SetValues(values, labels,
                         QString("photo values at (%1, %2)").arg(x).arg(y));
        emit PhotoValuesShown();
      },
      [this](QString error) {
        plot_->SetValues({}, {}, "");
        ShowError(this, error);
      });
}

QString ResultsPage::InspectorText() const {
  if (!inspected_) return "Click a pixel.";
  const PixelReport& p = *inspected_;
  QString t = QString("<b>pixel (%1, %2)</b><br>").arg(p.x).arg(p.y);
  if (!p.has_normal) return t + "no normal";
  t += "normal (camera): " + Vector(p.normal_in_camera, 4) + "<br>";
  t += "normal (sample): " + Vector(p.normal_in_sample, 4) + "<br>";
  t += QString("slope dz/dx, dz/dy: %1, %2<br>")
           .arg(Number(p.slope.x(), 4), Number(p.slope.y(), 4));
  t += "angle to base plane: " + Number(p.tilt_deg, 2) + " deg<br>";
  t += "confidence: " + Number(p.confidence, 3) + "<br>";
  t += "expected error: " + Number(p.expected_error_deg, 2) +
       " deg, within 1 deg: " + Number(p.within_1deg, 2) + "<br>";
  t += "gloss (Phong n): " + Number(p.gloss, 0) + "<br>";
  t += "height: " + Number(p.height, 4) + " mm<br>";
  t += "screen point: " +
       (p.screen >= 0 ? QString("screen %1 ").arg(p.screen) +
                            Vector(p.screen_point, 2) + " mm"
                      : QString("-")) +
       "<br>";
  t += "error against truth: " + Number(p.error_deg, 3) + " deg";
  return t;
}

void ResultsPage::RequestRelight() {
  relight_pending_ = true;  // the newest light goes next
  RunRelight();
}

// A light change is relit first at the view's resolution (every step-th
// pixel when zoomed out: a preview that keeps up with the drag), then, once
// the light rests, at full resolution.
void ResultsPage::RunRelight() {
  if (!result_ || relighting_) return;
  int step = 1;
  if (relight_pending_) {
    step = std::max(1, static_cast<int>(std::ceil(1.0 / view_->zoom())));
    relight_pending_ = false;
    relight_full_ = step > 1;
  } else if (relight_full_) {
    relight_full_ = false;
  } else {
    return;
  }
  relighting_ = true;
  RelightOptions options;
  options.light = hemisphere_->light();
  options.lobe = RelightOptions::Lobe::kPhong;  // thesis eq. 5.8
  auto result = result_;
  RunInBackground<Plane<uint8_t>>(
      this,
      [result, options, step] {
        return Relight(NormalsInSample(Subsample(result->normals, step),
                                       SampleFromCameraOf(*result)),
                       options);
      },
      [this, result, step](Plane<uint8_t> image) {
        relighting_ = false;
        if (result == result_) {
          if (step == 1) {
            relit_ = std::move(image);
            if (layer() == kRelit) ShowCurrentLayer();
            if (!relight_pending_) emit Relit();
          } else if (layer() == kRelit) {
            view_->SetImage(ToQImage(image),
                            QSize(result->width(), result->height_px()));
          }
        }
        RunRelight();
      },
      [this](QString error) {
        relighting_ = false;
        ShowError(this, error);
      });
}

bool ResultsPage::ExportLayer(const QString& path) {
  const QImage image = view_->image();
  try {
    Require(!image.isNull(), path.toStdString(), "no layer is shown");
    WriteAtomically(path.toStdString(), [&](const std::filesystem::path& t) {
      Require(image.save(QString::fromStdString(t.string()), "PNG"),
              path.toStdString(), "cannot be written");
    });
  } catch (const std::exception& e) {
    ShowError(this, e.what());
    return false;
  }
  return true;
}

void ResultsPage::ShowSurface(bool on) { centre_->setCurrentIndex(on ? 1 : 0); }

SurfaceView* ResultsPage::surface_view() {
  if (!surface_) {
    surface_ = new SurfaceView;
    surface_layout_->insertWidget(0, surface_, 1);
    connect(exaggeration_, &QDoubleSpinBox::valueChanged, surface_,
            &SurfaceView::SetHeightScale);
    surface_->SetHeightScale(exaggeration_->value());
    surface_->SetMesh(view_mesh_);
  }
  return surface_;
}

void ResultsPage::ExportSurface(const QString& path) {
  if (!result_) return;
  auto result = result_;
  RunInBackground<bool>(
      this,
      [result, path] {
        const std::filesystem::path out = path.toStdString();
        const std::string ext = out.extension().string();
        Require(ext == ".exr" || ext == ".ply" || ext == ".obj", out.string(),
                "is not .exr, .ply or .obj");
        Require(result->setup.has_value(), out.string(),
                "needs the capture's setup to integrate (none found)");
        // The folder's height when it has one, else the normals integrated
        // (only then: integrating 13.5 MP takes seconds).
        Plane<float> integrated;
        if (result->height.empty())
          integrated = ReconstructSurface(result->normals, *result->setup,
                                          IntegrateOptions(), RelightOptions())
                           .height;
        const Plane<float>& height =
            result->height.empty() ? integrated : result->height;
        if (ext == ".exr") {
          WriteHeightExr(out, height);
        } else {
          // The mesh WriteSurfaceResult makes of the same height.
          const Mesh mesh =
              MeshFromHeight(height, BasePlaneMmPerPixel(*result->setup),
                             NormalsInSampleFrame(*result));
          if (ext == ".ply")
            WriteMeshPly(out, mesh);
          else
            WriteMeshObj(out, mesh);
        }
        return true;
      },
      [this, path](bool) { emit Exported(path); },
      [this](QString error) { ShowError(this, error); });
}

void ResultsPage::Integrate() {
  if (!result_) return;
  auto result = result_;
  RunInBackground<bool>(
      this,
      [result] {
        Require(result->setup.has_value(), result->dir.string(),
                "needs the capture's setup to integrate (none found)");
        const SurfaceResult s =
            ReconstructSurface(result->normals, *result->setup,
                               IntegrateOptions(), RelightOptions());
        WriteSurfaceResult(result->dir, s, true);
        return true;
      },
      [this, result](bool) {
        // The height is a layer: shown once the layers are read.
        auto* once = new QObject(this);
        connect(this, &ResultsPage::LayersLoaded, once, [this, once] {
          once->deleteLater();
          ShowLayer("height");
          emit Integrated();
        });
        if (!Open(QString::fromStdString(result->dir.string())))
          once->deleteLater();
      },
      [this](QString error) { ShowError(this, error); });
}

void ResultsPage::SetPredictionModel(const QString& path) {
  prediction_model_ = path;
}

void ResultsPage::PredictPhoto(int pattern) {
  if (!result_) return;
  auto result = result_;
  const std::filesystem::path model_path = prediction_model_.toStdString();
  struct Prediction {
    Plane<uint16_t> predicted, photo;
  };
  RunInBackground<Prediction>(
      this,
      [result, pattern, model_path] {
        Require(result->setup.has_value(), result->dir.string(),
                "has no setup to render with");
        Prediction p;
        Model model;
        if (model_path.empty()) {
          // The capture's model, and its photo to set beside.
          Require(!result->capture_dir.empty(), result->dir.string(),
                  "has no capture to predict photos of; choose a model");
          CapturePhoto c = ReadCapturePhoto(result->capture_dir, pattern);
          model = std::move(c.model);
          p.photo = std::move(c.photo);
        } else {
          model = ReadModel(model_path);
        }
        p.predicted = RenderFromNormals(*result->setup, result->normals, model,
                                        pattern, RenderOptions());
        return p;
      },
      [this, result](Prediction p) {
        if (result != result_) return;
        predicted_ = std::move(p.predicted);
        predicted_image_ = ToQImage(ToGray8(predicted_));
        photo_image_ = p.photo.empty() ? QImage() : ToQImage(ToGray8(p.photo));
        ShowLayer(kPredicted);
        emit Predicted();
      },
      [this](QString error) { ShowError(this, error); });
}

}  // namespace mesoscan::gui
