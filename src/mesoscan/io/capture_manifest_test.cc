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

TEST(CaptureManifestTest, RelativeFolderRoundTrip) {
  const auto dir = FreshTempDir("manifest_relative");
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  std::filesystem::create_directories("cap");
  WriteTextFile("cap/p0.png", "x");
  CaptureManifest m;
  m.model = "cap/model.xml";
  m.setup = "cap/setup.json";
  m.images = {"cap/p0.png"};
  WriteCaptureManifest("cap", m);
  const CaptureManifest back = ReadCaptureManifest("cap");
  EXPECT_EQ(back.images[0].lexically_normal(),
            std::filesystem::path("cap/p0.png"));
  EXPECT_NE(ReadTextFile("cap/manifest.json").find("\"p0.png\""),
            std::string::npos);
  std::filesystem::current_path(cwd);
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
