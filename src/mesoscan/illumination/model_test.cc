#include "mesoscan/illumination/model.h"

#include <gtest/gtest.h>

#include <bit>

#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

constexpr ModelType kCodedTypes[] = {
    ModelType::kCoded, ModelType::kCodedComplements, ModelType::kGray,
    ModelType::kGrayComplements};

TEST(ModelTest, ThesisFourLightCodes) {
  // Eq. 4.27 and section 4.3.1: i1 = 111, i2 = 110, i3 = 101, i4 = 100.
  const Model m = CreateModel(ModelType::kCoded, 2, 2);
  Eigen::MatrixXf expected(3, 4);
  expected << 1, 1, 1, 1, 1, 1, 0, 0, 1, 0, 1, 0;
  EXPECT_EQ(m.multiplex, expected);
  for (int l = 0; l < 4; ++l)
    EXPECT_EQ(CodeOfLight(ModelType::kCoded, 2, 2, l), 7u - l);
}

TEST(ModelTest, PatternCounts) {
  EXPECT_EQ(CreateModel(ModelType::kCoded, 64, 64).num_patterns(), 13);
  EXPECT_EQ(CreateModel(ModelType::kCodedComplements, 64, 64).num_patterns(),
            26);
  EXPECT_EQ(CreateModel(ModelType::kGray, 64, 64).num_patterns(), 13);
  EXPECT_EQ(CreateModel(ModelType::kGrayComplements, 64, 64).num_patterns(),
            26);
  EXPECT_EQ(CreateModel(ModelType::kCoded, 5, 3).num_patterns(),
            5);  // 15 lights
  EXPECT_EQ(CreateModel(ModelType::kSingle, 4, 4).num_patterns(), 16);
}

TEST(ModelTest, Eq430AndCodeBookAgreeForAnyLightCount) {
  for (ModelType type : kCodedTypes) {
    for (auto [h, v] : {std::pair{2, 2}, {3, 5}, {8, 8}, {6, 7}, {1, 9}}) {
      const Model m = CreateModel(type, h, v);
      const CodeBook book(m);
      for (int l = 0; l < m.num_lights(); ++l) {
        const uint64_t code = CodeOfLight(type, h, v, l);
        EXPECT_EQ(LightOfCode(type, h, v, code), l);
        EXPECT_EQ(book.Lookup(code), l);
      }
      // Codes that name no light (MSB off, or past N) decode to nothing.
      const int bits = book.bits();
      for (uint64_t code = 0; code < (uint64_t{1} << bits); ++code) {
        const int light = LightOfCode(type, h, v, code);
        EXPECT_EQ(book.Lookup(code), light);
        if (!(code >> (bits - 1))) {
          EXPECT_EQ(light, -1);
        }
      }
    }
  }
}

TEST(ModelTest, GrayNeighboursDifferInOneBit) {
  const int h = 16, v = 8;
  for (int l = 0; l < h * v; ++l) {
    const uint64_t c = CodeOfLight(ModelType::kGray, h, v, l);
    if (l % h + 1 < h)
      EXPECT_EQ(std::popcount(c ^ CodeOfLight(ModelType::kGray, h, v, l + 1)),
                1);
    if (l / h + 1 < v)
      EXPECT_EQ(std::popcount(c ^ CodeOfLight(ModelType::kGray, h, v, l + h)),
                1);
  }
  // Plain binary does not have this property (e.g. 7 -> 8).
  EXPECT_GT(std::popcount(CodeOfLight(ModelType::kCoded, 16, 1, 7) ^
                          CodeOfLight(ModelType::kCoded, 16, 1, 8)),
            1);
}

TEST(ModelTest, HadamardIsAnSMatrixWithExactInverse) {
  for (auto [h, v] : {std::pair{7, 1}, {3, 5}, {11, 1}, {1, 19}, {63, 1}}) {
    const Model m = CreateModel(ModelType::kHadamard, h, v);
    const int n = m.num_lights();
    const Eigen::MatrixXd s = m.multiplex.cast<double>();
    // S S^T = (n+1)/4 (I + J) characterises an S-matrix.
    const Eigen::MatrixXd expected =
        (n + 1) / 4.0 *
        (Eigen::MatrixXd::Identity(n, n) + Eigen::MatrixXd::Ones(n, n));
    EXPECT_LT((s * s.transpose() - expected).norm(), 1e-9) << n;
    EXPECT_LT(
        (m.demultiplex.cast<double>() * s - Eigen::MatrixXd::Identity(n, n))
            .cwiseAbs()
            .maxCoeff(),
        1e-5)
        << n;
  }
  EXPECT_THROW(CreateModel(ModelType::kHadamard, 4, 4), InputError);
  EXPECT_THROW(CreateModel(ModelType::kHadamard, 13, 1),
               InputError);  // 13 = 1 mod 4
}

TEST(ModelTest, ComplementsFollowPrimaries) {
  const Model m = CreateModel(ModelType::kGrayComplements, 4, 4);
  const int k = m.num_code_bits();
  EXPECT_TRUE((m.multiplex.topRows(k) + m.multiplex.bottomRows(k)).isOnes());
  EXPECT_TRUE(m.multiplex.row(0).isOnes());
  EXPECT_TRUE(m.multiplex.row(k).isZero());
}

TEST(ModelTest, CheckRejectsBadMatrices) {
  Model m = CreateModel(ModelType::kCoded, 4, 4);
  m.multiplex(1, 1) = 0.5f;
  EXPECT_THROW(m.Check(), InputError);
  m = CreateModel(ModelType::kCoded, 4, 4);
  m.multiplex(2, 2) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(m.Check(), InputError);
  m = CreateModel(ModelType::kCoded, 4, 4);
  m.multiplex.col(3) = m.multiplex.col(2);  // duplicate code
  EXPECT_THROW(m.Check(), InputError);
  m = CreateModel(ModelType::kCoded, 4, 4);
  m.horizontal_lights = 5;
  EXPECT_THROW(m.Check(), InputError);
  EXPECT_THROW(ParseModelType("GREY"), InputError);
}

}  // namespace
}  // namespace mesoscan
