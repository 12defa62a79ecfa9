#include "mesoscan/recovery/diffuse_removal.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <optional>

#include "mesoscan/decoding/phase_axis.h"
#include "mesoscan/illumination/patterns.h"
#include "mesoscan/illumination/phase_shift.h"
#include "mesoscan/illumination/screen_light.h"
#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/fast_math.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {
namespace {

// The pattern sets whose contrast shows the specular level: complement
// pairs (pattern, complement) or N-step periods (their steps).
struct Group {
  std::vector<int> patterns;  // a pair, or a period's steps
  // Screen-wide: a period of half the desktop or more, or stripes of a
  // quarter of the screens or wider (at most two edges along the code's
  // lights). Any lobe is much narrower, so the highlight keeps its full
  // contrast; finer patterns fade under a wide lobe, which would pass for
  // diffuse light in the coarse estimate.
  bool screen_wide = false;
  int axis = 0, period = 0;  // a period's axis and index in it
};

// Edges of a light-grid pattern along the lights' columns (first row) and
// rows (first column).
int StripeEdges(const Model& model, int pattern) {
  const int h = model.horizontal_lights, v = model.vertical_lights;
  int edges = 0;
  for (int c = 1; c < h; ++c)
    edges += model.Weight(pattern, c) != model.Weight(pattern, c - 1);
  for (int r = 1; r < v; ++r)
    edges += model.Weight(pattern, r * h) != model.Weight(pattern, (r - 1) * h);
  return edges;
}

// Per node of the prediction grid and pattern j: the diffuse light of
// pattern j at the node's base-plane point, as a share of the all-on
// pattern's (the white frame's); the base plane's normal.
class Shares {
 public:
  Shares(const DiffuseBasis& basis, const Eigen::Vector3f& normal,
         int reference)
      : m_(basis.images()),
        step_(basis.step()),
        gw_(basis.grid_width()),
        gh_(basis.grid_height()),
        grid_(static_cast<std::size_t>(gw_) * gh_ * m_, 0.f) {
    for (int gy = 0; gy < gh_; ++gy)
      for (int gx = 0; gx < gw_; ++gx) {
        const float on = normal.dot(basis.Node(gx, gy, reference));
        if (!(on > 0)) continue;
        float* out = &grid_[(static_cast<std::size_t>(gy) * gw_ + gx) * m_];
        for (int j = 0; j < m_; ++j)
          out[j] = std::max(0.f, normal.dot(basis.Node(gx, gy, j))) / on;
      }
  }
  // All m shares at pixel (x, y), bilinear between nodes.
  void At(int x, int y, float* out) const {
    const int gx = x / step_, gy = y / step_;
    const float fx = float(x - gx * step_) / step_,
                fy = float(y - gy * step_) / step_;
    const float* a = Node(gx, gy);
    const float* b = Node(gx + 1, gy);
    const float* c = Node(gx, gy + 1);
    const float* d = Node(gx + 1, gy + 1);
    const float wa = (1 - fx) * (1 - fy), wb = fx * (1 - fy),
                wc = (1 - fx) * fy, wd = fx * fy;
    for (int j = 0; j < m_; ++j)
      out[j] = wa * a[j] + wb * b[j] + wc * c[j] + wd * d[j];
  }

 private:
  const float* Node(int gx, int gy) const {
    gx = std::min(gx, gw_ - 1);
    gy = std::min(gy, gh_ - 1);
    return &grid_[(static_cast<std::size_t>(gy) * gw_ + gx) * m_];
  }
  int m_, step_, gw_, gh_;
  std::vector<float> grid_;
};

// A camera value: v rounded (halves up) and clamped to 0 .. 65535.
inline uint16_t ToCameraValue(double v) {
  return static_cast<uint16_t>(std::clamp(v, 0.0, 65535.0) + 0.5);
}

// Contrast of a group's values v: a pair's |a - c|; a period's N-step
// amplitude as a full swing, 4 |sum v_k e^(i d_k)| / N (`cos_d`, `sin_d`:
// e^(i d_k) of the N steps).
double Contrast(const std::vector<int>& group, const std::vector<double>& cos_d,
                const std::vector<double>& sin_d, const float* v) {
  if (group.size() == 2) return std::abs(v[group[0]] - v[group[1]]);
  const int n = static_cast<int>(group.size());
  double c = 0, s = 0;
  for (int k = 0; k < n; ++k) {
    c += v[group[k]] * cos_d[k];
    s += v[group[k]] * sin_d[k];
  }
  return 4 * std::sqrt(c * c + s * s) / n;
}

// The diffuse level D (camera units) that a coarse group's values v imply:
// their contrast once D times the predicted shares g (of the reference
// `ref`) are taken out must be the specular level's, full_contrast times
// (level - D). A pair's sign is unknown: both roots are tried, and a pair
// whose two roots both fit says nothing. -1: no root in [0, level].
double CoarseDiffuse(const std::vector<int>& group,
                     const std::vector<double>& cos_d,
                     const std::vector<double>& sin_d, const float* v,
                     const float* g, double ref, double level,
                     double full_contrast) {
  if (group.size() == 2) {
    const double d = v[group[0]] - v[group[1]];
    const double dg = (g[group[0]] - g[group[1]]) / ref;
    int roots = 0;
    double root = -1;
    for (const double sign : {1.0, -1.0}) {
      // sign (d - D dg) = level - D.
      const double denom = 1 - sign * dg;
      if (!(std::abs(denom) > 1e-6)) continue;
      const double r = (level - sign * d) / denom;
      if (r >= 0 && r <= level) {
        ++roots;
        root = r;
      }
    }
    return roots == 1 ? root : -1;
  }
  const int n = static_cast<int>(group.size());
  double zc = 0, zs = 0, gc = 0, gs = 0;
  for (int k = 0; k < n; ++k) {
    zc += v[group[k]] * cos_d[k];
    zs += v[group[k]] * sin_d[k];
    gc += g[group[k]] / ref * cos_d[k];
    gs += g[group[k]] / ref * sin_d[k];
  }
  // h(D) = 4 |z - D g| / n - full_contrast (level - D) is convex, h(level)
  // >= 0: with h(0) < 0 it has one root in (0, level], where |z - D g|^2 =
  // a^2 (level - D)^2 (a = full_contrast n / 4), a quadratic
  // A D^2 - 2 B D + C = 0.
  const double a2 = (full_contrast * n / 4) * (full_contrast * n / 4);
  const double zz = zc * zc + zs * zs, gg = gc * gc + gs * gs,
               zg = zc * gc + zs * gs;
  if (zz >= a2 * level * level) return 0;  // h(0) >= 0
  const double qa = gg - a2, qb = zg - a2 * level, qc = zz - a2 * level * level;
  double roots[2];
  int count = 0;
  if (std::abs(qa) <= 1e-12 * (gg + a2)) {
    if (qb != 0) roots[count++] = qc / (2 * qb);
  } else {
    const double disc = std::max(0.0, qb * qb - qa * qc);
    // The stable pair: q / A and C / q.
    const double q = qb + std::copysign(std::sqrt(disc), qb);
    roots[count++] = q / qa;
    if (q != 0) roots[count++] = qc / q;
  }
  // The root on the interval (the other one, where |z - D g| = -a (level -
  // D), lies beyond level); to rounding, the interval's ends count.
  const double tolerance = 1e-9 * level;
  double root = -1;
  for (int i = 0; i < count; ++i)
    if (roots[i] >= -tolerance && roots[i] <= level + tolerance &&
        (root < 0 || roots[i] < root))
      root = std::clamp(roots[i], 0.0, level);
  return root;
}

// Phase models: the periods that light the screens' halves differently see
// the diffuse light of a point with this pixel's albedo x normal g, not the
// base plane's. g is fitted to them at the screen position that the photos
// minus g's prediction unwrap to, alternately: a screen-wide period's phasor
// is the highlight's (full contrast at that position's phase, the white
// level minus g's diffuse level) plus g's diffuse phasor; a finer period
// fixes only the phase (a lobe may fade it). One per thread.
class PhaseDiffuseFit {
 public:
  PhaseDiffuseFit(const Model& model, const Setup& setup,
                  const std::vector<PhaseAxisOnDesktop>& axes,
                  const std::vector<Group>& groups,
                  const std::vector<double>& cos_d,
                  const std::vector<double>& sin_d, double full_contrast,
                  double quiet)
      : setup_(setup),
        groups_(groups),
        axes_(axes),
        cos_d_(cos_d),
        sin_d_(sin_d),
        steps_(model.phase.steps),
        unit_(model.phase.steps / 4.0 * full_contrast),
        quiet_(quiet) {
    const int n = static_cast<int>(groups.size());
    for (const Group& g : groups) {
      const PhaseAxisOnDesktop& axis = axes[g.axis];
      period_.push_back(axis.periods[g.period]);
      origin_.push_back(axis.FoldedOrigin(g.period));
      per_radian_.push_back(axis.PixelsPerRadian(g.period));
    }
    for (int a = 0; a < 2; ++a) {
      plans_.emplace_back(axes[a]);
      for (int i = 0; i < n; ++i)
        if (groups[i].axis == a) order_[a].push_back(i);
      std::sort(order_[a].begin(), order_[a].end(),
                [&](int l, int r) { return period_[l] > period_[r]; });
    }
    zc_.resize(n);
    zs_.resize(n);
    gc_.resize(n);
    gs_.resize(n);
    w_.resize(n);
    r_.resize(n);
    cu_.resize(n);
    su_.resize(n);
    turn_c_.resize(n);
    turn_s_.resize(n);
    active_.resize(n);
  }

  // Do the pixel's periods agree once `diffuse` (each photo's predicted
  // diffuse light, the base plane's) is taken out? The level test does not
  // see a prediction wrong in how it spreads over the screens (a facet
  // tilted toward one of two), which shifts the screen-wide phases alone.
  // True for an axis without a screen-wide period (its search is the
  // decoder's).
  bool PredictionUnwraps(const float* v, const float* diffuse, double scale) {
    for (std::size_t i = 0; i < groups_.size(); ++i) {
      const std::vector<int>& pats = groups_[i].patterns;
      double c = 0, s = 0;
      for (int k = 0; k < steps_; ++k) {
        const double d = v[pats[k]] - scale * diffuse[pats[k]];
        c += d * cos_d_[k];
        s += d * sin_d_[k];
      }
      w_[i] =
          axes_[groups_[i].axis].Wrapped(groups_[i].period, FastAtan2(s, c));
      r_[i] = c * c + s * s;
    }
    double position = 0;
    for (int a = 0; a < 2; ++a)
      if (period_[order_[a].front()] >= axes_[a].extent &&
          !Unwrap(a, &position))
        return false;
    return true;
  }

  // `v`: the pixel's m photos, `basis`: its m + 1 diffuse vectors (white
  // last; DiffuseBasis::AllAt), `normal`: the base plane's; `gv` in: the base
  // plane's g, out: the fit. False when the position does not unwrap (its
  // periods disagree).
  bool Fit(const float* v, const float* basis, int m,
           const Eigen::Vector3d& normal, double level, Eigen::Vector3d* gv) {
    const int n = static_cast<int>(groups_.size());
    auto vector = [&](int j) {
      return Eigen::Vector3d(basis[3 * j], basis[3 * j + 1], basis[3 * j + 2]);
    };
    d_white_ = vector(m);
    const double on_plane = normal.dot(d_white_);
    for (int i = 0; i < n; ++i) {
      const std::vector<int>& pats = groups_[i].patterns;
      zc_[i] = zs_[i] = 0;
      gc_[i].setZero();
      gs_[i].setZero();
      for (int k = 0; k < steps_; ++k) {
        zc_[i] += v[pats[k]] * cos_d_[k];
        zs_[i] += v[pats[k]] * sin_d_[k];
        const Eigen::Vector3d d = vector(pats[k]);
        gc_[i] += d * cos_d_[k];
        gs_[i] += d * sin_d_[k];
      }
      // Diffuse contrast on the base plane, as a share of its white level.
      const double nc = normal.dot(gc_[i]), ns = normal.dot(gs_[i]),
                   floor = quiet_ * steps_ / 4.0 * on_plane;
      active_[i] = nc * nc + ns * ns > floor * floor;
    }
    first_position_[0] = first_position_[1] =
        std::numeric_limits<double>::quiet_NaN();
    bool unwrapped = false;
    const Eigen::Vector3d base = *gv;
    double last[2] = {0, 0};
    for (int it = 0; it < 3; ++it) {
      const double specular = level - gv->dot(d_white_);
      if (!(specular > 0)) break;
      for (int i = 0; i < n; ++i) {
        const double c = zc_[i] - gv->dot(gc_[i]), s = zs_[i] - gv->dot(gs_[i]);
        w_[i] =
            axes_[groups_[i].axis].Wrapped(groups_[i].period, FastAtan2(s, c));
        r_[i] = c * c + s * s;
      }
      double position[2];
      if (!Unwrap(0, &position[0]) || !Unwrap(1, &position[1])) break;
      if (it == 0) {
        first_position_[0] = position[0];
        first_position_[1] = position[1];
      }
      unwrapped = true;
      Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
      Eigen::Vector3d atb = Eigen::Vector3d::Zero();
      auto add = [&](const Eigen::Vector3d& row, double rhs) {
        ata += row * row.transpose();
        atb += row * rhs;
      };
      for (int i = 0; i < n; ++i) {
        if (!active_[i]) continue;
        const double phase =
            (position[groups_[i].axis] - origin_[i]) / per_radian_[i];
        const double cu = std::cos(phase), su = std::sin(phase);
        if (groups_[i].screen_wide) {
          // z - unit level u = g . (G - unit D_white u), u = e^(i phase).
          add(gc_[i] - unit_ * cu * d_white_, zc_[i] - unit_ * level * cu);
          add(gs_[i] - unit_ * su * d_white_, zs_[i] - unit_ * level * su);
        } else {
          // Im(conj(u) z) = g . Im(conj(u) G).
          add(cu * gs_[i] - su * gc_[i], cu * zs_[i] - su * zc_[i]);
        }
      }
      // A weak pull toward the base plane's g, for pixels whose rows leave
      // it undetermined.
      const double prior = 0.001 * d_white_.squaredNorm() * unit_ * unit_;
      ata += prior * Eigen::Matrix3d::Identity();
      atb += prior * base;
      const Eigen::Vector3d next = ata.inverse() * atb;
      if (!next.allFinite()) break;
      *gv = next;
      // The same position again would give the same fit.
      if (it > 0 && position[0] == last[0] && position[1] == last[1]) break;
      last[0] = position[0];
      last[1] = position[1];
    }
    return unwrapped;
  }

  // When the position does not unwrap from the base plane's prediction (a
  // tilted facet): it is searched where each axis's finest period puts it,
  // and g taken as albedo x the mirror normal of that position (at the
  // pixel's base-plane point): the albedo and position that explain the
  // phasors best (alternately along x and y). Call after Fit (its phasors).
  bool Search(const Eigen::Vector3d& x_in_camera, double level,
              Eigen::Vector3d* gv) {
    const int n = static_cast<int>(groups_.size());
    const Eigen::Vector3d view = -x_in_camera.normalized();
    // Each axis's candidates: every place its finest period allows (the
    // coarser ones' phases are what the wrong prediction shifted).
    double start[2], step[2];
    int counts[2];
    for (int a = 0; a < 2; ++a) {
      const int finest = order_[a].back();
      step[a] = period_[finest];
      start[a] = w_[finest];
      counts[a] = static_cast<int>(std::ceil(axes_[a].extent / step[a]));
    }
    // The residual of the best albedo at position p (`albedo`), or infinity
    // off the desktop; cu_, su_: each group's e^(i phase) there.
    auto residual = [&](const double* p, double* albedo) {
      Eigen::Vector3d screen = Eigen::Vector3d::Zero();
      if (DesktopPointInCamera(setup_, p[0], p[1], &screen) < 0)
        return std::numeric_limits<double>::infinity();
      const Eigen::Vector3d normal =
          ((screen - x_in_camera).normalized() + view).normalized();
      const double nw = normal.dot(d_white_);
      double aa = 0, ab = 0, bb = 0;
      for (int i = 0; i < n; ++i) {
        const double cu = cu_[i], su = su_[i];
        const double nc = normal.dot(gc_[i]), ns = normal.dot(gs_[i]);
        if (groups_[i].screen_wide) {
          const double a1 = nc - unit_ * cu * nw,
                       b1 = zc_[i] - unit_ * level * cu;
          const double a2 = ns - unit_ * su * nw,
                       b2 = zs_[i] - unit_ * level * su;
          aa += a1 * a1 + a2 * a2;
          ab += a1 * b1 + a2 * b2;
          bb += b1 * b1 + b2 * b2;
        } else {
          const double a1 = cu * ns - su * nc, b1 = cu * zs_[i] - su * zc_[i];
          aa += a1 * a1;
          ab += a1 * b1;
          bb += b1 * b1;
        }
      }
      const double alpha =
          std::clamp(aa > 0 ? ab / aa : 0, 0.0, nw > 0 ? level / nw : 0.0);
      *albedo = alpha;
      return bb - 2 * alpha * ab + alpha * alpha * aa;
    };
    // y starts where the base plane's prediction put it, else mid-desktop.
    double p[2] = {start[0], start[1] + step[1] * (counts[1] / 2)};
    if (std::isfinite(first_position_[1])) p[1] = first_position_[1];
    double best = std::numeric_limits<double>::infinity(), best_albedo = 0;
    for (int round = 0; round < 2; ++round)
      for (int a = 0; a < 2; ++a) {
        // The phases at the first candidate; each step along axis a turns
        // that axis's groups by a fixed angle.
        for (int i = 0; i < n; ++i) {
          const int axis = groups_[i].axis;
          const double phase =
              ((axis == a ? start[a] : p[axis]) - origin_[i]) / per_radian_[i];
          cu_[i] = std::cos(phase);
          su_[i] = std::sin(phase);
          turn_c_[i] = axis == a ? std::cos(step[a] / per_radian_[i]) : 1;
          turn_s_[i] = axis == a ? std::sin(step[a] / per_radian_[i]) : 0;
        }
        double keep = p[a];
        for (int k = 0; k < counts[a]; ++k) {
          p[a] = start[a] + k * step[a];
          double albedo = 0;
          const double r = residual(p, &albedo);
          if (r < best) {
            best = r;
            keep = p[a];
            best_albedo = albedo;
          }
          for (int i = 0; i < n; ++i) {
            const double c = cu_[i] * turn_c_[i] - su_[i] * turn_s_[i];
            su_[i] = su_[i] * turn_c_[i] + cu_[i] * turn_s_[i];
            cu_[i] = c;
          }
        }
        p[a] = keep;
      }
    if (!std::isfinite(best) || !(best_albedo > 0)) return false;
    Eigen::Vector3d screen = Eigen::Vector3d::Zero();
    if (DesktopPointInCamera(setup_, p[0], p[1], &screen) < 0) return false;
    *gv =
        best_albedo * ((screen - x_in_camera).normalized() + view).normalized();
    return true;
  }

 private:
  // The decoder's search over candidates, for an axis whose coarsest period
  // does not span the desktop (no diffuse-light test: what this removes).
  bool Decode(int a, double* position) {
    double w[kMaxPhasePeriods], r[kMaxPhasePeriods], best = 0;
    int f = 0;
    for (std::size_t i = 0; i < groups_.size(); ++i)
      if (groups_[i].axis == a) best = std::max(best, r_[i]);
    for (std::size_t i = 0; i < groups_.size(); ++i)
      if (groups_[i].axis == a) {
        w[f] = w_[i];
        r[f++] = best > 0 ? std::sqrt(r_[i] / best) : 0;
      }
    PixelLevels levels;
    levels.level = 1;
    PhaseDecodeOptions options;
    options.min_coarse_contrast = 0;
    options.noise_factor = 0;
    *position =
        DecodeAxis(plans_[a], w, r, levels, options, &consistent_).position;
    return std::isfinite(*position);
  }
  // Axis a's position from its periods' wrapped positions w_ and squared
  // amplitudes r_, coarse to fine, each period placing the next; periods
  // fainter than a fifth of the best (a lobe faded them) are left out.
  // False when a period disagrees by more than 0.15 of itself; an axis
  // whose coarsest period does not span the desktop goes to Decode.
  bool Unwrap(int a, double* position) {
    double best = 0;
    for (int i : order_[a]) best = std::max(best, r_[i]);
    double p = std::numeric_limits<double>::quiet_NaN();
    for (int i : order_[a]) {
      if (r_[i] < 0.04 * best) continue;  // amplitude below 0.2 of the best
      if (!std::isfinite(p)) {
        if (period_[i] < axes_[a].extent) return Decode(a, position);
        p = w_[i];
        continue;
      }
      const double turns = (p - w_[i]) / period_[i];
      const double k = std::round(turns);
      if (std::abs(turns - k) > 0.15) return false;
      p = w_[i] + k * period_[i];
    }
    *position = p;
    return std::isfinite(p);
  }

  const Setup& setup_;
  const std::vector<Group>& groups_;
  const std::vector<PhaseAxisOnDesktop>& axes_;
  const std::vector<double>& cos_d_;
  const std::vector<double>& sin_d_;
  const int steps_;
  const double unit_;   // a highlight's phasor per unit of specular level
  const double quiet_;  // DiffuseRemovalOptions::quiet
  std::vector<double> period_, origin_, per_radian_;  // per group
  std::vector<int> order_[2];  // each axis's groups, coarse to fine
  std::vector<AxisPlan> plans_;
  std::vector<std::pair<double, double>> consistent_;
  std::vector<double> zc_, zs_, w_, r_;
  std::vector<double> cu_, su_, turn_c_, turn_s_;  // the search's phases
  std::vector<uint8_t> active_;
  std::vector<Eigen::Vector3d> gc_, gs_;
  Eigen::Vector3d d_white_;
  double first_position_[2];  // the base plane's unwrap (NaN: none)
};

// True when the phase patterns' shown values emit light linear in their
// weight (to 2 % of the swing: 8-bit steps), as pre-compensated patterns
// do: the phase fit takes each period's highlight for a sinusoid of the
// screen position. Patterns the decoder linearises by the display's
// response do not.
bool EmitsLinearLight(const Model& model,
                      const std::array<float, 256>& emitted) {
  const double lo = emitted[DisplayValue(model.phase, 0)],
               hi = emitted[DisplayValue(model.phase, 1)];
  if (!(hi > lo)) return false;
  for (int i = 1; i < 8; ++i) {
    const double w = i / 8.0;
    if (std::abs(emitted[DisplayValue(model.phase, w)] - (lo + w * (hi - lo))) >
        0.02 * (hi - lo))
      return false;
  }
  return true;
}

// A quiet period's N-step sums of a pixel's values (vc, vs) and of its
// predicted shares (gc, gs).
struct QuietPhasor {
  double vc, vs, gc, gs;
};

// The largest contrast of the quiet periods `q` once `scale` times the
// predicted shares are taken out of the values (`steps` per period).
double QuietSpecular(const std::vector<QuietPhasor>& q, double scale,
                     int steps) {
  double best = 0;
  for (const QuietPhasor& p : q) {
    const double c = p.vc - scale * p.gc, s = p.vs - scale * p.gs;
    best = std::max(best, c * c + s * s);
  }
  return 4 * std::sqrt(best) / steps;
}

}  // namespace

void DiffuseRemovalOptions::Check() const {
  const std::string w = "diffuse removal options";
  Require(cell_px >= 1, w, "cell size must be >= 1");
  Require(grid >= 2, w, "grid must be >= 2");
  Require(quiet >= 0 && quiet < 1, w, "quiet must be in [0, 1)");
  Require(accuracy >= 0 && accuracy < 1, w, "accuracy must be in [0, 1)");
  Require(dielectric_share >= 0 && dielectric_share <= 1, w,
          "dielectric share must be in [0, 1]");
  Require(lcd_falloff >= 0, w, "LCD falloff must be >= 0");
  Require(consistent < 1, w, "consistent must be below 1");
}

bool RemovesDiffuse(const Model& model) {
  return model.IsPhaseShift() || (model.IsCoded() && model.HasComplements());
}

DiffuseRemovalReport RemoveDiffuse(const Model& model, const Setup& setup,
                                   const std::array<float, 256>& emitted,
                                   const DiffuseRemovalOptions& options,
                                   std::vector<Plane<uint16_t>>* patterns,
                                   PlaneView<const uint16_t> black,
                                   Plane<uint16_t>* white,
                                   PlaneView<const uint8_t> mask) {
  options.Check();
  DiffuseRemovalReport report;
  if (!options.enabled || !RemovesDiffuse(model)) return report;
  const int m = model.num_patterns();
  MESO_CHECK(static_cast<int>(patterns->size()) == m);
  const int w = setup.camera.width, h = setup.camera.height;
  // The level: the all-on pattern against its all-off complement, or white
  // against black.
  int on = -1, off = -1;
  if (!model.IsPhaseShift()) {
    on = model.AllOnRow();
    MESO_CHECK(on >= 0);
    off = on + model.num_code_bits();
  } else if (white->empty()) {
    return report;
  }
  // Groups: complement pairs but the level's, or every period's steps.
  std::vector<Group> groups;
  std::vector<PhaseAxisOnDesktop> axes;
  if (model.IsPhaseShift()) {
    axes = {PhaseAxisOf(model, setup, 0), PhaseAxisOf(model, setup, 1)};
    for (int a = 0; a < 2; ++a)
      for (int f = 0; f < model.phase.NumPeriods(a); ++f) {
        Group g;
        g.axis = a;
        g.period = f;
        for (int s = 0; s < model.phase.steps; ++s)
          g.patterns.push_back(PhasePatternIndex(model, a, f, s));
        g.screen_wide = axes[a].periods[f] >= 0.5 * axes[a].extent;
        groups.push_back(g);
      }
  } else {
    const int k = model.num_code_bits();
    for (int j = 0; j < k; ++j)
      if (j != on) groups.push_back({{j, j + k}, StripeEdges(model, j) <= 2});
  }
  // The prediction: every pattern's emission by screen cell, plus the white
  // frame's (index m) as the reference. The test for a dielectric needs
  // only a coarse grid (16 nodes along the longer side); the removal the
  // full one, nodes at least 8 pixels apart.
  std::vector<std::array<int, 5>> extents;
  const Emitters cells = ScreenCells(setup, options.cell_px, &extents);
  const std::vector<float> emission =
      PatternCellEmission(model, setup, extents, emitted);
  auto step_of = [&](int nodes) {
    return std::max(
        1, static_cast<int>(std::ceil(double(std::max(w, h)) / nodes)));
  };
  const Eigen::Vector3f normal = setup.sample.normal.cast<float>();
  std::optional<Shares> shares;
  shares.emplace(
      DiffuseBasis(setup, cells, emission, m + 1,
                   step_of(std::min(16, options.grid)), options.lcd_falloff),
      normal, m);
  std::vector<double> cos_d, sin_d;
  if (model.IsPhaseShift())
    for (int k = 0; k < model.phase.steps; ++k) {
      cos_d.push_back(std::cos(2 * M_PI * k / model.phase.steps));
      sin_d.push_back(std::sin(2 * M_PI * k / model.phase.steps));
    }
  // A highlight's contrast under a period much wider than its lobe, as a
  // share of its white level (below 1 when the values span less than the
  // full range).
  const double full_contrast =
      model.IsPhaseShift() ? model.phase.FullContrast() : 1.0;
  std::vector<Plane<uint16_t>>& photos = *patterns;
  // A pixel's level (white minus black), its diffuse level from the quiet
  // groups (the white level minus their largest contrast; the whole level
  // without quiet groups) and from the screen-wide ones (-1: none tells); false
  // for a pixel without a level or a prediction. `v`: the pixel's m values;
  // `g` gets its shares, `diffuse_contrast` (optional) each group's
  // predicted diffuse contrast from them.
  auto estimate = [&](int x, int y, float* g, const float* v, double* level,
                      double* quiet_diffuse, double* coarse_diffuse,
                      std::vector<QuietPhasor>* quiet_phasors = nullptr,
                      double* diffuse_contrast = nullptr) {
    const double hi = on >= 0 ? photos[on](x, y) : (*white)(x, y);
    const double lo =
        on >= 0 ? photos[off](x, y) : (black.empty() ? 0.0 : black(x, y));
    *level = hi - lo;
    if (!(*level > 0)) return false;
    shares->At(x, y, g);
    const float ref = on >= 0 ? g[on] : g[m];
    if (!(ref > 0)) return false;
    double specular = -1, coarse = -1;
    if (quiet_phasors) quiet_phasors->clear();
    for (std::size_t i = 0; i < groups.size(); ++i) {
      const Group& group = groups[i];
      const double contrast = Contrast(group.patterns, cos_d, sin_d, g);
      if (diffuse_contrast) diffuse_contrast[i] = contrast;
      if (contrast <= options.quiet * ref) {
        if (quiet_phasors && group.patterns.size() > 2) {
          // The period's sums, kept; its contrast from them (as Contrast).
          const int n = static_cast<int>(group.patterns.size());
          QuietPhasor q{0, 0, 0, 0};
          for (int k = 0; k < n; ++k) {
            const int j = group.patterns[k];
            q.vc += v[j] * cos_d[k];
            q.vs += v[j] * sin_d[k];
            q.gc += g[j] * cos_d[k];
            q.gs += g[j] * sin_d[k];
          }
          quiet_phasors->push_back(q);
          specular =
              std::max(specular, 4 * std::sqrt(q.vc * q.vc + q.vs * q.vs) / n);
        } else {
          specular =
              std::max(specular, Contrast(group.patterns, cos_d, sin_d, v));
        }
      } else if (group.screen_wide) {
        const double d = CoarseDiffuse(group.patterns, cos_d, sin_d, v, g, ref,
                                       *level, full_contrast);
        if (d >= 0) coarse = coarse < 0 ? d : std::min(coarse, d);
      }
    }
    *quiet_diffuse = specular < 0 ? *level : std::max(0.0, *level - specular);
    *coarse_diffuse = coarse;
    return true;
  };
  // Is the capture a dielectric's? The screen-wide groups' estimate, over a
  // lattice of pixels: a highlight that fades under fine patterns (a wide
  // lobe, a blurred footprint) looks like diffuse light to the quiet
  // groups, not to the coarse ones. Models with no coarse pattern (XOR
  // codes, micro periods) show every pixel the diffuse light of about half
  // the screen: nothing to remove.
  {
    const int lattice =
        std::max(1, static_cast<int>(std::sqrt(double(w) * h / 20000.0)));
    std::vector<float> g(m + 1), v(m), coarse_shares;
    for (int y = lattice / 2; y < h; y += lattice)
      for (int x = lattice / 2; x < w; x += lattice) {
        if (!mask.empty() && !mask(x, y)) continue;
        for (int j = 0; j < m; ++j) v[j] = photos[j](x, y);
        double level, quiet_diffuse, coarse_diffuse;
        if (!estimate(x, y, g.data(), v.data(), &level, &quiet_diffuse,
                      &coarse_diffuse))
          continue;
        if (coarse_diffuse >= 0)
          coarse_shares.push_back(static_cast<float>(coarse_diffuse / level));
      }
    if (coarse_shares.empty()) return report;
    std::nth_element(coarse_shares.begin(),
                     coarse_shares.begin() + coarse_shares.size() / 2,
                     coarse_shares.end());
    report.diffuse_share = coarse_shares[coarse_shares.size() / 2];
    if (report.diffuse_share < options.dielectric_share) return report;
  }
  const DiffuseBasis full(setup, cells, emission, m + 1,
                          std::max(8, step_of(options.grid)),
                          options.lcd_falloff);
  shares.emplace(full, normal, m);
  report.applied = true;
  // Complement codes: the bits whose patterns light the screens' halves
  // differently see the diffuse light of a point whose normal and albedo
  // are this pixel's, not the base plane's. Fitted to them (a vector g =
  // albedo x normal, DiffuseBasis's linear form), with the signs the bits
  // then take, from the base plane's prediction.
  std::vector<int> coarse_bits;
  if (on >= 0 && options.fit_normal)
    for (const Group& group : groups) coarse_bits.push_back(group.patterns[0]);
  const int k_bits = on >= 0 ? model.num_code_bits() : 0;
  const Eigen::Vector3d normal_d = normal.cast<double>();
  // A refused pixel gets no level: its all-on pattern (or white) as dark as
  // its all-off one (or black).
  // `out`: the pixel's m values as they will be written.
  auto refuse = [&](int x, int y, uint16_t* out) {
    if (on >= 0)
      out[on] = out[off];
    else
      (*white)(x, y) = black.empty() ? 0 : black(x, y);
  };
  const bool linear_light = on < 0 && EmitsLinearLight(model, emitted);
  // Each phase group's period and the next finer one of its axis (0: none),
  // desktop pixels: how far a shift of its phase may move it.
  std::vector<double> period_px(groups.size(), 0), finer_px(groups.size(), 0);
  if (on < 0)
    for (std::size_t i = 0; i < groups.size(); ++i) {
      const std::vector<double>& periods = axes[groups[i].axis].periods;
      period_px[i] = periods[groups[i].period];
      for (double p : periods)
        if (p < period_px[i]) finer_px[i] = std::max(finer_px[i], p);
    }
  // Does the highlight left under the larger of a pixel's two diffuse
  // estimates (the quiet groups'; the screen-wide periods' or the fit's, -1:
  // none) clear the diffuse level's uncertainty? For phase models whose
  // highlight is a sinusoid (pre-compensated patterns) that is the
  // estimates' disagreement (at least `consistent` of the level: what
  // counts as agreeing), and it must not move any period's phase (its
  // predicted diffuse contrast, `estimate`'s `diffuse_contrast`, of the white
  // diffuse level `g_white`, against the highlight's) by more than a
  // quarter of the next finer period: half the way to placing it a period
  // off. Light-grid codes and linearised patterns (whose quiet contrast is
  // not the highlight's level): `accuracy` of the diffuse level.
  auto clears = [&](const double* diffuse_contrast, double g_white,
                    double level, double quiet_diffuse, double other) {
    const double most = std::max(quiet_diffuse, other);
    const double specular = level - most;
    if (on >= 0 || other < 0 || !linear_light)
      return specular >= options.accuracy * most;
    const double uncertainty =
        std::max(std::abs(quiet_diffuse - other),
                 std::max(0.0, options.consistent) * level);
    if (!(specular >= uncertainty)) return false;
    for (std::size_t i = 0; i < groups.size(); ++i) {
      if (!(finer_px[i] > 0)) continue;
      const double phase = uncertainty * diffuse_contrast[i] /
                           (g_white * specular * full_contrast);
      if (phase * period_px[i] / (2 * M_PI) > 0.25 * finer_px[i]) return false;
    }
    return true;
  };
  std::vector<long> lit(h, 0), refused(h, 0), own(h, 0);
  ParallelFor(0, h, [&](long y0, long y1) {
    std::vector<float> g(m + 1);
    std::vector<double> diffuse_contrast(groups.size());
    std::vector<Eigen::Vector3d> basis_at(m + 1);
    std::vector<float> basis_row(3 * (m + 1));
    std::vector<QuietPhasor> quiet_phasors;
    std::optional<PhaseDiffuseFit> phase_fit;
    if (on < 0 && options.fit_normal && linear_light)
      phase_fit.emplace(model, setup, axes, groups, cos_d, sin_d, full_contrast,
                        options.quiet);
    // A row of every photo, pixel-major (x * m + j), as read and as it will
    // be written: each photo's row is then read and written in one sweep.
    std::vector<float> values(static_cast<std::size_t>(w) * m);
    std::vector<uint16_t> written(values.size());
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      for (int j = 0; j < m; ++j) {
        const uint16_t* row = photos[j].Row(y);
        for (int x = 0; x < w; ++x) {
          values[static_cast<std::size_t>(x) * m + j] = row[x];
          written[static_cast<std::size_t>(x) * m + j] = row[x];
        }
      }
      for (int x = 0; x < w; ++x) {
        if (!mask.empty() && !mask(x, y)) continue;
        const float* v = &values[static_cast<std::size_t>(x) * m];
        uint16_t* out = &written[static_cast<std::size_t>(x) * m];
        double level, diffuse, coarse_diffuse;
        if (!estimate(x, y, g.data(), v, &level, &diffuse, &coarse_diffuse,
                      phase_fit ? &quiet_phasors : nullptr,
                      diffuse_contrast.data()))
          continue;
        ++lit[y];
        // The fit where the base plane's prediction does not explain the
        // pixel: the screen-wide periods' diffuse level, taken out of the
        // quiet periods too, leaves them a highlight of another level, or
        // the prediction taken out leaves periods that disagree.
        // (A pixel whose quiet periods show no highlight is refused
        // whatever the fit gives.)
        const bool may_fit = phase_fit && diffuse > 0 && level > diffuse;
        const bool level_consistent =
            may_fit && coarse_diffuse >= 0 &&
            std::abs(QuietSpecular(quiet_phasors, coarse_diffuse / g[m],
                                   model.phase.steps) /
                         full_contrast -
                     (level - coarse_diffuse)) <= options.consistent * level;
        if (may_fit &&
            (!level_consistent ||
             (options.unwrap_test &&
              !phase_fit->PredictionUnwraps(v, g.data(), diffuse / g[m])))) {
          full.AllAt(x, y, basis_row.data());
          const float* d_j = basis_row.data();
          const double on_plane = normal_d.dot(
              Eigen::Vector3f(d_j[3 * m], d_j[3 * m + 1], d_j[3 * m + 2])
                  .cast<double>());
          Eigen::Vector3d gv =
              diffuse / on_plane * normal_d;  // the base plane's
          bool fitted =
              on_plane > 0 && phase_fit->Fit(v, d_j, m, normal_d, level, &gv);
          if (!fitted && on_plane > 0) {
            const Eigen::Vector3d ray = setup.camera.PixelRay(x, y);
            const std::optional<double> t = setup.RayToSample(ray);
            fitted = t && phase_fit->Search(*t * ray, level, &gv);
          }
          // Refused unless the fit leaves a highlight above the diffuse
          // level's uncertainty; where the level test held, the base
          // plane's prediction is tested instead (below).
          const double fitted_diffuse = gv[0] * d_j[3 * m] +
                                        gv[1] * d_j[3 * m + 1] +
                                        gv[2] * d_j[3 * m + 2];
          const bool fit_clears = fitted && fitted_diffuse > 0 &&
                                  fitted_diffuse < level &&
                                  clears(diffuse_contrast.data(), g[m], level,
                                         diffuse, fitted_diffuse);
          if (fit_clears) {
            ++own[y];
            const float g0 = gv[0], g1 = gv[1], g2 = gv[2];
            for (int j = 0; j < m; ++j)
              out[j] = ToCameraValue(
                  v[j] - std::max(0.f, g0 * d_j[3 * j] + g1 * d_j[3 * j + 1] +
                                           g2 * d_j[3 * j + 2]));
            (*white)(x, y) = ToCameraValue((*white)(x, y) - fitted_diffuse);
            continue;
          }
          if (!level_consistent) {
            ++refused[y];
            refuse(x, y, out);
            continue;
          }
        }
        // Refused unless both estimates leave a highlight above the diffuse
        // level's uncertainty (a matte pixel's quiet patterns can show
        // contrast where its normal is tilted off the base plane's).
        if (!clears(diffuse_contrast.data(), g[m], level, diffuse,
                    coarse_diffuse)) {
          ++refused[y];
          refuse(x, y, out);
          continue;
        }
        if (!(diffuse > 0)) continue;
        const double scale = diffuse / (on >= 0 ? g[on] : g[m]);
        if (!coarse_bits.empty()) {
          for (int j = 0; j < m; ++j)
            basis_at[j] = full.At(x, y, j).cast<double>();
          // The base plane's g, of diffuse level `diffuse` under all-on.
          Eigen::Vector3d gv = diffuse / normal_d.dot(basis_at[on]) * normal_d;
          const Eigen::Vector3d& d_on = basis_at[on];
          for (int it = 0; it < 3; ++it) {
            Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
            Eigen::Vector3d atb = Eigen::Vector3d::Zero();
            int used = 0;
            for (int j : coarse_bits) {
              const Eigen::Vector3d dd = basis_at[j] - basis_at[j + k_bits];
              const double pred = gv.dot(dd);
              if (std::abs(dd.dot(normal_d)) <=
                  options.quiet * d_on.dot(normal_d))
                continue;
              const double d = v[j] - v[j + k_bits];
              const double sign = d - pred >= 0 ? 1 : -1;
              // d - sign level = g . (dd - sign d_on)
              const Eigen::Vector3d row = dd - sign * d_on;
              ata += row * row.transpose();
              atb += row * (d - sign * level);
              ++used;
            }
            if (used < 2) break;
            const double prior = 0.3 * d_on.squaredNorm();
            ata += prior * Eigen::Matrix3d::Identity();
            atb += prior * gv;
            const Eigen::Vector3d next = ata.ldlt().solve(atb);
            if (!next.allFinite()) break;
            gv = next;
          }
          const double fitted = gv.dot(d_on);
          if (!(fitted > 0 && fitted < level)) {
            ++refused[y];
            refuse(x, y, out);
            continue;
          }
          ++own[y];
          for (int j = 0; j < m; ++j)
            out[j] = ToCameraValue(v[j] - std::max(0.0, gv.dot(basis_at[j])));
          continue;
        }
        for (int j = 0; j < m; ++j) out[j] = ToCameraValue(v[j] - scale * g[j]);
        if (on < 0) (*white)(x, y) = ToCameraValue((*white)(x, y) - diffuse);
      }
      for (int j = 0; j < m; ++j) {
        uint16_t* row = photos[j].Row(y);
        for (int x = 0; x < w; ++x)
          row[x] = written[static_cast<std::size_t>(x) * m + j];
      }
    }
  });
  for (int y = 0; y < h; ++y) {
    report.lit += lit[y];
    report.refused += refused[y];
    report.fitted += own[y];
  }
  return report;
}

}  // namespace mesoscan
