#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <random>

#include "mesoscan/acquisition/gphoto2_camera.h"
#include "mesoscan/acquisition/video_camera.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {
namespace fs = std::filesystem;

cv::Mat RandomGrey(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  cv::Mat m(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m.at<uint8_t>(y, x) = rng() & 255;
  return m;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The VideoCapture path on an image sequence: every frame arrives unchanged
// (8-bit values times 257), in order, and the end is a clear error.
TEST(VideoCameraTest, ImageSequenceFramesArriveExactlyAndInOrder) {
  const fs::path dir = FreshTempDir("video_sequence");
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 3; ++i) {
    frames.push_back(RandomGrey(40, 30, 10 + i));
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%04d.png", i);
    ASSERT_TRUE(cv::imwrite((dir / name).string(), frames.back()));
  }
  VideoCamera camera((dir / "frame_%04d.png").string(), VideoCameraOptions{});
  EXPECT_TRUE(camera.warnings().empty());
  for (int i = 0; i < 3; ++i) {
    const Plane<uint16_t> got = camera.Grab();
    ASSERT_EQ(got.width(), 40);
    ASSERT_EQ(got.height(), 30);
    long wrong = 0;
    for (int y = 0; y < 30; ++y)
      for (int x = 0; x < 40; ++x)
        wrong += got(x, y) != frames[i].at<uint8_t>(y, x) * 257;
    EXPECT_EQ(wrong, 0) << "frame " << i;
  }
  EXPECT_NE(ErrorOf([&] { camera.Grab(); }).find("no more frames"),
            std::string::npos);
}

// A video file (MJPEG through Debian OpenCV's FFmpeg backend; OpenCV's own
// MJPEG writer truncates flat frames): frames of 40, 128 and 230 come back
// within JPEG's error.
TEST(VideoCameraTest, VideoFileFramesArriveInOrder) {
  const fs::path path = FreshTempDir("video_file") / "scan.avi";
  {
    cv::VideoWriter writer(path.string(), cv::CAP_FFMPEG,
                           cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                           cv::Size(48, 32), true);
    ASSERT_TRUE(writer.isOpened());
    for (int v : {40, 128, 230})
      writer.write(cv::Mat(32, 48, CV_8UC3, cv::Scalar(v, v, v)));
  }
  VideoCamera camera(path.string(), VideoCameraOptions{});
  for (int v : {40, 128, 230}) {
    const Plane<uint16_t> got = camera.Grab();
    double mean = 0;
    for (std::size_t i = 0; i < got.size(); ++i) mean += got.data()[i];
    mean /= got.size() * 257.0;
    EXPECT_NEAR(mean, v, 2.0);
  }
}

TEST(VideoCameraTest, MissingSourcesAreClearErrors) {
  EXPECT_NE(ErrorOf([] {
              VideoCamera("57", VideoCameraOptions{});
            }).find("camera 57: cannot open the webcam"),
            std::string::npos);
  const std::string missing =
      (FreshTempDir("video_missing") / "none.avi").string();
  EXPECT_NE(ErrorOf([&] {
              VideoCamera(missing, VideoCameraOptions{});
            }).find("cannot open this video file"),
            std::string::npos);
  VideoCameraOptions bad;
  bad.drop_frames = -1;
  EXPECT_THROW(bad.Check(), InputError);
}

TEST(GPhoto2CameraTest, ShutterSpeedsParse) {
  EXPECT_DOUBLE_EQ(ShutterSeconds("1/125"), 1.0 / 125);
  EXPECT_DOUBLE_EQ(ShutterSeconds("0.5"), 0.5);
  EXPECT_DOUBLE_EQ(ShutterSeconds("30s"), 30);
  EXPECT_DOUBLE_EQ(ShutterSeconds("2.5"), 2.5);
  EXPECT_EQ(ShutterSeconds("bulb"), 0);
  EXPECT_EQ(ShutterSeconds("auto"), 0);
  EXPECT_EQ(ShutterSeconds("1/0"), 0);
  EXPECT_EQ(ShutterSeconds("1/"), 0);
}

// No camera is connected to a test machine: auto-detection must say so.
TEST(GPhoto2CameraTest, NoCameraIsAClearError) {
  EXPECT_NE(ErrorOf([] {
              GPhoto2Camera camera(GPhoto2Options{});
            }).find("gphoto2: no camera found"),
            std::string::npos);
  GPhoto2Options unknown;
  unknown.model = "No Such Camera 9000";
  EXPECT_NE(
      ErrorOf([&] { GPhoto2Camera camera(unknown); }).find("unknown model"),
      std::string::npos);
}

// libgphoto2's "Directory Browse" driver serves a folder as a camera: the
// connection, download and decoding run for real; it cannot take photos,
// which must be a clear error, and it has no shutter speeds to step.
TEST(GPhoto2CameraTest, DownloadsAndDecodesThroughLibgphoto2) {
  const fs::path dir = FreshTempDir("gphoto2_directory");
  const cv::Mat photo = RandomGrey(36, 24, 7);
  ASSERT_TRUE(cv::imwrite((dir / "IMG_0001.png").string(), photo));
  std::ofstream((dir / "IMG_0002.jpg").string()) << "a RAW file, say";
  GPhoto2Options o;
  o.model = "Directory Browse";
  o.port = "disk:" + dir.string();
  GPhoto2Camera camera(o);
  EXPECT_NE(camera.Describe().find("Directory Browse"), std::string::npos);
  const Plane<uint16_t> got = camera.Download("/", "IMG_0001.png");
  ASSERT_EQ(got.width(), 36);
  long wrong = 0;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 36; ++x)
      wrong += got(x, y) != photo.at<uint8_t>(y, x) * 257;
  EXPECT_EQ(wrong, 0);
  const std::string raw =
      ErrorOf([&] { camera.Download("/", "IMG_0002.jpg"); });
  EXPECT_NE(raw.find("set the camera's image format to JPEG or TIFF"),
            std::string::npos)
      << raw;
  EXPECT_NE(ErrorOf([&] { camera.Grab(); }).find("cannot take a photo"),
            std::string::npos);
  EXPECT_EQ(camera.SetExposure(2.0), 0);
}

}  // namespace
}  // namespace mesoscan
