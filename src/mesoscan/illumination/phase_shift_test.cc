#include "mesoscan/illumination/phase_shift.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/illumination/model_io.h"
#include "mesoscan/illumination/patterns.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {
namespace fs = std::filesystem;

TEST(PhaseShiftModelTest, PatternOrderIsAxisPeriodStep) {
  const Model m = CreatePhaseShiftModel({512, 64, 8}, 5);
  EXPECT_EQ(m.num_patterns(), 2 * 3 * 5);
  for (int p = 0; p < m.num_patterns(); ++p) {
    const PhasePattern pp = PhasePatternOf(m, p);
    EXPECT_EQ(PhasePatternIndex(m, pp.axis, pp.period, pp.step), p);
  }
  EXPECT_EQ(PhasePatternOf(m, 16).axis, 1);
  EXPECT_EQ(PhasePatternOf(m, 16).period, 0);
  EXPECT_EQ(PhasePatternOf(m, 16).step, 1);
}

TEST(PhaseShiftModelTest, BadParametersAreInputErrors) {
  EXPECT_THROW(CreatePhaseShiftModel({}, 4), InputError);
  EXPECT_THROW(CreatePhaseShiftModel({64, 2}, 4), InputError);
  EXPECT_THROW(CreatePhaseShiftModel({64}, 2), InputError);
  EXPECT_THROW(CreatePhaseShiftModel({64}, 4, 0.0), InputError);
  EXPECT_THROW(CreatePhaseShiftModel({NAN}, 4), InputError);
  EXPECT_THROW(CreateModel(ModelType::kPhaseShift, 4, 4), InputError);
}

TEST(PhaseShiftModelTest, XmlRoundTripAndBadFiles) {
  const fs::path dir = FreshTempDir("phase_model");
  const Model m = CreatePhaseShiftModel({4096, 250.5, 31}, 6, 2.4, "ps");
  WriteModel(dir / "ps.xml", m);
  const Model back = ReadModel(dir / "ps.xml");
  EXPECT_EQ(back.type, ModelType::kPhaseShift);
  EXPECT_EQ(back.name, "ps");
  EXPECT_EQ(back.phase.periods, m.phase.periods);
  EXPECT_EQ(back.phase.steps, 6);
  EXPECT_DOUBLE_EQ(back.phase.gamma, 2.4);
  auto xml = [](const std::string& periods, int steps, int patterns) {
    return "<multiplexedilluminaton><type>PHASESHIFT</type><periods>" +
           periods + "</periods><steps>" + std::to_string(steps) +
           "</steps><numpatterns>" + std::to_string(patterns) +
           "</numpatterns></multiplexedilluminaton>";
  };
  auto rejected = [&](const std::string& text, const std::string& fragment) {
    WriteTextFile(dir / "bad.xml", text);
    try {
      ReadModel(dir / "bad.xml");
      ADD_FAILURE() << "accepted " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.xml"), std::string::npos);
    }
  };
  rejected(xml("64 8", 4, 15), "numpatterns");
  rejected(xml("64 eight", 4, 16), "eight");
  rejected(xml("64 1", 4, 16), "periods");
  rejected(xml("64", 2, 4), "steps");
  // Seventeen periods: the decoder records the periods that placed a pixel
  // in 16 bits per axis.
  std::string many;
  for (int f = 0; f < 17; ++f) many += std::to_string(64 + f) + " ";
  rejected(xml(many, 3, 2 * 17 * 3), "at most 16 periods");
  rejected(
      "<multiplexedilluminaton><type>PHASESHIFT</type><steps>4</steps>"
      "<numpatterns>8</numpatterns></multiplexedilluminaton>",
      "periods");
}

TEST(PhaseShiftModelTest, PatternImagesAreGammaCompensatedSinusoids) {
  TwoScreenOptions o;
  o.screen_width_px = 200;
  o.screen_height_px = 120;
  const mesoscan::Setup setup = MakeTwoScreenSetup(o);
  const Model m = CreatePhaseShiftModel({400, 37}, 4, 2.2);
  for (int p : {0, 5, 9, 14}) {
    const PhasePattern pp = PhasePatternOf(m, p);
    for (int s = 0; s < 2; ++s) {
      const Plane<uint8_t> image = RenderPatternImage(m, nullptr, setup, p, s);
      for (int y = 0; y < image.height(); y += 7)
        for (int x = 0; x < image.width(); x += 5) {
          const double u =
              pp.axis == 0 ? setup.DesktopOffset(s) + x + 0.5 : y + 0.5;
          const double w =
              0.5 +
              0.5 * std::cos(2 * M_PI *
                             (u / m.phase.periods[pp.period] - pp.step / 4.0));
          // The display emits (v/255)^gamma: within 8-bit quantisation of w.
          const double emitted = std::pow(image(x, y) / 255.0, 2.2);
          const double slope =
              2.2 * std::pow(std::max(w, 1e-3), 1 - 1 / 2.2) / 255;
          EXPECT_NEAR(emitted, w, 0.6 * slope + 1e-3) << x << "," << y;
        }
    }
  }
}

// A model of what another system showed: periods per axis in cycles across
// the desktop, phase origins and directions, a value range, no gamma
// pre-compensation.
Model ShownModel() {
  Model m = CreatePhaseShiftModel({512, 64}, 4, 1.0, "shown");
  m.phase.periods = {0.9, 3.9, 15.9};
  m.phase.periods_y = {0.9, 7.5};
  m.phase.cycles = true;
  m.phase.origin[0] = 0.25;
  m.phase.direction[0] = -1;
  m.phase.origin[1] = 1;
  m.phase.value_min = 50;
  m.phase.value_max = 230;
  m.Check();
  return m;
}

TEST(PhaseShiftModelTest, ModelsOfWhatWasShownRoundTrip) {
  const fs::path dir = FreshTempDir("phase_shown");
  const Model m = ShownModel();
  EXPECT_EQ(m.num_patterns(), (3 + 2) * 4);
  WriteModel(dir / "shown.xml", m);
  const Model back = ReadModel(dir / "shown.xml");
  EXPECT_EQ(back.phase.periods, m.phase.periods);
  EXPECT_EQ(back.phase.periods_y, m.phase.periods_y);
  EXPECT_TRUE(back.phase.cycles);
  EXPECT_DOUBLE_EQ(back.phase.origin[0], 0.25);
  EXPECT_DOUBLE_EQ(back.phase.origin[1], 1);
  EXPECT_EQ(back.phase.direction[0], -1);
  EXPECT_EQ(back.phase.direction[1], 1);
  EXPECT_DOUBLE_EQ(back.phase.value_min, 50);
  EXPECT_DOUBLE_EQ(back.phase.value_max, 230);
  EXPECT_DOUBLE_EQ(back.phase.gamma, 1);
  // Every pattern index maps to its axis's own periods.
  for (int p = 0; p < m.num_patterns(); ++p) {
    const PhasePattern pp = PhasePatternOf(m, p);
    EXPECT_LT(pp.period, m.phase.NumPeriods(pp.axis));
    EXPECT_EQ(PhasePatternIndex(m, pp.axis, pp.period, pp.step), p);
  }
  EXPECT_EQ(PhasePatternOf(m, 12).axis, 1);
}

TEST(PhaseShiftModelTest, BadShownModelsAreRejectedNamingTheFile) {
  const fs::path dir = FreshTempDir("phase_shown_bad");
  WriteModel(dir / "good.xml", ShownModel());
  const std::string good = ReadTextFile(dir / "good.xml");
  auto rejected = [&](const std::string& from, const std::string& to,
                      const std::string& fragment) {
    std::string text = good;
    ASSERT_NE(text.find(from), std::string::npos) << from;
    text.replace(text.find(from), from.size(), to);
    WriteTextFile(dir / "bad.xml", text);
    try {
      ReadModel(dir / "bad.xml");
      ADD_FAILURE() << "accepted " << to;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.xml"), std::string::npos);
    }
  };
  rejected("<direction>-1 1</direction>", "<direction>2 1</direction>",
           "1 or -1");
  rejected("<direction>-1 1</direction>", "<direction>1</direction>",
           "two numbers");
  rejected("<values>50 230</values>", "<values>230 50</values>", "value range");
  rejected("<values>50 230</values>", "<values>0 300</values>", "value range");
  rejected("unit=\"cycles\"", "unit=\"mm\"", "pixels or cycles");
  rejected("<origin>0.25 1</origin>", "<origin>x 1</origin>", "not a number");
  rejected("<periods_y>0.9 7.5</periods_y>", "<periods_y>0.9 -1</periods_y>",
           "positive");
}

TEST(PhaseShiftModelTest, PeriodsInCyclesAndOriginsLandOnTheDesktop) {
  TwoScreenOptions o;
  o.screen_width_px = 200;
  o.screen_height_px = 120;
  const mesoscan::Setup setup = MakeTwoScreenSetup(o);
  const Model m = ShownModel();
  const PhaseAxisOnDesktop x = PhaseAxisOf(m, setup, 0);
  const PhaseAxisOnDesktop y = PhaseAxisOf(m, setup, 1);
  EXPECT_DOUBLE_EQ(x.extent, 400);
  EXPECT_DOUBLE_EQ(x.periods[1], 400 / 3.9);
  EXPECT_DOUBLE_EQ(x.origin, 100);
  EXPECT_DOUBLE_EQ(y.periods[1], 120 / 7.5);
  EXPECT_DOUBLE_EQ(y.origin, 120);
  // The pattern shown at u has the phase Wrapped() turns back into u.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> position(0, 400);
  for (int trial = 0; trial < 100; ++trial) {
    const double u = position(rng);
    for (int f = 0; f < 3; ++f) {
      const double phase =
          2 * M_PI * x.direction * (u - x.origin) / x.periods[f];
      const double wrapped = x.Wrapped(f, phase);
      const double d = std::remainder(wrapped - u, x.periods[f]);
      EXPECT_NEAR(d, 0, 1e-9);
    }
  }
  // Shown values span the range, linear in the weight (gamma 1), under
  // periods much shorter than a screen.
  for (int p : {8, 16}) {
    const Plane<uint8_t> image = RenderPatternImage(m, nullptr, setup, p, 0);
    int lo = 255, hi = 0;
    for (std::size_t i = 0; i < image.size(); ++i) {
      lo = std::min<int>(lo, image.data()[i]);
      hi = std::max<int>(hi, image.data()[i]);
    }
    // Pixel centres miss a 16-px period's extremes by up to half a pixel:
    // 180 (1 - cos(pi / 16)) / 2 = 1.7 values.
    EXPECT_NEAR(lo, 50, 2.5);
    EXPECT_NEAR(hi, 230, 2.5);
  }
  // Too many cycles for the desktop: periods of 2 pixels or less.
  Model fine = m;
  fine.phase.periods = {300};
  EXPECT_THROW(PhaseAxisOf(fine, setup, 0), InputError);
}

TEST(XorCodeTest, CodesRoundTripAndEveryPatternIsFine) {
  for (auto [h, v] : {std::pair{64, 64}, std::pair{32, 8}, std::pair{5, 3}}) {
    const Model m = CreateModel(ModelType::kXorComplements, h, v);
    for (int l = 0; l < m.num_lights(); ++l)
      EXPECT_EQ(LightOfCode(m.type, h, v, CodeOfLight(m.type, h, v, l)), l);
    if (h != 64) continue;
    // Along a row of lights, every column bit but the always-on one changes
    // at least h/8 times (stripes of at most 4 lights... 8 for the XOR-ed
    // ones): no pattern is a coarse half-screen stripe.
    const int bits = m.num_code_bits();
    for (int j = 1; j < bits - 6; ++j) {
      int changes = 0;
      for (int c = 1; c < h; ++c)
        changes += m.multiplex(j, c) != m.multiplex(j, c - 1);
      EXPECT_GE(changes, h / 8 - 1) << "pattern " << j;
    }
  }
}

}  // namespace
}  // namespace mesoscan
