#include "mesoscan/io/capture_manifest.h"

#include <gtest/gtest.h>

#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {

TEST(CaptureManifestTest, RoundTrip) {
  const auto dir = FreshTempDir("manifest");
  WriteTextFile(dir / "p0.png", "x");
  WriteTextFile(dir / "p1.png", "x");
  CaptureManifest m;
  m.model = dir / "model.xml";
  m.setup = dir / "setup.json";
  m.images = {dir / "p0.png", dir / "p1.png"};
  m.black = dir / "black.png";
  m.truth_normals = dir / "truth" / "normals.npy";
  WriteCaptureManifest(dir, m);
  const CaptureManifest back = ReadCaptureManifest(dir);
  EXPECT_EQ(back.kind, "patterns");
  EXPECT_EQ(back.model, m.model);
  EXPECT_EQ(back.images, m.images);
  EXPECT_EQ(back.black, m.black);
  EXPECT_EQ(back.truth_normals, m.truth_normals);
}

TEST(CaptureManifestTest, BadManifestsAreErrors) {
  const auto dir = FreshTempDir("manifest_bad");
  EXPECT_THROW(ReadCaptureManifest(dir), InputError);  // no file
  WriteTextFile(dir / "manifest.json", "{not json");
  EXPECT_THROW(ReadCaptureManifest(dir), InputError);
  WriteTextFile(dir / "manifest.json",
                R"({"model":"m.xml","setup":"s.json","images":["gone.png"]})");
  EXPECT_THROW(ReadCaptureManifest(dir), InputError);  // missing image
  WriteTextFile(dir / "manifest.json", R"({"model":"m.xml","images":[]})");
  EXPECT_THROW(ReadCaptureManifest(dir), InputError);
}

}  // namespace
}  // namespace mesoscan
