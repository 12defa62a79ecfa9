// mesoscan-gui's speed on a 4500 x 3000 result (offscreen Qt): opening and
// showing it against reading its files alone, a zoom-and-pan frame, a
// relight preview at window size against the full-resolution relight, and
// the live preview's work per camera frame.
#include <benchmark/benchmark.h>

#include <QApplication>
#include <QEventLoop>
#include <QThreadPool>
#include <cmath>
#include <filesystem>

#include "bench/bench_common.h"
#include "mesoscan/evaluation/result_folder.h"
#include "mesoscan/gui/capture_page.h"
#include "mesoscan/gui/results_page.h"
#include "mesoscan/recovery/capture_recovery.h"
#include "mesoscan/surface/mesh.h"
#include "mesoscan/surface/relight.h"

namespace mesoscan::bench {
namespace {
namespace fs = std::filesystem;

constexpr int kWindowWidth = 1280, kWindowHeight = 800;

// A phase recovery's files at 4500 x 3000: a bumpy normal map with a screen
// point, confidence and gloss at every pixel; made once.
const fs::path& ResultDir() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / "mesoscan_bench_gui";
    if (fs::exists(d / "normals.npy")) return d;
    Recovery r;
    r.setup = ThesisCameraSetup();
    r.method = RecoveryMethod::kPhase;
    r.normals = NormalMap(kWidth, kHeight);
    r.confidence = Plane<float>(kWidth, kHeight);
    r.gloss = Plane<float>(kWidth, kHeight);
    r.screen_points = ScreenPointMap(kWidth, kHeight);
    const Eigen::Matrix3f camera_from_sample =
        r.setup.SampleFromCamera().cast<float>().transpose();
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) {
        const float a = 0.2f * std::sin(x * 0.01f),
                    b = 0.2f * std::cos(y * 0.013f);
        r.normals(x, y) =
            camera_from_sample * Eigen::Vector3f(a, b, 1).normalized();
        r.confidence(x, y) = 0.8f;
        r.gloss(x, y) = 500;
        r.screen_points.point(x, y) = Eigen::Vector3f(x * 0.1f, y * 0.1f, 0);
        r.screen_points.screen(x, y) = 1;
      }
    WriteRecovery(d, r);
    return d;
  }();
  return dir;
}

// The floor: ReadResultFolder alone (the files into planes).
void BM_ReadLargeResultFiles(benchmark::State& state) {
  for (auto _ : state) {
    const ResultFolder f = ReadResultFolder(ResultDir());
    benchmark::DoNotOptimize(f.normals.data());
  }
}

// Open in the Results page (its workers read the files) until the normals
// are painted into a window-sized image; with_layers: until every layer is
// read too.
void BM_OpenAndShowLargeResult(benchmark::State& state) {
  const bool with_layers = state.range(0) != 0;
  gui::ResultsPage page;
  page.resize(kWindowWidth, kWindowHeight);
  page.show();
  QImage window(kWindowWidth, kWindowHeight, QImage::Format_RGB32);
  const QString dir = QString::fromStdString(ResultDir().string());
  for (auto _ : state) {
    QEventLoop loop;
    QObject::connect(&page, &gui::ResultsPage::Opened, &loop, [&] {
      page.view()->render(&window);
      if (!with_layers) loop.quit();
    });
    QObject::connect(&page, &gui::ResultsPage::LayersLoaded, &loop,
                     &QEventLoop::quit);
    page.Open(dir);
    loop.exec();
  }
  // Let the last relight finish before the page goes.
  QThreadPool::globalInstance()->waitForDone();
}

// One frame of zooming (about the cursor) and panning the 13.5 MP normals
// at window size; frames_per_s is what a drag sees.
void BM_ZoomAndPanFrame(benchmark::State& state) {
  gui::ResultsPage page;
  page.resize(kWindowWidth, kWindowHeight);
  page.show();
  QEventLoop loop;
  QObject::connect(&page, &gui::ResultsPage::LayersLoaded, &loop,
                   &QEventLoop::quit);
  page.Open(QString::fromStdString(ResultDir().string()));
  loop.exec();
  gui::ImageView* v = page.view();
  const double zoom = state.range(0) / 100.0;  // widget px per image px
  v->SetView(zoom, QPointF(0, 0));
  QImage window(v->width(), v->height(), QImage::Format_RGB32);
  long frame = 0;
  for (auto _ : state) {
    const QPointF at(v->width() / 2.0, v->height() / 2.0);
    v->ZoomAt(frame % 2 ? 1 / 1.05 : 1.05, at);
    v->PanBy(frame % 2 ? QPointF(-7, -3) : QPointF(7, 3));  // back and forth
    v->render(&window);
    ++frame;
  }
  QThreadPool::globalInstance()->waitForDone();
  state.counters["frames_per_s"] = benchmark::Counter(
      static_cast<double>(frame), benchmark::Counter::kIsRate);
}

// Relighting the normals at window size (every 4th pixel: 1125 x 750), as the
// page does while the light is dragged, and at full resolution.
void BM_Relight(benchmark::State& state) {
  const ResultFolder f = ReadResultFolder(ResultDir());
  const int step = static_cast<int>(state.range(0));
  RelightOptions o;
  long frames = 0;
  for (auto _ : state) {
    o.light.x() = -1 + 0.01 * (frames % 100);
    const Plane<uint8_t> relit = Relight(
        NormalsInSample(Subsample(f.normals, step), SampleFromCameraOf(f)), o);
    benchmark::DoNotOptimize(relit.data());
    ++frames;
  }
  state.counters["frames_per_s"] = benchmark::Counter(
      static_cast<double>(frames), benchmark::Counter::kIsRate);
}

// The live preview's work per photo (8-bit view, clipped pixels, histogram)
// for a 1920 x 1080 webcam frame and a 13.5 MP one.
void BM_LivePreviewFrame(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)),
            h = static_cast<int>(state.range(1));
  Plane<uint16_t> photo(w, h);
  for (std::size_t i = 0; i < photo.size(); ++i)
    photo.data()[i] = static_cast<uint16_t>((i * 2654435761u) >> 16);
  long frames = 0;
  for (auto _ : state) {
    const gui::PreviewPicture p = gui::MakePreviewPicture(photo);
    benchmark::DoNotOptimize(p.view.constBits());
    ++frames;
  }
  state.counters["frames_per_s"] = benchmark::Counter(
      static_cast<double>(frames), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_ReadLargeResultFiles)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_OpenAndShowLargeResult)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_ZoomAndPanFrame)
    ->Arg(28)
    ->Arg(100)
    ->Arg(400)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Relight)
    ->Arg(4)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_LivePreviewFrame)
    ->Args({1920, 1080})
    ->Args({4500, 3000})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace mesoscan::bench

int main(int argc, char** argv) {
  qputenv("QT_QPA_PLATFORM", "offscreen");
  // The offscreen platform has no OpenGL (the 3D view is not measured).
  qInstallMessageHandler(
      [](QtMsgType, const QMessageLogContext&, const QString&) {});
  QApplication app(argc, argv);
  QApplication::setQuitOnLastWindowClosed(false);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
