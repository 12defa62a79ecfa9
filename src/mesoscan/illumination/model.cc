#include "mesoscan/illumination/model.h"

#include <Eigen/LU>
#include <algorithm>
#include <bit>
#include <cmath>

#include "mesoscan/illumination/demultiplex.h"
#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

int CeilLog2(int n) {
  int bits = 0;
  while ((1L << bits) < n) ++bits;
  return bits;
}

bool IsPrime(int p) {
  if (p < 2) return false;
  for (int d = 2; static_cast<long>(d) * d <= p; ++d)
    if (p % d == 0) return false;
  return true;
}

// S-matrix (Harwit & Sloane): 0/1, every row has (n+1)/2 ones.
Eigen::MatrixXf HadamardS(int n) {
  Eigen::MatrixXf s(n, n);
  if (((n + 1) & n) == 0) {  // 2^k - 1: Sylvester, drop the first row/column
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        s(i, j) = std::popcount(static_cast<unsigned>((i + 1) & (j + 1))) & 1;
  } else {  // Paley: cyclic shifts of the quadratic non-residues and 0
    std::vector<bool> residue(n, false);
    for (long x = 1; x < n; ++x) residue[(x * x) % n] = true;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        s(i, j) = residue[(j - i + n) % n] ? 0.f : 1.f;
  }
  return s;
}

}  // namespace

std::string ModelTypeName(ModelType type) {
  switch (type) {
    case ModelType::kSingle:
      return "SINGLE";
    case ModelType::kCoded:
      return "CODEDILLUMINATION";
    case ModelType::kCodedComplements:
      return "CODEDILLUMINATION_COMPLEMENTS";
    case ModelType::kGray:
      return "CODEDILLUMINATION_GRAY";
    case ModelType::kGrayComplements:
      return "CODEDILLUMINATION_GRAY_COMPLEMENTS";
    case ModelType::kHadamard:
      return "HADAMARD";
    case ModelType::kXorComplements:
      return "CODEDILLUMINATION_XOR_COMPLEMENTS";
    case ModelType::kPhaseShift:
      return "PHASESHIFT";
  }
  MESO_CHECK(false);
  return "";
}

ModelType ParseModelType(const std::string& name) {
  for (ModelType t :
       {ModelType::kSingle, ModelType::kCoded, ModelType::kCodedComplements,
        ModelType::kGray, ModelType::kGrayComplements, ModelType::kHadamard,
        ModelType::kXorComplements, ModelType::kPhaseShift})
    if (ModelTypeName(t) == name) return t;
  throw InputError("model type '" + name +
                   "': unknown; use SINGLE, CODEDILLUMINATION, "
                   "CODEDILLUMINATION_COMPLEMENTS, CODEDILLUMINATION_GRAY, "
                   "CODEDILLUMINATION_GRAY_COMPLEMENTS, "
                   "CODEDILLUMINATION_XOR_COMPLEMENTS, HADAMARD or PHASESHIFT");
}

bool Model::IsCoded() const {
  return type == ModelType::kCoded || type == ModelType::kCodedComplements ||
         type == ModelType::kGray || type == ModelType::kGrayComplements ||
         type == ModelType::kXorComplements;
}

namespace {

bool PerAxis(ModelType type) {
  return type == ModelType::kGray || type == ModelType::kGrayComplements ||
         type == ModelType::kXorComplements;
}

// XOR codes: the Gray bit whose stripes are 4 lights wide is the base; every
// coarser bit is XOR-ed with it, finer ones are left alone (they are fine
// already). A base of single-light stripes would be finer than a glossy lobe
// (n = 200 spans ~4 lights at 64 x 64) and wash out every bit with it.
constexpr int kXorBaseBit = 2;

// Self-inverse: the base bit itself is unchanged.
uint64_t XorWithBase(uint64_t word, int bits) {
  if (bits <= kXorBaseBit + 1 || !((word >> kXorBaseBit) & 1)) return word;
  const uint64_t coarser =
      ((uint64_t{1} << bits) - 1) & ~((uint64_t{1} << (kXorBaseBit + 1)) - 1);
  return word ^ coarser;
}

}  // namespace

int CodedBitCount(ModelType type, int h, int v) {
  if (PerAxis(type)) return 1 + CeilLog2(h) + CeilLog2(v);
  return 1 + CeilLog2(h * v);
}

uint64_t CodeOfLight(ModelType type, int h, int v, int light) {
  const int m = CodedBitCount(type, h, v);
  if (PerAxis(type)) {
    const int col_bits = CeilLog2(h), row_bits = CeilLog2(v);
    uint64_t col = GrayEncode(light % h), row = GrayEncode(light / h);
    if (type == ModelType::kXorComplements) {
      col = XorWithBase(col, col_bits);
      row = XorWithBase(row, row_bits);
    }
    return (uint64_t{1} << (m - 1)) | (col << row_bits) | row;
  }
  return (uint64_t{1} << m) - static_cast<uint64_t>(light + 1);
}

int LightOfCode(ModelType type, int h, int v, uint64_t code) {
  const int m = CodedBitCount(type, h, v);
  if (code >= (uint64_t{1} << m) || !(code >> (m - 1))) return -1;
  if (PerAxis(type)) {
    const int col_bits = CeilLog2(h), row_bits = CeilLog2(v);
    const uint64_t lower = code & ((uint64_t{1} << (m - 1)) - 1);
    uint64_t col_word = lower >> row_bits,
             row_word = lower & ((uint64_t{1} << row_bits) - 1);
    if (type == ModelType::kXorComplements) {
      col_word = XorWithBase(col_word, col_bits);
      row_word = XorWithBase(row_word, row_bits);
    }
    const uint64_t col = GrayDecode(col_word), row = GrayDecode(row_word);
    if (col >= static_cast<uint64_t>(h) || row >= static_cast<uint64_t>(v))
      return -1;
    return static_cast<int>(row * h + col);
  }
  // Eq. 4.30: light number (1-based) = 2^m - code.
  const uint64_t number = (uint64_t{1} << m) - code;
  if (number < 1 || number > static_cast<uint64_t>(h) * v) return -1;
  return static_cast<int>(number - 1);
}

void Model::Check(const std::string& where) const {
  if (type == ModelType::kPhaseShift) {
    for (int axis = 0; axis < 2; ++axis) {
      const std::vector<double>& periods = phase.Periods(axis);
      const std::string name = axis == 0 ? "x" : "y";
      Require(!periods.empty(), where,
              "a PHASESHIFT model needs periods (" + name + ")");
      Require(periods.size() <= 16, where,
              "a PHASESHIFT model has at most 16 periods per axis");
      for (double p : periods)
        Require(std::isfinite(p) && p > 0 && (phase.cycles || p > 2), where,
                phase.cycles
                    ? "phase-shift periods in cycles must be positive"
                    : "phase-shift periods must be longer than 2 screen "
                      "pixels");
      Require(std::isfinite(phase.origin[axis]), where,
              "phase origin (" + name + ") must be a number");
      Require(phase.direction[axis] == 1 || phase.direction[axis] == -1, where,
              "phase direction (" + name + ") must be 1 or -1");
    }
    Require(phase.value_min >= 0 && phase.value_max <= 255 &&
                phase.value_min < phase.value_max,
            where, "the value range must satisfy 0 <= min < max <= 255");
    Require(phase.steps >= 3 && phase.steps <= 64, where,
            "phase-shift steps must be 3 to 64");
    Require(std::isfinite(phase.gamma) && phase.gamma > 0, where,
            "display gamma must be positive");
    Require(multiplex.size() == 0 && demultiplex.size() == 0, where,
            "PHASESHIFT models have no multiplex matrix");
    return;
  }
  Require(horizontal_lights > 0 && vertical_lights > 0, where,
          "horizontallights and verticallights must be positive");
  Require(
      static_cast<long long>(horizontal_lights) * vertical_lights <= kMaxLights,
      where, "more than " + std::to_string(kMaxLights) + " lights");
  if (type == ModelType::kSingle) {
    Require(multiplex.size() == 0 && demultiplex.size() == 0, where,
            "SINGLE models keep their identity matrices implicit");
    return;
  }
  Require(multiplex.cols() == num_lights(), where,
          "multiplex matrix has " + std::to_string(multiplex.cols()) +
              " columns, expected one per light (" +
              std::to_string(num_lights()) + ")");
  Require(multiplex.rows() > 0, where, "multiplex matrix is empty");
  Require(multiplex.allFinite(), where, "multiplex matrix has NaN or infinity");
  Require(multiplex.minCoeff() >= 0 && multiplex.maxCoeff() <= 1, where,
          "multiplex weights must lie in [0, 1]");
  if (demultiplex.size() > 0) {
    Require(demultiplex.rows() == num_lights() &&
                demultiplex.cols() == num_patterns(),
            where,
            "demultiplex matrix must be lights x patterns (" +
                std::to_string(num_lights()) + "x" +
                std::to_string(num_patterns()) + ")");
    Require(demultiplex.allFinite(), where,
            "demultiplex matrix has NaN or infinity");
  }
  if (IsCoded()) {
    const int m = CodedBitCount(type, horizontal_lights, vertical_lights);
    Require(num_patterns() == (HasComplements() ? 2 * m : m), where,
            "a " + ModelTypeName(type) + " model of " +
                std::to_string(num_lights()) + " lights needs " +
                std::to_string(HasComplements() ? 2 * m : m) + " patterns");
    Require((multiplex.array() == 0 || multiplex.array() == 1).all(), where,
            "coded models need 0/1 weights");
    if (HasComplements())
      Require((multiplex.topRows(m) + multiplex.bottomRows(m)).isOnes(), where,
              "the second half of the rows must complement the first");
    CodeBook book(*this);  // throws on duplicate codes
  }
}

double PhaseShiftCode::Light(double w) const {
  const double lo = std::pow(value_min / 255, gamma);
  const double hi = std::pow(value_max / 255, gamma);
  return lo + (hi - lo) * std::clamp(w, 0.0, 1.0);
}

Model CreatePhaseShiftModel(const std::vector<double>& periods, int steps,
                            double gamma, const std::string& name) {
  Model model;
  model.type = ModelType::kPhaseShift;
  model.phase.periods = periods;
  model.phase.steps = steps;
  model.phase.gamma = gamma;
  model.name = name;
  if (name.empty()) {
    model.name = "PHASESHIFT";
    for (double p : periods) model.name += "_" + std::to_string(std::lround(p));
    model.name += "x" + std::to_string(steps);
  }
  model.Check();
  return model;
}

Model CreateModel(ModelType type, int h, int v, const std::string& name) {
  Require(type != ModelType::kPhaseShift, "model",
          "PHASESHIFT models are made from periods, not light counts");
  Require(h > 0 && v > 0, "model", "light counts must be positive");
  Model model;
  model.type = type;
  model.horizontal_lights = h;
  model.vertical_lights = v;
  const int n = h * v;
  model.name = name.empty() ? ModelTypeName(type) + "_" + std::to_string(h) +
                                  "x" + std::to_string(v)
                            : name;
  switch (type) {
    case ModelType::kSingle:
      break;  // S = T = I, implicit

    case ModelType::kHadamard: {
      Require(((n + 1) & n) == 0 || (IsPrime(n) && n % 4 == 3), "model",
              "Hadamard needs an S-matrix order (2^k - 1, or a prime = 3 mod "
              "4) of lights; " +
                  std::to_string(n) + " is not one");
      model.multiplex = HadamardS(n);
      // S^-1 = 2/(n+1) (2 S^T - J) for an S-matrix.
      model.demultiplex =
          (2.0f / (n + 1)) *
          (2.0f * model.multiplex.transpose() - Eigen::MatrixXf::Ones(n, n));
      break;
    }
    default: {
      Require(n >= 2, "model", "coded models need at least 2 lights");
      const int m = CodedBitCount(type, h, v);
      Require(m <= 62, "model", "too many lights");
      Eigen::MatrixXf s(m, n);
      for (int l = 0; l < n; ++l) {
        const uint64_t code = CodeOfLight(type, h, v, l);
        for (int j = 0; j < m; ++j) s(j, l) = (code >> (m - 1 - j)) & 1;
      }
      if (model.HasComplements()) {
        model.multiplex.resize(2 * m, n);
        model.multiplex << s, Eigen::MatrixXf::Ones(m, n) - s;
      } else {
        model.multiplex = s;
      }
      model.demultiplex =
          DemultiplexClosedForm(model.multiplex.cast<double>()).cast<float>();
    }
  }
  model.Check();
  return model;
}

CodeBook::CodeBook(const Model& model) {
  MESO_CHECK(model.IsCoded());
  bits_ = model.num_code_bits();
  const int n = model.num_lights();
  std::vector<uint64_t> codes(n);
  for (int l = 0; l < n; ++l) {
    uint64_t code = 0;
    for (int j = 0; j < bits_; ++j)
      code = (code << 1) | (model.multiplex(j, l) > 0.5f ? 1u : 0u);
    codes[l] = code;
  }
  if (bits_ <= 24) {
    table_.assign(std::size_t{1} << bits_, -1);
    for (int l = 0; l < n; ++l) {
      Require(table_[codes[l]] < 0, "model", "two lights share a code word");
      table_[codes[l]] = l;
    }
  } else {
    for (int l = 0; l < n; ++l) sorted_.push_back({codes[l], l});
    std::sort(sorted_.begin(), sorted_.end());
    for (std::size_t i = 1; i < sorted_.size(); ++i)
      Require(sorted_[i].first != sorted_[i - 1].first, "model",
              "two lights share a code word");
  }
}

int CodeBook::Lookup(uint64_t code) const {
  if (!table_.empty()) return code < table_.size() ? table_[code] : -1;
  auto it = std::lower_bound(sorted_.begin(), sorted_.end(),
                             std::pair<uint64_t, int32_t>{code, -1});
  return it != sorted_.end() && it->first == code ? it->second : -1;
}

Material ParseMaterial(const std::string& name, const std::string& where) {
  if (name == "mirror") return Material::kMirror;
  if (name == "metal") return Material::kMetal;
  for (const char* d :
       {"dielectric", "plastic", "paint", "lacquer", "tape", "leather", "skin"})
    if (name == d) return Material::kDielectric;
  throw InputError(where + ": unknown material '" + name +
                   "': use mirror, metal or dielectric (plastic, paint, "
                   "lacquer, tape, leather, skin)");
}

ModelRecommendation RecommendedModel(Material material) {
  ModelRecommendation r;
  switch (material) {
    case Material::kMirror:
      r.periods = {4096, 256, 32};
      r.why =
          "sub-pixel screen positions; 0.006 deg on a path-traced flat "
          "mirror";
      break;
    case Material::kMetal:
      r.periods = {4096, 256, 32};
      r.why =
          "the fine period a glossy lobe washes out is left out; 0.020 deg "
          "on path-traced metal of roughness 0.1";
      break;
    case Material::kDielectric:
      r.periods = {4096, 1024, 256, 64};
      r.why =
          "periods a factor 4 apart place each other once the diffuse "
          "light is removed; 0.061 deg over 100 % of a path-traced flat "
          "plastic";
      break;
  }
  return r;
}

}  // namespace mesoscan
