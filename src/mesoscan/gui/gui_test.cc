// The GUI under a private X server: every page on the demo's output, the
// inspector and relighting against the library, a scripted sim scan against
// the CLI, bad input, calibration on real photos, and a screenshot of each
// page.
#include <QApplication>
#include <QMessageBox>
#include <QProcess>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest/QtTest>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mesoscan/calibration/least_squares.h"
#include "mesoscan/calibration/synthetic_photos.h"
#include "mesoscan/gui/main_window.h"
#include "mesoscan/illumination/model_io.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/simulation/simulated_capture.h"
#include "mesoscan/surface/relight.h"

namespace mesoscan::gui {
namespace fs = std::filesystem;

namespace {

std::string FileBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Whether an error dialog is shown over `w`.
bool HasError(QWidget* w) {
  return !w->window()->findChildren<QMessageBox*>("error").isEmpty();
}

// The text of the error dialogs shown over `w`, which are then closed.
QStringList TakeErrors(QWidget* w) {
  QStringList texts;
  for (QMessageBox* box : w->window()->findChildren<QMessageBox*>("error")) {
    texts << box->text();
    box->close();
    delete box;
  }
  return texts;
}

// Opens `dir` in the window (or the page) and waits for its layers.
bool OpenAndWait(MainWindow* w, const QString& dir) {
  QSignalSpy loaded(w->results_page(), &ResultsPage::LayersLoaded);
  return w->OpenFolder(dir) && loaded.wait(30000);
}
bool OpenAndWait(ResultsPage* r, const QString& dir) {
  QSignalSpy loaded(r, &ResultsPage::LayersLoaded);
  return r->Open(dir) && loaded.wait(30000);
}

bool RunCli(const QStringList& args) {
  QProcess p;
  p.start(MESOSCAN_CLI, args);
  return p.waitForFinished(120000) && p.exitStatus() == QProcess::NormalExit &&
         p.exitCode() == 0;
}

}  // namespace

class GuiTest : public QObject {
  Q_OBJECT

 private:
  QTemporaryDir tmp_;
  QString demo_, recovered_;
  fs::path Tmp() const { return tmp_.path().toStdString(); }

 private slots:
  void initTestCase() {
    QVERIFY(tmp_.isValid());
    demo_ = tmp_.filePath("demo");
    QVERIFY(RunCli({"demo", "--out", demo_, "--size", "160x120"}));
    // A plain recovery of the demo's capture: no height yet.
    recovered_ = tmp_.filePath("recovered");
    QVERIFY(RunCli(
        {"recover", "--captures", demo_ + "/capture", "--out", recovered_}));
  }

  void IntegrateAndExportWriteTheLibrarysFiles() {
    MainWindow w;
    w.show();
    ResultsPage* r = w.results_page();
    QVERIFY(OpenAndWait(r, recovered_));
    QVERIFY(!r->LayerNames().contains("height"));
    QSignalSpy integrated(r, &ResultsPage::Integrated);
    r->Integrate();
    QVERIFY(integrated.wait(30000));
    QVERIFY(r->LayerNames().contains("height"));
    QCOMPARE(r->layer(), QString("height"));
    const fs::path dir = recovered_.toStdString();
    for (const char* f : {"height.npy", "height.exr", "mesh.ply", "mesh.obj"})
      QVERIFY2(fs::exists(dir / f), f);
    // Exports: the same mesh as integrate wrote.
    QSignalSpy exported(r, &ResultsPage::Exported);
    for (const char* f : {"out.ply", "out.obj", "out.exr"}) {
      r->ExportSurface(QString::fromStdString((Tmp() / f).string()));
      QVERIFY(exported.wait(30000));
    }
    QVERIFY(FileBytes(Tmp() / "out.ply") == FileBytes(dir / "mesh.ply"));
    QVERIFY(FileBytes(Tmp() / "out.obj") == FileBytes(dir / "mesh.obj"));
    QVERIFY(FileBytes(Tmp() / "out.exr") == FileBytes(dir / "height.exr"));
    QVERIFY(
        r->ExportLayer(QString::fromStdString((Tmp() / "layer.png").string())));
    QCOMPARE(
        QImage(QString::fromStdString((Tmp() / "layer.png").string())).size(),
        QSize(160, 120));
    // A kind it cannot write: a dialog, no file.
    r->ExportSurface(QString::fromStdString((Tmp() / "out.stl").string()));
    QTRY_VERIFY_WITH_TIMEOUT(HasError(&w), 10000);
    QVERIFY(TakeErrors(&w)[0].contains("out.stl"));
    QVERIFY(!fs::exists(Tmp() / "out.stl"));
  }

  void HeightOrbitsAsAShadedSurface() {
    MainWindow w;
    w.resize(1200, 800);
    w.show();
    ResultsPage* r = w.results_page();
    QVERIFY(OpenAndWait(&w, demo_));
    SurfaceView* s = r->surface_view();
    // The demo's height at 160 x 120 keeps every pixel.
    const ResultFolder f = ReadResultFolder(demo_.toStdString());
    QCOMPARE(s->triangles(), int(ViewMesh(f, 1).triangles.size()));
    QVERIFY(s->triangles() > 1000);
    r->ShowSurface(true);
    QTest::qWait(200);
    const QImage first = s->grabFramebuffer();
    // The surface covers part of the view in shades of grey.
    QSet<int> greys;
    for (int y = 0; y < first.height(); y += 3)
      for (int x = 0; x < first.width(); x += 3)
        greys.insert(qGray(first.pixel(x, y)));
    QVERIFY2(greys.size() > 20, qPrintable(QString::number(greys.size())));
    // A drag turns it: another picture.
    const double yaw = s->yaw();
    QTest::mousePress(s, Qt::LeftButton, {}, QPoint(100, 100));
    QTest::mouseMove(s, QPoint(200, 120));
    QTest::mouseRelease(s, Qt::LeftButton, {}, QPoint(200, 120));
    QVERIFY(s->yaw() > yaw + 10);
    QVERIFY(s->grabFramebuffer() != first);
  }

  void PredictedPhotoIsTheLibrarysRendering() {
    MainWindow w;
    w.show();
    ResultsPage* r = w.results_page();
    QVERIFY(OpenAndWait(r, demo_));
    QSignalSpy predicted(r, &ResultsPage::Predicted);
    r->PredictPhoto(7);
    QVERIFY(predicted.wait(30000));
    QCOMPARE(r->layer(), QString("predicted photo"));
    QVERIFY(!r->second_view()->isHidden());  // the photo beside it
    QCOMPARE(r->second_view()->image().size(), QSize(160, 120));
    const ResultFolder f = ReadResultFolder(demo_.toStdString());
    const Plane<uint16_t> want = RenderFromNormals(
        *f.setup, f.normals, ReadModel(f.capture_dir / "model.xml"), 7,
        RenderOptions());
    QVERIFY(std::equal(want.data(), want.data() + want.size(),
                       r->predicted().data()));
    // Another model's pattern: rendered alone (no photo of it).
    const QString other = tmp_.filePath("phase-model.xml");
    WriteModel(other.toStdString(), CreatePhaseShiftModel({4096, 256, 32}, 4));
    r->SetPredictionModel(other);
    r->PredictPhoto(3);
    QVERIFY(predicted.wait(30000));
    QVERIFY(r->second_view()->isHidden());
    const Plane<uint16_t> phase =
        RenderFromNormals(*f.setup, f.normals, ReadModel(other.toStdString()),
                          3, RenderOptions());
    QVERIFY(std::equal(phase.data(), phase.data() + phase.size(),
                       r->predicted().data()));
    r->SetPredictionModel("");
    // A pattern the model lacks: a dialog.
    r->PredictPhoto(1000);
    QTRY_VERIFY_WITH_TIMEOUT(HasError(&w), 10000);
    QVERIFY(TakeErrors(&w)[0].contains("1000"));
  }

  void EveryPageOpensOnTheDemoFolder() {
    MainWindow w;
    w.show();
    QVERIFY(OpenAndWait(&w, demo_));
    ResultsPage* r = w.results_page();
    QCOMPARE(w.tabs()->currentWidget(), r);
    QVERIFY(r->has_result());
    // The demo integrates a height and has truth: every layer is there.
    for (const char* name :
         {"normals", "mask", "confidence", "height", "error against truth",
          "expected error", "relit", "screen position"})
      QVERIFY2(r->LayerNames().contains(name), name);
    for (const QString& name : r->LayerNames()) {
      QVERIFY(r->ShowLayer(name));
      QCOMPARE(r->view()->image().size(), QSize(160, 120));
    }
    // The capture folder's setup opens in Setup.
    QVERIFY(w.OpenFolder(demo_ + "/capture"));
    QCOMPARE(w.tabs()->currentWidget(), w.setup_page());
    QCOMPARE(int(w.setup_page()->Field("camera width")->value()), 160);
    for (int i = 0; i < w.tabs()->count(); ++i) {
      w.tabs()->setCurrentIndex(i);
      QApplication::processEvents();
      QVERIFY(w.tabs()->currentWidget()->isVisible());
    }
    QVERIFY(TakeErrors(&w).isEmpty());
  }

  void InspectorShowsNormalsNpyAtAClickedPixel() {
    MainWindow w;
    w.show();
    QVERIFY(OpenAndWait(&w, demo_));
    ResultsPage* r = w.results_page();
    const NormalMap n = ReadNormalsNpy(fs::path(demo_.toStdString()) /
                                       "result" / "normals.npy");
    // The first pixel with a normal from the centre row, clicked on screen.
    int x = 80, y = 60;
    while (!HasNormal(n(x, y)) && x < 159) ++x;
    QVERIFY(HasNormal(n(x, y)));
    ImageView* v = r->view();
    const QPoint at = v->WidgetPointOf(QPointF(x + 0.5, y + 0.5)).toPoint();
    QCOMPARE(v->PixelAt(at), QPoint(x, y));
    QSignalSpy photos(r, &ResultsPage::PhotoValuesShown);
    QTest::mouseClick(v, Qt::LeftButton, {}, at);
    QVERIFY(r->inspected().has_value());
    QCOMPARE(r->inspected()->x, x);
    QCOMPARE(r->inspected()->y, y);
    QCOMPARE(r->inspected()->normal_in_camera, n(x, y));
    QVERIFY(r->InspectorText().contains(QString::number(n(x, y).x(), 'f', 4)));
    // Its photo values: black, white and the 30 patterns of the demo.
    QVERIFY(photos.wait(10000));
    QCOMPARE(r->plot()->values().size(), 32);
  }

  void ZoomAndPanKeepThePixelUnderTheCursor() {
    MainWindow w;
    w.show();
    QVERIFY(OpenAndWait(&w, demo_));
    ImageView* v = w.results_page()->view();
    const QPointF at(100, 80);
    const QPoint before = v->PixelAt(at);
    v->ZoomAt(4, at);
    QCOMPARE(v->PixelAt(at), before);
    const double zoom = v->zoom();
    v->PanBy(QPointF(zoom * 10, 0));
    QCOMPARE(v->PixelAt(at), before - QPoint(10, 0));
  }

  void RelightMatchesTheLibrary() {
    MainWindow w;
    w.show();
    QVERIFY(OpenAndWait(&w, demo_));
    ResultsPage* r = w.results_page();
    QSignalSpy relit(r, &ResultsPage::Relit);
    HemisphereWidget* h = r->hemisphere();
    // A drag to the hemisphere's right-hand side: light from +x.
    QTest::mousePress(h, Qt::LeftButton, {},
                      QPoint(h->width() / 2, h->height() / 2));
    QTest::mouseMove(h, QPoint(h->width() - 20, h->height() / 2));
    QVERIFY(h->light().x() > 0.5);
    QTest::mouseRelease(h, Qt::LeftButton, {},
                        QPoint(h->width() - 20, h->height() / 2));
    QTRY_VERIFY_WITH_TIMEOUT(relit.count() > 0 && !r->relit().empty(), 10000);
    // Settle on the last light.
    QTest::qWait(200);
    // The library's relight of the folder's normals as ReadResultFolder
    // reads them, independently of the page.
    const ResultFolder f = ReadResultFolder(demo_.toStdString());
    RelightOptions o;
    o.light = h->light();
    o.lobe = RelightOptions::Lobe::kPhong;
    const Plane<uint8_t> want = Relight(NormalsInSampleFrame(f), o);
    int worst = 0;
    for (std::size_t i = 0; i < want.size(); ++i)
      worst = std::max(
          worst, std::abs(int(want.data()[i]) - int(r->relit().data()[i])));
    QVERIFY2(worst <= 1, qPrintable(QString("worst %1").arg(worst)));
    QVERIFY(r->ShowLayer("relit"));
    const QImage shown = r->view()->image();
    QCOMPARE(qGray(shown.pixel(80, 60)), int(r->relit()(80, 60)));
  }

  void ScriptedScanGivesTheCliNormals() {
    MainWindow w;
    w.show();
    SetupPage* setup = w.setup_page();
    setup->TapeField("camera width")->setValue(96);
    setup->TapeField("camera height")->setValue(72);
    QVERIFY(setup->MakeFromTapeMeasure("two-screen"));
    QCOMPARE(int(setup->setup().camera.width), 96);
    CapturePage* c = w.capture_page();
    const QString scan = tmp_.filePath("scan");
    c->SetScanFolder(scan);
    c->camera()->setCurrentText("sim");
    c->sample()->setCurrentText("coin");
    c->material()->setCurrentText("mirror");
    QSignalSpy stopped(c, &CapturePage::CaptureStopped);
    QSignalSpy finished(c, &CapturePage::CaptureFinished);
    // Paused at once: it stops before its next photo, then resumes.
    c->Start();
    c->Pause();
    QVERIFY(stopped.wait(30000) || finished.count() > 0);
    if (finished.count() == 0) {
      QCOMPARE(c->state(), CapturePage::State::kPaused);
      c->Start();
      QVERIFY(finished.wait(60000));
    }
    QCOMPARE(c->state(), CapturePage::State::kDone);
    const std::optional<Model> model = c->CurrentModel();
    QVERIFY(model.has_value());
    // The model as a file: the same model read back, and the page's now.
    const QString model_path = tmp_.filePath("saved-model.xml");
    QVERIFY(c->SaveModel(model_path));
    const Model saved = ReadModel(model_path.toStdString());
    QCOMPARE(saved.num_patterns(), model->num_patterns());
    QCOMPARE(int(saved.type), int(model->type));
    QCOMPARE(c->CurrentModel()->name, saved.name);
    QCOMPARE(c->progress()->value(), model->num_patterns() + 2);
    QVERIFY(c->thumbnails() > 0);
    QSignalSpy written(c, &CapturePage::RecoveryWritten);
    c->Recover();
    QVERIFY(written.wait(60000));
    QCOMPARE(w.tabs()->currentWidget(), w.results_page());
    QTRY_VERIFY_WITH_TIMEOUT(w.results_page()->has_result(), 30000);
    // The CLI on the same capture writes the same normals.npy, byte for byte.
    const fs::path s = scan.toStdString();
    QVERIFY(RunCli({"recover", "--captures",
                    QString::fromStdString((s / "capture").string()), "--out",
                    QString::fromStdString((s / "cli").string())}));
    const std::string gui = FileBytes(s / "result" / "normals.npy");
    QVERIFY(gui.size() > 96 * 72 * 12);
    QVERIFY(gui == FileBytes(s / "cli" / "normals.npy"));
  }

  void LivePreviewShowsPhotosWithTheirHistogram() {
    MainWindow w;
    w.show();
    SetupPage* setup = w.setup_page();
    setup->TapeField("camera width")->setValue(96);
    setup->TapeField("camera height")->setValue(72);
    QVERIFY(setup->MakeFromTapeMeasure("two-screen"));
    CapturePage* c = w.capture_page();
    c->camera()->setCurrentText("sim");
    QSignalSpy frames(c, &CapturePage::PreviewFrame);
    c->SetPreview(true);
    QTRY_VERIFY_WITH_TIMEOUT(frames.count() >= 3, 30000);
    QCOMPARE(c->preview_view()->image().size(), QSize(96, 72));
    long total = 0;
    for (long n : c->histogram()->counts()) total += n;
    QCOMPARE(total, 96L * 72L);
    // The sim exposes the white screens' highlights at 90 %: none clipped,
    // none red.
    QCOMPARE(c->histogram()->counts().back(), 0L);
    const QImage view = c->preview_view()->image();
    for (int y = 0; y < view.height(); ++y)
      for (int x = 0; x < view.width(); ++x) {
        const QRgb p = view.pixel(x, y);
        QVERIFY(qRed(p) == qGreen(p) && qGreen(p) == qBlue(p));
      }
    c->SetPreview(false);
    QTest::qWait(300);
    const int after = c->preview_frames();
    QTest::qWait(300);
    QCOMPARE(c->preview_frames(), after);  // stopped
    QVERIFY(TakeErrors(&w).isEmpty());
  }

  void BadFoldersFilesAndValuesGiveADialogAndChangeNothing() {
    MainWindow w;
    w.show();
    QVERIFY(OpenAndWait(&w, demo_));
    ResultsPage* r = w.results_page();
    const std::string shown = r->result().dir.string();
    // Not a result nor a capture.
    QVERIFY(!w.OpenFolder(tmp_.filePath("nothing-here")));
    QStringList e = TakeErrors(&w);
    QCOMPARE(e.size(), 1);
    QVERIFY(e[0].contains("nothing-here"));
    // A result whose mask has another size: named, and the open one stays.
    const fs::path bad = Tmp() / "bad-result";
    fs::create_directories(bad);
    fs::copy_file(fs::path(demo_.toStdString()) / "result" / "normals.npy",
                  bad / "normals.npy");
    { std::ofstream(bad / "mask.png") << "not a png"; }
    // (Its normals read and show; the mask, read after them, fails.)
    QVERIFY(!r->Open(QString::fromStdString((Tmp() / "no-such").string())));
    QCOMPARE(TakeErrors(&w).size(), 1);
    QVERIFY(r->Open(QString::fromStdString(bad.string())));
    QTRY_VERIFY_WITH_TIMEOUT(HasError(&w), 10000);
    e = TakeErrors(&w);
    QCOMPARE(e.size(), 1);
    QVERIFY2(e[0].contains("mask.png"), qPrintable(e[0]));
    QCOMPARE(r->result().dir.string(), shown);
    QVERIFY(r->LayerNames().contains("mask"));
    // A broken setup.json: named, the setup unchanged.
    const int width = w.setup_page()->setup().camera.width;
    { std::ofstream(bad / "setup.json") << "{ \"camera\": 3 }"; }
    QVERIFY(!w.setup_page()->Load(
        QString::fromStdString((bad / "setup.json").string())));
    e = TakeErrors(&w);
    QCOMPARE(e.size(), 1);
    QVERIFY(e[0].contains("setup.json"));
    QCOMPARE(w.setup_page()->setup().camera.width, width);
    // A value the setup refuses: the drawing says why, and Save writes
    // nothing.
    QSignalSpy redrawn(w.setup_page(), &SetupPage::Redrawn);
    w.setup_page()->Field("sample normal z")->setValue(1);  // faces away
    w.setup_page()->Field("sample normal x")->setValue(0);
    w.setup_page()->Field("sample normal y")->setValue(0);
    QVERIFY(redrawn.wait(5000));
    QVERIFY(!w.setup_page()->drawing_message().isEmpty());
    const QString out =
        QString::fromStdString((Tmp() / "refused.json").string());
    QVERIFY(!w.setup_page()->Save(out));
    QVERIFY(!fs::exists(out.toStdString()));
    QCOMPARE(TakeErrors(&w).size(), 1);
    // A capture with a model file that does not exist.
    CapturePage* c = w.capture_page();
    c->findChild<QLineEdit*>()->setText("/no/such/model.xml");
    QVERIFY(!c->CurrentModel());
    e = TakeErrors(&w);
    QCOMPARE(e.size(), 1);
    QVERIFY(e[0].contains("model.xml"));
  }

  void CalibratesTheRealCircleGridPhotos() {
    const fs::path data =
        fs::path(MESOSCAN_SHARED_DATA) / "circle-grid-640x512";
    if (!fs::exists(data))
      QSKIP("../shared/data/circle-grid-640x512 is absent");
    MainWindow w;
    w.show();
    CalibratePage* p = w.calibrate_page();
    QStringList photos;
    for (int i = 1; i <= 12; ++i)
      photos << QString::fromStdString(
          (data / QString("left%1.jpg").arg(i, 2, 10, QChar('0')).toStdString())
              .string());
    p->SetPhotos(photos);
    QSignalSpy done(p, &CalibratePage::Calibrated);
    p->Calibrate();
    QVERIFY(done.wait(60000));
    const CameraCalibration first = *p->calibration();
    QCOMPARE(first.camera.width, 640);
    QVERIFY(first.rms_px < 0.5);
    QVERIFY(!p->table()->item(0, 4)->text().isEmpty());
    // Leave out the photo with the worst RMS and recompute: fewer photos.
    int worst = 0;
    for (std::size_t i = 1; i < first.images.size(); ++i)
      if (first.images[i].rms_px > first.images[worst].rms_px) worst = int(i);
    p->SetUsed(worst, false);
    p->Calibrate();
    QVERIFY(done.wait(60000));
    QCOMPARE(p->calibration()->images.size(), first.images.size() - 1);
    QVERIFY(p->table()->item(worst, 4)->text().isEmpty());
    // The detected target over a photo.
    QSignalSpy shown(p, &CalibratePage::PhotoShown);
    p->ShowPhoto(0);
    QVERIFY(shown.wait(10000));
    QCOMPARE(p->photo_view()->image().size(), QSize(640, 512));
  }

  void ScreenAndSamplePlaneFromRenderedPhotos() {
    // The calibration library's synthetic rig: a screen seen in a mirror
    // with a board on it, three tilts, rendered with detection noise.
    const MirrorRig rig = MakeMirrorRig(3, true);
    QStringList photos;
    for (std::size_t i = 0; i < rig.scenes.size(); ++i) {
      PhotoRenderOptions o;
      o.noise_sigma = 2;
      o.seed = 10 + i;
      const fs::path p = Tmp() / ("mirror" + std::to_string(i) + ".png");
      WriteGray8(p, RenderMirrorPhoto(rig.camera, rig.scenes[i], o));
      photos << QString::fromStdString(p.string());
    }
    MainWindow w;
    w.show();
    Setup setup;
    setup.camera = rig.camera;
    setup.screens = {rig.screen};
    setup.screens[0].camera_from_screen.translation() +=
        Eigen::Vector3d(30, 0, 0);
    setup.sample.point = Eigen::Vector3d(0, 0, 300);
    w.setup_page()->SetSetup(setup);
    CalibratePage* p = w.calibrate_page();
    QSignalSpy screen(p, &CalibratePage::ScreenCalibrated);
    p->CalibrateScreen("mirror", photos);
    QVERIFY(screen.wait(60000));
    // The library's bound for three rendered poses with a board.
    QVERIFY(RotationDifferenceDeg(*p->screen_pose(),
                                  rig.screen.camera_from_screen) < 0.15);
    QVERIFY(TranslationDifference(*p->screen_pose(),
                                  rig.screen.camera_from_screen) < 1.2);
    QVERIFY(p->screen_summary().contains("spread between poses"));
    // Taken into the setup: the guessed 30 mm are gone.
    emit p->ScreenPoseReady(0, *p->screen_pose());
    QVERIFY(TranslationDifference(
                w.setup_page()->setup().screens[0].camera_from_screen,
                rig.screen.camera_from_screen) < 1.2);
    // The sample plane from a photo of the target 2 mm thick, 280 mm away.
    Eigen::Isometry3d camera_from_target = Eigen::Isometry3d::Identity();
    camera_from_target.linear() =
        Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
    camera_from_target.translation() = Eigen::Vector3d(-60, -80, 280);
    const fs::path target_photo = Tmp() / "target.png";
    WriteGray8(target_photo, RenderTarget(rig.camera, camera_from_target,
                                          p->Target(), PhotoRenderOptions()));
    const SamplePlane want = SamplePlaneFromTargetPose(camera_from_target, 2.0);
    QSignalSpy sample(p, &CalibratePage::SampleCalibrated);
    p->CalibrateSample(QString::fromStdString(target_photo.string()), 2.0);
    QVERIFY(sample.wait(30000));
    const SamplePlane got = w.setup_page()->setup().sample;
    QVERIFY(std::acos(std::min(1.0, got.normal.dot(want.normal))) * 180 / M_PI <
            0.3);
    QVERIFY(std::abs((got.point - want.point).dot(want.normal)) < 0.5);
    // A folder that is not one: a dialog.
    p->CalibrateScreen("ball", {QString::fromStdString(target_photo.string())},
                       25);
    QTRY_VERIFY_WITH_TIMEOUT(HasError(&w), 10000);
    QVERIFY(TakeErrors(&w)[0].contains("not a folder"));
  }

  void MonitorsAreListedAndIdentified() {
    MainWindow w;
    w.show();
    SetupPage* s = w.setup_page();
    // The private X server's one 1600 x 1000 monitor, as SDL sees it.
    QCOMPARE(s->monitor_list()->count(), 1);
    QVERIFY2(s->monitor_list()->item(0)->text().contains("1600 x 1000"),
             qPrintable(s->monitor_list()->item(0)->text()));
    // Two 1920 x 1080 screens cannot show on it: the capture's own message.
    s->Identify();
    QTRY_VERIFY_WITH_TIMEOUT(HasError(&w), 10000);
    const QString e = TakeErrors(&w)[0];
    QVERIFY2(e.contains("1920"), qPrintable(e));
    // A laptop panel of the monitor's size: its index shows, no error.
    s->TapeField("screen width")->setValue(1600);
    s->TapeField("screen height")->setValue(1000);
    QVERIFY(s->MakeFromTapeMeasure("camera-above-screen"));
    QCOMPARE(s->Monitors(), std::vector<int>{0});
    QSignalSpy identified(s, &SetupPage::Identified);
    s->Identify();
    QVERIFY(identified.wait(10000));
    QVERIFY(!HasError(&w));
  }

  void ImportsAnOpenCvCalibrationIntoTheSetup() {
    // OpenCV's calibration sample's file, as its FileStorage writes YAML.
    const fs::path yml = Tmp() / "camera.yml";
    {
      std::ofstream out(yml);
      out << "%YAML:1.0\n---\nimage_width: 160\nimage_height: 120\n"
             "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: "
             "d\n"
             "   data: [ 400., 0., 79.5, 0., 401., 59.5, 0., 0., 1. ]\n"
             "distortion_coefficients: !!opencv-matrix\n   rows: 5\n   cols: "
             "1\n"
             "   dt: d\n   data: [ -0.1, 0.02, 0., 0., 0. ]\n";
    }
    MainWindow w;
    w.show();
    CalibratePage* p = w.calibrate_page();
    QSignalSpy ready(p, &CalibratePage::CameraReady);
    QVERIFY(p->ImportOpenCv(QString::fromStdString(yml.string())));
    QCOMPARE(p->calibration()->camera.K(1, 1), 401.0);
    emit p->CameraReady(p->calibration()->camera);
    QCOMPARE(w.setup_page()->setup().camera.width, 160);
    QCOMPARE(w.setup_page()->Field("camera fx")->value(), 400.0);
    QCOMPARE(w.setup_page()->setup().camera.distortion[0], -0.1);
    QCOMPARE(w.setup_page()->Field("camera k2")->value(), 0.02);
    // A file that is not one: a dialog naming it.
    { std::ofstream(Tmp() / "bad.yml") << "%YAML:1.0\n---\nimage_width: 3\n"; }
    QVERIFY(
        !p->ImportOpenCv(QString::fromStdString((Tmp() / "bad.yml").string())));
    const QStringList e = TakeErrors(&w);
    QCOMPARE(e.size(), 1);
    QVERIFY(e[0].contains("bad.yml"));
  }

  void TwoResultsSideBySide() {
    MainWindow w;
    w.resize(1200, 800);
    w.show();
    ResultsPage* r = w.results_page();
    QVERIFY(OpenAndWait(r, demo_));
    QSignalSpy second(r, &ResultsPage::SecondOpened);
    QVERIFY(r->OpenSecond(recovered_));
    QVERIFY(second.wait(30000));
    QVERIFY(!r->second_view()->isHidden());
    QCOMPARE(r->second_view()->image().size(), QSize(160, 120));
    // Zoom and pan move both; a click marks the same pixel in both.
    r->view()->ZoomAt(2, QPointF(50, 50));
    QCOMPARE(r->second_view()->zoom(), r->view()->zoom());
    QCOMPARE(r->second_view()->offset(), r->view()->offset());
    // A result of another size: a dialog, the second one kept.
    const fs::path small = Tmp() / "small-result";
    fs::create_directories(small);
    const NormalMap tiny(8, 6, Eigen::Vector3f(0, 0, -1));
    WriteNormalsNpy(small / "normals.npy", tiny);
    QVERIFY(r->OpenSecond(QString::fromStdString(small.string())));
    QTRY_VERIFY_WITH_TIMEOUT(HasError(&w), 10000);
    const QStringList e = TakeErrors(&w);
    QCOMPARE(e.size(), 1);
    QVERIFY2(e[0].contains("8 x 6"), qPrintable(e[0]));
    QCOMPARE(r->second_view()->image().size(), QSize(160, 120));
  }

  void SetupDrawingFollowsTheForm() {
    MainWindow w;
    w.show();
    SetupPage* s = w.setup_page();
    QSignalSpy redrawn(s, &SetupPage::Redrawn);
    QVERIFY(redrawn.wait(5000));
    const QImage before = s->drawing()->image();
    QVERIFY(!before.isNull());
    s->Field("sample z")->setValue(s->Field("sample z")->value() + 60);
    QVERIFY(redrawn.wait(5000));
    QCOMPARE(s->setup().sample.point.z(), s->Field("sample z")->value());
    QVERIFY(s->drawing()->image() != before);
    // Saved and read back: the same numbers.
    const fs::path out = Tmp() / "saved-setup.json";
    QVERIFY(s->Save(QString::fromStdString(out.string())));
    const Setup back = ReadSetup(out);
    QCOMPARE(back.sample.point.z(), s->setup().sample.point.z());
    QCOMPARE(back.screens.size(), s->setup().screens.size());
  }

  void Screenshots() {
    // Into docs/images with MESOSCAN_UPDATE_SCREENSHOTS=1, else a temporary.
    const fs::path dir =
        qEnvironmentVariableIsSet("MESOSCAN_UPDATE_SCREENSHOTS")
            ? fs::path(MESOSCAN_SCREENSHOTS)
            : Tmp() / "screenshots";
    fs::create_directories(dir);
    MainWindow w;
    w.resize(1280, 800);
    w.show();
    QVERIFY(OpenAndWait(&w, demo_));
    ResultsPage* r = w.results_page();
    const NormalMap n = ReadNormalsNpy(fs::path(demo_.toStdString()) /
                                       "result" / "normals.npy");
    QSignalSpy photos(r, &ResultsPage::PhotoValuesShown);
    r->Inspect(80, 60);
    QVERIFY(photos.wait(10000));
    // Capture: a sim scan of the demo's rig, its thumbnails, the preview.
    CapturePage* c = w.capture_page();
    c->SetScanFolder(tmp_.filePath("screenshot-scan"));
    c->sample()->setCurrentText("coin");
    QSignalSpy finished(c, &CapturePage::CaptureFinished);
    c->Start();
    QVERIFY(finished.wait(60000));
    QSignalSpy preview(c, &CapturePage::PreviewFrame);
    c->SetPreview(true);
    QVERIFY(preview.wait(30000));
    c->SetPreview(false);
    // Calibrate: the real circle-grid photos, one with its target found.
    const fs::path data =
        fs::path(MESOSCAN_SHARED_DATA) / "circle-grid-640x512";
    if (fs::exists(data)) {
      CalibratePage* p = w.calibrate_page();
      QStringList shots;
      for (int i = 1; i <= 8; ++i)
        shots << QString::fromStdString(
            (data /
             QString("left%1.jpg").arg(i, 2, 10, QChar('0')).toStdString())
                .string());
      p->SetPhotos(shots);
      QSignalSpy done(p, &CalibratePage::Calibrated);
      p->Calibrate();
      QVERIFY(done.wait(60000));
      QSignalSpy shown(p, &CalibratePage::PhotoShown);
      p->ShowPhoto(2);
      QVERIFY(shown.wait(10000));
    }
    const char* names[] = {"gui_setup.png", "gui_calibrate.png",
                           "gui_capture.png", "gui_results.png",
                           "gui_surface.png"};
    for (int i = 0; i < 5; ++i) {
      w.tabs()->setCurrentIndex(std::min(i, 3));
      r->ShowSurface(i == 4);
      QTest::qWait(300);
      const QImage shot = w.grab().toImage();
      QVERIFY(shot.width() >= 1000);
      // Not blank: more than a handful of distinct greys.
      QSet<QRgb> colours;
      for (int y = 0; y < shot.height(); y += 7)
        for (int x = 0; x < shot.width(); x += 7)
          colours.insert(shot.pixel(x, y));
      QVERIFY(colours.size() > 20);
      QVERIFY(shot.save(QString::fromStdString((dir / names[i]).string())));
    }
  }
};

}  // namespace mesoscan::gui

QTEST_MAIN(mesoscan::gui::GuiTest)
#include "gui_test.moc"
