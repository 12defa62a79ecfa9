#include "mesoscan/illumination/patterns.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>

#include "mesoscan/illumination/phase_shift.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/util/check.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {
namespace fs = std::filesystem;

std::optional<LightGrid> LightGridOf(const Model& model, const Setup& setup) {
  if (model.IsPhaseShift()) return std::nullopt;
  return LightGrid(setup, model.horizontal_lights, model.vertical_lights);
}

Plane<uint8_t> RenderPatternImage(const Model& model, const LightGrid* grid,
                                  const Setup& setup, int pattern, int screen) {
  MESO_CHECK(pattern >= 0 && pattern < model.num_patterns());
  MESO_CHECK(model.IsPhaseShift() || grid != nullptr);
  const Screen& s = setup.screens[screen];
  Plane<uint8_t> image(s.width_px, s.height_px);
  if (model.IsPhaseShift()) {
    // Separable: one row or one column of values, repeated.
    const PhasePattern p = PhasePatternOf(model, pattern);
    const PhaseAxisOnDesktop axis = PhaseAxisOf(model, setup, p.axis);
    const int offset = p.axis == 0 ? setup.DesktopOffset(screen) : 0;
    const int n = p.axis == 0 ? s.width_px : s.height_px;
    std::vector<uint8_t> line(n);
    for (int i = 0; i < n; ++i)
      line[i] = DisplayValue(
          model.phase, PhaseWeight(axis, model, pattern, offset + i + 0.5));
    for (int y = 0; y < s.height_px; ++y)
      for (int x = 0; x < s.width_px; ++x)
        image(x, y) = line[p.axis == 0 ? x : y];
    return image;
  }
  // The light of pixel (x, y) is row_light[y] + column_light[x]: two lookup
  // tables and one of the pattern's 8-bit values per light, instead of a
  // division and a strided matrix read per pixel (a 1024 x 1024 model's
  // matrix is 170 MB).
  std::vector<int> column_light(s.width_px), row_light(s.height_px);
  const int origin = grid->LightAtPixel(screen, 0, 0);
  for (int x = 0; x < s.width_px; ++x)
    column_light[x] = grid->LightAtPixel(screen, x, 0);
  for (int y = 0; y < s.height_px; ++y)
    row_light[y] = grid->LightAtPixel(screen, 0, y) - origin;
  std::vector<uint8_t> value(model.num_lights());
  ParallelFor(0, model.num_lights(), [&](long l0, long l1) {
    for (long l = l0; l < l1; ++l)
      value[l] = static_cast<uint8_t>(
          std::lround(255.f * model.Weight(pattern, static_cast<int>(l))));
  });
  ParallelFor(0, s.height_px, [&](long y0, long y1) {
    for (long y = y0; y < y1; ++y) {
      uint8_t* row = image.Row(static_cast<int>(y));
      const uint8_t* v = value.data() + row_light[y];
      for (int x = 0; x < s.width_px; ++x) row[x] = v[column_light[x]];
    }
  });
  return image;
}

std::vector<Plane<uint8_t>> UniformScreenImages(const Setup& setup,
                                                uint8_t value) {
  std::vector<Plane<uint8_t>> out;
  for (const Screen& s : setup.screens)
    out.emplace_back(s.width_px, s.height_px, value);
  return out;
}

std::vector<Plane<uint8_t>> RenderPatternScreens(const Model& model,
                                                 const LightGrid* grid,
                                                 const Setup& setup,
                                                 int pattern) {
  std::vector<Plane<uint8_t>> out;
  for (int s = 0; s < static_cast<int>(setup.screens.size()); ++s)
    out.push_back(RenderPatternImage(model, grid, setup, pattern, s));
  return out;
}

std::vector<std::vector<Plane<uint8_t>>> RenderPatternImages(
    const Model& model, const Setup& setup) {
  const std::optional<LightGrid> grid = LightGridOf(model, setup);
  std::vector<std::vector<Plane<uint8_t>>> images;
  for (int p = 0; p < model.num_patterns(); ++p)
    images.push_back(
        RenderPatternScreens(model, grid ? &*grid : nullptr, setup, p));
  return images;
}

void WritePatterns(const fs::path& dir, const Model& model,
                   const Setup& setup) {
  const std::optional<LightGrid> grid = LightGridOf(model, setup);
  EnsureDirectory(dir);
  nlohmann::json j;
  j["format"] = "mesoscan-patterns";
  j["version"] = 1;
  j["model"] = model.name;
  j["type"] = ModelTypeName(model.type);
  j["screens"] = nlohmann::json::array();
  for (const Screen& s : setup.screens)
    j["screens"].push_back({{"name", s.name},
                            {"width_px", s.width_px},
                            {"height_px", s.height_px}});
  j["patterns"] = nlohmann::json::array();
  for (int p = 0; p < model.num_patterns(); ++p) {
    nlohmann::json entry;
    entry["index"] = p;
    for (int s = 0; s < static_cast<int>(setup.screens.size()); ++s) {
      char name[256];
      std::snprintf(name, sizeof(name), "pattern_%03d_%s.png", p,
                    setup.screens[s].name.c_str());
      WriteGray8(dir / name, RenderPatternImage(model, grid ? &*grid : nullptr,
                                                setup, p, s));
      entry["files"][setup.screens[s].name] = name;
    }
    j["patterns"].push_back(entry);
  }
  WriteTextFile(dir / "manifest.json", j.dump(2) + "\n");
}

}  // namespace mesoscan
