// Synthetic captures (thesis 5.10): each light is a point at its block centre;
// a pixel's radiance under pattern j is the superposition (eq. 4.3) of the
// lights' Phong terms (eq. 5.8), k_s (V.R)^n plus diffuse and ambient light.
// A second path renders pattern images as the screens show them (pixel by
// pixel, an area emitter): each camera pixel integrates its footprint and its
// normalised Phong lobe over what the screens show.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "mesoscan/geometry/light_grid.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/illumination/model.h"
#include "mesoscan/illumination/screen_light.h"
#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/simulation/samples.h"
#include "mesoscan/util/image.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {

struct RenderOptions {
  double phong_exponent = 200;  // n of (V.R)^n, the thesis's default (eq. 5.9)
  double specular = 1.0;        // k_s: peak radiance of one light's highlight
  double diffuse_albedo = 0.0;  // Lambertian albedo; a light adds albedo/pi *
                                // cos * (its block's solid angle)
  double ambient = 0.0;         // radiance added everywhere (room light)
  double black_level = 0.0;     // emission of an "off" screen pixel, 0..1
  double display_gamma = 2.2;   // emission = weight^gamma for weights in (0,1)
  double lcd_falloff = 0.0;     // emission * cos^k of the angle off the
                                // screen normal (fig. 4.1); 0 = uniform
  bool inverse_distance = false;  // the I_p / d factor of eq. 5.8
  double exposure = 0.0;     // radiance -> fraction of full scale; 0 = auto
                             // (brightest image's 99.9th percentile at 90%)
  double noise_sigma = 0.0;  // Gaussian sensor noise, fraction of full scale
  int bit_depth = 16;        // 8 or 16: quantisation; saturation at full scale
  uint64_t seed = 1;         // noise seed (per image: seed and image index)
  double cutoff = 1e-7;      // a light whose (V.R)^n is below this is skipped
  int diffuse_step = 8;      // pixel spacing of the diffuse-light grid
  // Screen-image path only:
  int footprint_samples = 3;    // sub-pixel rays per axis of a camera pixel
  int lobe_samples = 16;        // lobe directions per axis and sub-pixel ray
                                // (16 x 16 = 256 per ray)
  bool perfect_mirror = false;  // lobe of width 0 (k_s times what R sees)
  // GGX (Trowbridge-Reitz) microfacet lobe of this roughness alpha instead
  // of the Phong lobe (0: Phong): the half vector drawn from the GGX
  // distribution about the normal, the view reflected about it, every
  // sample of equal weight (the shadowing and Jacobian factors, within a
  // few % of 1 near the mirror direction, are left out). Blender's
  // roughness r is alpha = r^2.
  double ggx_alpha = 0;
  int diffuse_cell_px = 32;  // screen cells (pixels a side) for diffuse
  // Surface points at the relief's height (height-field samples) instead of
  // on the base plane, as the thesis's renderer (and recovery) assume.
  bool relief_heights = false;
  void Check() const;
};

// What RenderScreenImages traces per camera pixel, kept to render more
// frames without tracing again: each sample's desktop pixel (the screens one
// after the other, row by row) and weight. 4 bytes per sample that meets a
// screen (8 with an LCD falloff, whose weight differs per sample), at most
// footprint_samples^2 x lobe_samples^2 per pixel, plus 4 bytes per pixel.
struct ScreenSampleCache {
  struct Row {
    std::vector<uint32_t> start;  // width + 1 offsets (empty: no samples)
    std::vector<uint32_t> index;
    std::vector<float> weight;  // empty: every sample weighs `weight`
  };
  int width = 0;
  std::vector<Row> rows;
  float weight = 0;
  std::size_t bytes = 0;
};

class Renderer {
 public:
  // Throws InputError for bad options.
  Renderer(const Setup& setup, const LightGrid& grid, const Sample& sample,
           const RenderOptions& options);
  // Without a light grid: only RenderScreenImages (PHASESHIFT models).
  Renderer(const Setup& setup, const Sample& sample,
           const RenderOptions& options);

  int width() const { return width_; }
  int height() const { return height_; }

  // Radiance of every pattern of `multiplex` (patterns x lights), in one pass.
  std::vector<Plane<float>> RenderPatterns(
      const Eigen::MatrixXf& multiplex) const;
  // Radiance with only `light` on (the thesis's single-source image).
  Plane<float> RenderSingle(int light) const;
  // Radiance with everything on or off.
  Plane<float> RenderUniform(double weight) const;

  // Radiance of images shown on the screens ([image][screen], 8-bit values
  // on each screen's pixels): emission = black + (1 - black) (v/255)^gamma
  // times the LCD falloff; specular = k_s times the lobe's average emission
  // (a white screen filling the lobe gives k_s); diffuse = albedo/pi times
  // the irradiance of screen cells. Needs the sample (sub-pixel normals).
  std::vector<Plane<float>> RenderScreenImages(
      const std::vector<std::vector<Plane<uint8_t>>>& images) const;
  // The samples RenderScreenImages traces, or nullopt when they would take
  // more than max_bytes.
  std::optional<ScreenSampleCache> CacheScreenSamples(
      std::size_t max_bytes) const;
  // RenderScreenImages of one shown image from the cache: the same radiance,
  // bit for bit, without tracing.
  Plane<float> RenderCachedScreenImage(
      const ScreenSampleCache& cache,
      const std::vector<Plane<uint8_t>>& per_screen) const;

  // Radiance -> 16-bit-scale intensity: exposure, noise, saturation and
  // quantisation to bit_depth (8-bit values are stored times 257).
  Plane<uint16_t> Expose(const Plane<float>& radiance, double exposure,
                         uint64_t image_index) const;
  // The exposure that puts the 99.9th percentile of `radiance` at 90 % of
  // full scale (options.exposure if that is set).
  double ChooseExposure(const Plane<float>& brightest) const;
  // The exposure for a set of pattern images: ChooseExposure of the
  // brightest (options.exposure if that is set).
  double PatternExposure(const std::vector<Plane<float>>& radiance) const;
  // The exposure for single-source images, rendered one at a time: a full
  // highlight at 90 % (options.exposure if that is set).
  double SingleSourceExposure() const;

  // Ground truth: camera-frame normals (NaN off the sample), and 255 where the
  // mirror reflection of the view ray reaches a screen.
  const NormalMap& truth_normals() const { return normals_; }
  const Plane<uint8_t>& sees_screen() const { return sees_screen_; }

 private:
  double Emission(double weight) const;
  // Emission of each 8-bit display value (measured response or gamma).
  std::array<float, 256> EmissionTable() const;
  // One screen sample of a camera pixel: pixel (row * width + column) of a
  // screen, and weight.
  struct ScreenSample {
    uint32_t index;
    uint32_t screen;
    float weight;
  };
  // fn(pixel index, its samples that meet a screen, in a fixed order) for
  // every pixel on the sample, rows in order within a thread.
  template <typename PixelFn>
  void TraceScreenSamples(PixelFn&& fn) const;
  float DefaultSampleWeight() const;
  void CheckScreenImage(const std::vector<Plane<uint8_t>>& per_screen) const;
  // The diffuse light of `images` (read only with a diffuse albedo) and the
  // ambient light, added to `out`.
  void AddScreenDiffuseAndAmbient(
      const std::vector<std::vector<Plane<uint8_t>>>& images,
      const std::array<float, 256>& lut, std::vector<Plane<float>>* out) const;
  // The surface point and normal (camera frame) a ray meets: on the base
  // plane, or at the relief's height with relief_heights.
  bool SurfaceAt(const Eigen::Vector3d& ray, Eigen::Vector3d* p,
                 Eigen::Vector3d* n) const;
  // Adds the diffuse reflection of `e` (emission[l * m + j] of emitter l in
  // image j) to the m images of `out`.
  void AddDiffuse(const Emitters& e, const std::vector<float>& emission,
                  std::vector<Plane<float>>* out) const;
  void AddAmbient(std::vector<Plane<float>>* out) const;
  // fn(x, y, pixel index) for every pixel on the sample, from all threads.
  template <typename F>
  void ForEachSurfacePixel(F&& fn) const {
    ParallelFor(0, height_, [&](long y0, long y1) {
      for (long y = y0; y < y1; ++y)
        for (int x = 0; x < width_; ++x) {
          const std::size_t i = static_cast<std::size_t>(y) * width_ + x;
          if (HasNormal(normals_.data()[i])) fn(x, static_cast<int>(y), i);
        }
    });
  }
  // k_s (V.R)^n of light l times its LCD falloff (and 1/d): cos_rl is the
  // cosine between the mirror direction and the light, (dx, dy, dz) the
  // vector to the light, d its length.
  float Specular(int l, float cos_rl, float dx, float dy, float dz,
                 float d) const;

  const Setup& setup_;
  const LightGrid* grid_;  // null: screen images only
  const Sample& sample_;
  const HeightFieldSample* heights_ = nullptr;  // with relief_heights
  Eigen::Matrix3d sample_from_camera_;
  RenderOptions options_;
  int width_, height_;
  double cos_cutoff_;
  // Per pixel: surface point, normal, mirror direction 2(N.V)N - V.
  std::vector<Eigen::Vector3f> point_, mirror_;
  NormalMap normals_;
  Plane<uint8_t> sees_screen_;
  // Per light: position, emit direction, block area.
  Emitters lights_;
};

}  // namespace mesoscan
