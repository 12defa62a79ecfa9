// One-pass pixel codification (thesis 4.3.1, 5.9): every pattern image gives
// each pixel one bit of its light's code word; the code book (built from the
// model's S columns: eq. 4.30 for binary codes, its per-axis counterpart for
// Gray codes) names the light.
#pragma once

#include <cstdint>
#include <vector>

#include "mesoscan/decoding/light_map.h"
#include "mesoscan/illumination/model.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

struct CodifyOptions {
  enum class Rule {
    // Bit = pattern >= half of (all-on + black): the natural decision for a
    // highlight that is either lit or not; with complements: pattern >
    // complement. The default.
    kHalfOfAllOn,
    // The thesis's 5.9 rule: bit = I >= t and I >= h - r, h the pixel's
    // highest intensity over the patterns (without complements only).
    kThesis,
  };
  Rule rule = Rule::kHalfOfAllOn;
  double threshold = 0.02;  // t: a highlight needs all-on - black >= t
                            // (fraction of full scale); thesis rule: I >= t
  double range = 1.0;       // r of the thesis rule
  double min_bit_contrast = 0.0;  // with complements: reject a pixel when some
                                  // |pattern - complement| < this * (on - off)
  // Ambiguous bits (kHalfOfAllOn rule): a bit whose contrast, |pattern -
  // complement| or |2 pattern - on - black|, is below this share of on -
  // black carries no information (a glossy lobe wider than the finest
  // stripes, or the lobe centred on a stripe edge). The decoder then takes
  // every light the ambiguous bits allow and returns their centroid as a
  // continuous position, provided they are compact (see below); 0 = off.
  double ambiguous_contrast = 0.003;
  int max_ambiguous_bits = 4;  // more ambiguous bits: no normal
  // A highlight lights a pixel from one place: most bits are clearly on or
  // off, a few (finer than the lobe) ambiguous. A matte pixel sees the whole
  // screen: its bits differ only by the diffuse difference between halves
  // and stripes, which fades with finer stripes, and by noise; it would
  // decode to a wrong code (matte bumps, 320x240: 47 000 normals off by
  // more than 5 degrees). A pixel needs this share of its bits with a
  // contrast of at least `strong_contrast`; 0 = off. (0.3 of the bits let
  // matte pixels through; 0.5 at contrast 0.3 cost the glossy coin 3 % of
  // its good pixels.)
  double min_strong_share = 0.4;
  double strong_contrast = 0.2;  // |pattern - complement| or |2 pattern -
                                 // on - black| over on - black
  double max_candidate_spread =
      2.0;             // candidates farther than this (in
                       // lights) from their centroid: no normal.
                       // Gray codes pass; binary codes at a stripe
                       // edge (0111 vs 1000) are rejected.
  void Check() const;  // throws InputError
};

// `patterns` in the model's order (16-bit scale); `black` is the all-off
// frame or an empty view (then 0; with complements the all-off complement of
// the MSB pattern serves).
LightMap Codify(const Model& model,
                const std::vector<PlaneView<const uint16_t>>& patterns,
                PlaneView<const uint16_t> black, const CodifyOptions& options);
// The same into `map`, reusing its memory when it already has the size (a
// fresh 13.5 MP map costs about as much in page faults as decoding it).
void Codify(const Model& model,
            const std::vector<PlaneView<const uint16_t>>& patterns,
            PlaneView<const uint16_t> black, const CodifyOptions& options,
            LightMap* map);

}  // namespace mesoscan
