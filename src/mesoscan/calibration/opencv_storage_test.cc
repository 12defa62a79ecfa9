#include "mesoscan/calibration/opencv_storage.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <random>

#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {
namespace fs = std::filesystem;

std::string MessageOf(const fs::path& path) {
  try {
    ReadOpenCvStorage(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

// What OpenCV itself writes (both formats, a matrix long enough to wrap over
// lines, scalars of both kinds) reads back to the same numbers.
TEST(OpenCvStorageTest, ReadsWhatOpenCvWrites) {
  const fs::path dir = FreshTempDir("cv_storage");
  std::mt19937 rng(3);
  std::normal_distribution<double> value(0, 100);
  cv::Mat k(3, 3, CV_64F), d(14, 1, CV_64F);
  for (int i = 0; i < 9; ++i) k.at<double>(i) = value(rng);
  for (int i = 0; i < 14; ++i) d.at<double>(i) = value(rng) * 1e-5;
  for (const char* name : {"c.yml", "c.xml"}) {
    cv::FileStorage fs((dir / name).string(), cv::FileStorage::WRITE);
    fs << "calibration_time"
       << "Wed Dec 16 2026"
       << "image_width" << 640 << "camera_matrix" << k
       << "distortion_coefficients" << d << "avg_reprojection_error" << 0.25;
    fs.release();
    const OpenCvStorage s = ReadOpenCvStorage(dir / name);
    EXPECT_EQ(s.scalars.at("image_width"), "640") << name;
    EXPECT_EQ(s.scalars.at("calibration_time"), "Wed Dec 16 2026") << name;
    EXPECT_DOUBLE_EQ(std::stod(s.scalars.at("avg_reprojection_error")), 0.25);
    const StorageMatrix& km = s.matrices.at("camera_matrix");
    ASSERT_EQ(km.rows, 3);
    ASSERT_EQ(km.cols, 3);
    for (int i = 0; i < 9; ++i) EXPECT_DOUBLE_EQ(km.data[i], k.at<double>(i));
    const StorageMatrix& dm = s.matrices.at("distortion_coefficients");
    ASSERT_EQ(dm.data.size(), 14u) << name;
    for (int i = 0; i < 14; ++i) EXPECT_DOUBLE_EQ(dm.data[i], d.at<double>(i));
  }
}

TEST(OpenCvStorageTest, BadFilesGetOneLine) {
  const fs::path dir = FreshTempDir("cv_storage_bad");
  const std::string head = "%YAML:1.0\n---\n";
  const std::pair<std::string, std::string> cases[] = {
      {"image_width: 640\n", "no %YAML"},
      {head + "m: !!opencv-matrix\n   rows: 4\n   cols: 1000000000\n"
              "   dt: d\n   data: [ 1. ]\n",
       "rows and cols"},
      {head + "m: !!opencv-matrix\n   rows: 40\n   cols: 40\n   dt: d\n"
              "   data: [ 1. ]\n",
       "m of 40x40 values"},
      {head + "m: !!opencv-matrix\n   rows: 2\n   cols: 1\n   dt: d\n"
              "   data: [ 1. ]\n",
       "m has 1 numbers for 2x1"},
      {head + "m: !!opencv-matrix\n   rows: 1\n   cols: 1\n   dt: d\n"
              "   data: [ 1.\n",
       "not closed"},
      {head + "m: !!opencv-matrix\n   rows: 1\n   cols: 1\n   dt: d\n"
              "   data: [ x ]\n",
       "'x' is not a number"},
      {head + "m: !!opencv-matrix\n   rows: 1\n   cols: 1\n   dt: d\n"
              "   data: [ 1e999 ]\n",
       "not a number"},
      {head + "just words\n", "not 'key: value'"},
      {head + "  stray: 1\n", "indented"},
      {head + std::string("a: \xc3\x28\x01\n"), "binary bytes"},
      {"<?xml version=\"1.0\"?>\n<opencv_storage><a>1</a>", "not valid XML"},
      {"<?xml version=\"1.0\"?>\n<other/>\n", "no <opencv_storage>"},
      {"<?xml version=\"1.0\"?>\n<opencv_storage><m type_id=\"opencv-matrix\">"
       "<rows>2</rows><cols>2</cols><dt>d</dt><data>1 2 3</data></m>"
       "</opencv_storage>\n",
       "m has 3 numbers for 2x2"},
  };
  for (const auto& [text, fragment] : cases) {
    WriteTextFile(dir / "f.yml", text);
    const std::string m = MessageOf(dir / "f.yml");
    EXPECT_NE(m.find(fragment), std::string::npos) << text << "\n-> " << m;
    EXPECT_NE(m.find("f.yml"), std::string::npos) << m;
  }
  WriteTextFile(dir / "big.yml", head + std::string(2 << 20, ' '));
  EXPECT_NE(MessageOf(dir / "big.yml").find("1 MB"), std::string::npos);
  EXPECT_NE(MessageOf(dir / "none.yml").find("no such file"),
            std::string::npos);
}

// Found by fuzz_opencv_calibration: OpenCV 4.6's YAML parser never returns
// on these 60 bytes (bytes >= 0x80 where it expects a line end).
TEST(OpenCvStorageTest, TheFileThatHungOpenCvIsRefused) {
  const fs::path dir = FreshTempDir("cv_storage_hang");
  const std::string bytes =
      "%YAML:1.0\n---\x8aimL:1.0\n-\xca--\x8aimaa%YAML:1.0\n---\x8aimL:"
      "1.0\n---\x8aige";
  ASSERT_EQ(bytes.size(), 60u);
  WriteTextFile(dir / "hang.yml", bytes);
  EXPECT_NE(MessageOf(dir / "hang.yml").find("hang.yml"), std::string::npos);
}

}  // namespace
}  // namespace mesoscan
