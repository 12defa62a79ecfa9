// Results: a result folder's layers with zoom and pan, a pixel inspector
// with the pixel's photo values plotted, relighting with a light dragged
// over the hemisphere (thesis 5.10), and a second result side by side.
#pragma once

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QSpinBox>
#include <QTabWidget>
#include <QVBoxLayout>
#include <QWidget>
#include <memory>
#include <optional>

#include "mesoscan/evaluation/result_folder.h"
#include "mesoscan/gui/surface_view.h"
#include "mesoscan/gui/widgets.h"

namespace mesoscan::gui {

class ResultsPage : public QWidget {
  Q_OBJECT
 public:
  explicit ResultsPage(QWidget* parent = nullptr);
  // Opens a result folder: false, a dialog and nothing changed for a folder
  // that is none; else its files are read by workers: Opened when the
  // normals show, LayersLoaded when every layer is there, or a dialog (and
  // the result shown before) should a file fail to read.
  bool Open(const QString& dir);
  // The right-hand view, read by a worker (SecondOpened); a result of
  // another size gets a dialog.
  bool OpenSecond(const QString& dir);
  bool has_result() const { return result_ != nullptr; }
  const ResultFolder& result() const { return *result_; }
  // Layer names as the layer box lists them ("relit" last).
  QStringList LayerNames() const;
  bool ShowLayer(const QString& name);
  QString layer() const;
  // What clicking pixel (x, y) does.
  void Inspect(int x, int y);
  const std::optional<PixelReport>& inspected() const { return inspected_; }
  QString InspectorText() const;
  PlotWidget* plot() { return plot_; }
  ImageView* view() { return view_; }
  ImageView* second_view() { return second_view_; }
  HemisphereWidget* hemisphere() { return hemisphere_; }
  SurfaceView* surface_view();  // made on first use
  void ShowSurface(bool on);    // the 3D tab instead of the image
  // The last relit image (sample-frame normals under the hemisphere's light).
  const Plane<uint8_t>& relit() const { return relit_; }
  // Writes the shown layer as a PNG (atomically); false (and a dialog) on
  // failure.
  bool ExportLayer(const QString& path);
  // Height as EXR, or the mesh as PLY / OBJ (integrating the normals when
  // the folder has no height); in a worker, Exported() when written.
  void ExportSurface(const QString& path);
  // Integrates the normals into the result folder (height.npy, .png, .exr,
  // relit.png, mesh.ply, mesh.obj), then reopens it; Integrated() after.
  void Integrate();
  // Thesis 5.10: the photo the renderer predicts from these normals under
  // the capture's pattern `pattern` (-1 black, -2 white) as the "predicted
  // photo" layer, the capture's own photo beside it; Predicted() after.
  void PredictPhoto(int pattern);
  // The model PredictPhoto renders ("": the capture's, with its photo).
  void SetPredictionModel(const QString& model_xml);
  const Plane<uint16_t>& predicted() const { return predicted_; }

 signals:
  void Opened(const QString& dir);  // result() is the new folder's
  void LayersLoaded();
  void SecondOpened();
  void Relit();             // relit() is the current light's
  void PhotoValuesShown();  // the plot shows the inspected pixel's photos
  void Exported(const QString& path);
  void Integrated();
  void Predicted();

 private:
  void ShowCurrentLayer();
  void Show(std::shared_ptr<const ResultFolder> result, bool fresh);
  void RequestRelight();
  void RunRelight();
  QImage LayerImage(const ResultFolder& r, const QString& name) const;

  std::shared_ptr<const ResultFolder> result_, second_;
  QComboBox* layers_;
  ImageView* view_;
  ImageView* second_view_;
  QLabel* inspector_;
  QLabel* title_;
  PlotWidget* plot_;
  HemisphereWidget* hemisphere_;
  std::optional<PixelReport> inspected_;
  Plane<uint8_t> relit_;
  Plane<uint16_t> predicted_;
  QImage predicted_image_, photo_image_;
  QSpinBox* pattern_;
  SurfaceView* surface_ = nullptr;
  QVBoxLayout* surface_layout_;
  QDoubleSpinBox* exaggeration_;
  Mesh view_mesh_;
  QTabWidget* centre_;
  bool relighting_ = false, relight_pending_ = false, relight_full_ = false;
  int photo_request_ = 0;
  int open_generation_ = 0;
  QString prediction_model_;
};

}  // namespace mesoscan::gui
