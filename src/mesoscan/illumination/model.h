// Multiplexed illumination models (thesis 4.2-4.3, 5.3): which lights each
// pattern turns on (the multiplex matrix S, patterns x lights) and how to
// demultiplex (T, lights x patterns).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace mesoscan {

enum class ModelType {
  kSingle,            // one light per pattern, W = I (original technique)
  kCoded,             // binary light index + always-on MSB (eq. 4.27)
  kCodedComplements,  // kCoded followed by the complement of each row
  kGray,              // reflected Gray code per axis + always-on MSB
  kGrayComplements,   // kGray followed by the complement of each row
  kHadamard,          // Schechner et al. 2003 S-matrix, W^-1 decoding
  // Gray code per axis whose bits coarser than the one with 4-light stripes
  // are XOR-ed with it, followed by the complements (Gupta et al. 2011): no
  // pattern but the all-on one is a coarse stripe, so a diffuse reflection
  // of the lit screen is about the same under a pattern and its complement.
  kXorComplements,
  // Phase-shifted sinusoids along x and y of the screens (no light grid):
  // sub-pixel screen positions instead of light blocks.
  kPhaseShift,
};

// Phase-shift patterns: for each axis (x across the screens, then y), each
// period, `steps` shifts: weight = 1/2 + 1/2 cos(phi - 2 pi k / steps) with
// phi = 2 pi direction (u - origin) / P at the pixel centre u (desktop
// pixels). When the coarsest period does not cover the screens, positions
// are found by a search over all periods (micro phase shifting, Gupta and
// Nayar 2012).
struct PhaseShiftCode {
  std::vector<double> periods;    // x, and y unless periods_y is set
  std::vector<double> periods_y;  // y's own periods; empty: `periods`
  // false: periods in desktop pixels; true: cycles across the desktop's
  // width (x) or height (y), as OpenCSP's SOFAST gives them (0.9 = a period
  // slightly wider than the screen).
  bool cycles = false;
  // Per axis: the phase is 0 at this fraction of the desktop's extent (0 =
  // left / top edge) and grows with u (+1) or falls (-1).
  double origin[2] = {0, 0};
  int direction[2] = {1, 1};
  int steps = 4;
  // The values shown span [value_min, value_max] of 0..255: the emitted
  // light (v / 255)^gamma runs linearly in the weight between those of the
  // two ends. gamma 1: the values themselves are linear in the weight (not
  // pre-compensated; recovery linearises photos with the setup's measured
  // display response, if it has one).
  double gamma = 2.2;
  double value_min = 0, value_max = 255;

  const std::vector<double>& Periods(int axis) const {
    return axis == 1 && !periods_y.empty() ? periods_y : periods;
  }
  int NumPeriods(int axis) const {
    return static_cast<int>(Periods(axis).size());
  }
  // Light of weight w in [0, 1] relative to a full-on pixel, for a display
  // of the model's gamma.
  double Light(double w) const;
  // Light(1) - Light(0): the contrast a perfect mirror shows under a period
  // much wider than its footprint (1 for the full 0..255 range).
  double FullContrast() const { return Light(1) - Light(0); }
};

// XML names: SINGLE, CODEDILLUMINATION, CODEDILLUMINATION_COMPLEMENTS,
// CODEDILLUMINATION_GRAY, CODEDILLUMINATION_GRAY_COMPLEMENTS, HADAMARD,
// CODEDILLUMINATION_XOR_COMPLEMENTS, PHASESHIFT.
std::string ModelTypeName(ModelType type);
// Throws InputError for an unknown name.
ModelType ParseModelType(const std::string& name);

// What a sample is made of, as far as choosing a model goes.
enum class Material {
  kMirror,      // polished metal, glass, a coin
  kMetal,       // brushed or rough metal: a glossy lobe
  kDielectric,  // plastic, paint, lacquer, tape, leather, skin: a weak
                // highlight over the diffuse reflection of the lit screen
};
// mirror, metal, dielectric (or plastic, paint, lacquer, tape, leather,
// skin); throws InputError naming `where` otherwise.
Material ParseMaterial(const std::string& name, const std::string& where);

// The model recommended for a material, and why (one line with the figure
// measured on a path-traced reference).
struct ModelRecommendation {
  ModelType type = ModelType::kPhaseShift;
  std::vector<double> periods;  // PHASESHIFT: desktop pixels, coarse first
  int steps = 4;
  std::string why;
};
ModelRecommendation RecommendedModel(Material material);

// The most lights a model may have: a 4K screen per light is 8.3 million.
constexpr int kMaxLights = 1 << 25;

struct Model {
  std::string name;
  ModelType type = ModelType::kCoded;
  int horizontal_lights = 0;  // 0 for PHASESHIFT
  int vertical_lights = 0;
  PhaseShiftCode phase;  // PHASESHIFT only
  // S: num_patterns x num_lights, weights in [0, 1]. Empty for SINGLE, whose
  // S = T = I stay implicit so that memory does not grow as N^2.
  Eigen::MatrixXf multiplex;
  Eigen::MatrixXf demultiplex;  // T: num_lights x num_patterns; may be empty

  int num_lights() const { return horizontal_lights * vertical_lights; }
  int num_patterns() const {
    if (type == ModelType::kPhaseShift)
      return (phase.NumPeriods(0) + phase.NumPeriods(1)) * phase.steps;
    return type == ModelType::kSingle ? num_lights()
                                      : static_cast<int>(multiplex.rows());
  }
  bool IsPhaseShift() const { return type == ModelType::kPhaseShift; }
  // S(pattern, light), also for SINGLE.
  float Weight(int pattern, int light) const {
    return type == ModelType::kSingle ? (pattern == light ? 1.f : 0.f)
                                      : multiplex(pattern, light);
  }
  bool IsCoded() const;  // one of the five coded types
  // The first code row (pattern) that lights every light; -1: none.
  int AllOnRow() const {
    for (int j = 0; j < num_code_bits(); ++j)
      if (multiplex.row(j).isOnes()) return j;
    return -1;
  }
  bool HasComplements() const {
    return type == ModelType::kCodedComplements ||
           type == ModelType::kGrayComplements ||
           type == ModelType::kXorComplements;
  }
  // Rows that carry code bits (the first half with complements), MSB first.
  int num_code_bits() const {
    return HasComplements() ? num_patterns() / 2 : num_patterns();
  }
  // Throws InputError naming `where` when S or T has the wrong size, a value
  // outside [0, 1] or NaN, or a coded model whose codes are not unique.
  void Check(const std::string& where = "model") const;
};

// A PHASESHIFT model; throws InputError for periods <= 2 pixels, fewer than
// 3 steps or a gamma that is not positive. Set the other fields of `phase`
// afterwards and Check() again.
Model CreatePhaseShiftModel(const std::vector<double>& periods, int steps,
                            double gamma = 2.2, const std::string& name = "");

// Builds S (and T: closed form for coded models, S^-1 for square ones).
// Hadamard needs an S-matrix order: 2^k - 1, or a prime p = 3 (mod 4).
// Throws InputError for counts that cannot be built.
Model CreateModel(ModelType type, int horizontal_lights, int vertical_lights,
                  const std::string& name = "");

// Pattern count of a coded model: 1 + ceil(log2 N) for binary,
// 1 + ceil(log2 H) + ceil(log2 V) for Gray (equal when H, V are powers of 2).
int CodedBitCount(ModelType type, int horizontal_lights, int vertical_lights);

// Code word of a light (bit num_code_bits-1 = first pattern = MSB).
// Binary: 2^m - (light + 1), as in the thesis's example (light 1 = 111).
// Gray: MSB, then gray(column) bits, then gray(row) bits. XOR: the Gray
// code with each axis's coarse bits XOR-ed with its 4-light-stripe bit.
uint64_t CodeOfLight(ModelType type, int horizontal_lights, int vertical_lights,
                     int light);
// Inverse of CodeOfLight: eq. 4.30 (light = 2^m - code, 1-based) for binary,
// its Gray counterpart per axis; -1 for a code that names no light.
int LightOfCode(ModelType type, int horizontal_lights, int vertical_lights,
                uint64_t code);

// Reflected binary Gray code and its inverse.
inline uint64_t GrayEncode(uint64_t v) { return v ^ (v >> 1); }
inline uint64_t GrayDecode(uint64_t g) {
  for (uint64_t shift = 1; shift < 64; shift <<= 1) g ^= g >> shift;
  return g;
}

// Code word -> light for any 0/1 multiplex matrix, built from S's columns:
// the general form of pixel codification. Holds 2^bits entries for up to 24
// bits, a sorted list beyond that.
class CodeBook {
 public:
  explicit CodeBook(const Model& model);
  int Lookup(uint64_t code) const;
  int bits() const { return bits_; }
  // The table of 2^bits entries (-1: no light), or null beyond 24 bits.
  const int32_t* DirectTable() const {
    return table_.empty() ? nullptr : table_.data();
  }

 private:
  int bits_ = 0;
  std::vector<int32_t> table_;
  std::vector<std::pair<uint64_t, int32_t>> sorted_;
};

}  // namespace mesoscan
