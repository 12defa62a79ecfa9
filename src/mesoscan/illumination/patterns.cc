#include "mesoscan/illumination/patterns.h"

#include <array>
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

namespace {

// A phase pattern is separable: its values along the axis it varies on
// (columns for x, rows for y), repeated across the other.
std::vector<uint8_t> PhaseLine(const Model& model, const Setup& setup,
                               int pattern, int screen, int* axis_out) {
  const Screen& s = setup.screens[screen];
  const PhasePattern p = PhasePatternOf(model, pattern);
  const PhaseAxisOnDesktop axis = PhaseAxisOf(model, setup, p.axis);
  const int offset = p.axis == 0 ? setup.DesktopOffset(screen) : 0;
  const int n = p.axis == 0 ? s.width_px : s.height_px;
  std::vector<uint8_t> line(n);
  for (int i = 0; i < n; ++i)
    line[i] = DisplayValue(model.phase,
                           PhaseWeight(axis, model, pattern, offset + i + 0.5));
  *axis_out = p.axis;
  return line;
}

// The light of screen pixel (x, y) is row_light[y] + column_light[x]: two
// lookup tables instead of a division per pixel.
struct LightLookup {
  std::vector<int> column_light, row_light;
  LightLookup(const LightGrid& grid, const Screen& s, int screen)
      : column_light(s.width_px), row_light(s.height_px) {
    const int origin = grid.LightAtPixel(screen, 0, 0);
    for (int x = 0; x < s.width_px; ++x)
      column_light[x] = grid.LightAtPixel(screen, x, 0);
    for (int y = 0; y < s.height_px; ++y)
      row_light[y] = grid.LightAtPixel(screen, 0, y) - origin;
  }
};

// One 8-bit value per light for a pattern (a 1024 x 1024 model's matrix is
// 170 MB: read once, not per pixel).
std::vector<uint8_t> LightValues(const Model& model, int pattern) {
  std::vector<uint8_t> value(model.num_lights());
  ParallelFor(0, model.num_lights(), [&](long l0, long l1) {
    for (long l = l0; l < l1; ++l)
      value[l] = static_cast<uint8_t>(
          std::lround(255.f * model.Weight(pattern, static_cast<int>(l))));
  });
  return value;
}

}  // namespace

Plane<uint8_t> RenderPatternImage(const Model& model, const LightGrid* grid,
                                  const Setup& setup, int pattern, int screen) {
  MESO_CHECK(pattern >= 0 && pattern < model.num_patterns());
  MESO_CHECK(model.IsPhaseShift() || grid != nullptr);
  const Screen& s = setup.screens[screen];
  Plane<uint8_t> image(s.width_px, s.height_px);
  if (model.IsPhaseShift()) {
    int axis = 0;
    const std::vector<uint8_t> line =
        PhaseLine(model, setup, pattern, screen, &axis);
    for (int y = 0; y < s.height_px; ++y)
      for (int x = 0; x < s.width_px; ++x)
        image(x, y) = line[axis == 0 ? x : y];
    return image;
  }
  const LightLookup lookup(*grid, s, screen);
  const std::vector<uint8_t> value = LightValues(model, pattern);
  ParallelFor(0, s.height_px, [&](long y0, long y1) {
    for (long y = y0; y < y1; ++y) {
      uint8_t* row = image.Row(static_cast<int>(y));
      const uint8_t* v = value.data() + lookup.row_light[y];
      for (int x = 0; x < s.width_px; ++x) row[x] = v[lookup.column_light[x]];
    }
  });
  return image;
}

std::array<float, 256> ShownLight(const Model& model) {
  const double gamma = model.IsPhaseShift() ? model.phase.gamma : 1.0;
  std::array<float, 256> lut;
  for (int v = 0; v < 256; ++v)
    lut[v] = static_cast<float>(std::pow(v / 255.0, gamma));
  return lut;
}

std::vector<float> PatternCellEmission(
    const Model& model, const Setup& setup,
    const std::vector<std::array<int, 5>>& extents,
    const std::array<float, 256>& lut) {
  const int m = model.num_patterns();
  const int images = m + 1;  // and the white frame
  const long n = static_cast<long>(extents.size());
  std::vector<float> emission(static_cast<std::size_t>(n) * images);
  for (long l = 0; l < n; ++l) emission[l * images + m] = lut[255];
  const std::optional<LightGrid> grid = LightGridOf(model, setup);
  for (int screen = 0; screen < static_cast<int>(setup.screens.size());
       ++screen) {
    const Screen& s = setup.screens[screen];
    std::optional<LightLookup> lookup;
    if (grid) lookup.emplace(*grid, s, screen);
    ParallelFor(0, m, [&](long j0, long j1) {
      for (long j = j0; j < j1; ++j) {
        const int pattern = static_cast<int>(j);
        // Per pixel along each axis the emitted light or the light's value.
        std::vector<uint8_t> line, value;
        int axis = 0;
        if (grid)
          value = LightValues(model, pattern);
        else
          line = PhaseLine(model, setup, pattern, screen, &axis);
        for (long l = 0; l < n; ++l) {
          const auto& e = extents[l];
          if (e[0] != screen) continue;
          double sum = 0;
          if (!grid) {
            const int a0 = axis == 0 ? e[1] : e[2],
                      a1 = axis == 0 ? e[3] : e[4];
            for (int i = a0; i < a1; ++i) sum += lut[line[i]];
            sum *= axis == 0 ? e[4] - e[2] : e[3] - e[1];
          } else {
            // Runs of equal column and row lights: a cell spans few lights.
            for (int y = e[2]; y < e[4];) {
              int y1 = y;
              while (y1 < e[4] && lookup->row_light[y1] == lookup->row_light[y])
                ++y1;
              for (int x = e[1]; x < e[3];) {
                int x1 = x;
                while (x1 < e[3] &&
                       lookup->column_light[x1] == lookup->column_light[x])
                  ++x1;
                sum +=
                    double(x1 - x) * (y1 - y) *
                    lut[value[lookup->row_light[y] + lookup->column_light[x]]];
                x = x1;
              }
              y = y1;
            }
          }
          emission[l * images + j] =
              static_cast<float>(sum / ((e[3] - e[1]) * (e[4] - e[2])));
        }
      }
    });
  }
  return emission;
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
