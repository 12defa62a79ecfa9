// manifest.json of a capture folder: which model and setup, which images in
// pattern order, optional black/white frames and ground truth.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace mesoscan {

struct CaptureManifest {
  // "patterns": one image per row of the model's multiplex matrix;
  // "single": one image per light (the thesis's original technique).
  std::string kind = "patterns";
  std::filesystem::path model;  // relative to the manifest's folder
  std::filesystem::path setup;  // relative to the manifest's folder
  std::vector<std::filesystem::path> images;
  std::filesystem::path black;  // optional: all lights off
  std::filesystem::path white;  // optional: all lights on
  std::filesystem::path mask;   // optional: 8-bit image, 0 = no normal here
  std::filesystem::path truth_normals;  // optional: simulator ground truth
  std::filesystem::path
      truth_sees_screen;  // optional: 255 where a screen is seen
};

// Reads `dir`/manifest.json; paths are returned resolved against `dir`.
// Throws InputError naming the manifest for missing fields or files.
CaptureManifest ReadCaptureManifest(const std::filesystem::path& dir);

// Writes `dir`/manifest.json atomically; paths are stored relative to `dir`.
void WriteCaptureManifest(const std::filesystem::path& dir,
                          const CaptureManifest& manifest);

}  // namespace mesoscan
