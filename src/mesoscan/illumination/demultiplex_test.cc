#include "mesoscan/illumination/demultiplex.h"

#include <gtest/gtest.h>

#include <bit>

#include "mesoscan/illumination/model.h"

namespace mesoscan {
namespace {

TEST(DemultiplexTest, ClosedFormGivesEq429) {
  Eigen::MatrixXd s(3, 4);
  s << 1, 1, 1, 1, 1, 1, 0, 0, 1, 0, 1, 0;
  Eigen::MatrixXd expected(4, 3);
  expected << -1, 1, 1, 0, 1, -1, 0, -1, 1, 1, -1, -1;
  EXPECT_EQ(DemultiplexClosedForm(s), expected);
  EXPECT_EQ(DemultiplexConstrainedLeastSquares(s).rows(), 4);
  EXPECT_LT(
      (DemultiplexConstrainedLeastSquares(s) - expected).cwiseAbs().maxCoeff(),
      1e-6);
}

TEST(DemultiplexTest, TSIsOneMinusHammingDistance) {
  for (ModelType type : {ModelType::kCoded, ModelType::kCodedComplements,
                         ModelType::kGray, ModelType::kGrayComplements}) {
    for (auto [h, v] : {std::pair{2, 2}, {4, 4}, {3, 5}, {16, 16}}) {
      const Model m = CreateModel(type, h, v);
      const Eigen::MatrixXd s = m.multiplex.cast<double>();
      const Eigen::MatrixXd ts = DemultiplexClosedForm(s) * s;
      const int n = m.num_lights();
      const Eigen::MatrixXd codes = s.topRows(m.num_code_bits());
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const int hamming = static_cast<int>(
              (codes.col(i) - codes.col(j)).cwiseAbs().sum() + 0.5);
          EXPECT_DOUBLE_EQ(ts(i, j), 1.0 - hamming);
          if (i == j) {
            EXPECT_EQ(ts(i, j), 1.0);
          } else {
            EXPECT_LE(ts(i, j), 0.0);
          }
        }
    }
  }
}

// The thesis's per-row constrained least squares and the closed form agree
// when the code set is complete (N a power of two): T itself where S has full
// row rank, T S (the part that is unique) where complement rows make S rank
// deficient. With unused code words (N = 15, say) the least-squares optimum
// is a different T: it still meets eq. 4.12 and its objective is no larger.
TEST(DemultiplexTest, ConstrainedLeastSquaresAgreesWithClosedForm) {
  for (ModelType type :
       {ModelType::kCoded, ModelType::kGray, ModelType::kCodedComplements,
        ModelType::kGrayComplements}) {
    for (auto [h, v] :
         {std::pair{2, 2}, {4, 2}, {4, 4}, {3, 5}, {8, 8}, {6, 1}}) {
      const Model m = CreateModel(type, h, v);
      const int n = m.num_lights();
      const Eigen::MatrixXd s = m.multiplex.cast<double>();
      const Eigen::MatrixXd closed = DemultiplexClosedForm(s);
      const Eigen::MatrixXd ls = DemultiplexConstrainedLeastSquares(s);
      const Eigen::MatrixXd ts = ls * s;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          if (i == j) {
            EXPECT_NEAR(ts(i, j), 1.0, 1e-6);
          } else {
            EXPECT_LE(ts(i, j), 1e-6);
          }
        }
      const bool complete =
          (n & (n - 1)) == 0 &&
          (type == ModelType::kCoded || type == ModelType::kCodedComplements ||
           ((h & (h - 1)) == 0 && (v & (v - 1)) == 0));
      const std::string what = ModelTypeName(type) + " " + std::to_string(h) +
                               "x" + std::to_string(v);
      if (complete) {
        EXPECT_LT((ts - closed * s).cwiseAbs().maxCoeff(), 1e-5) << what;
        if (!m.HasComplements()) {
          EXPECT_LT((ls - closed).cwiseAbs().maxCoeff(), 1e-5) << what;
        }
      } else {
        // Row by row, the optimum's objective is at most the closed form's.
        const Eigen::MatrixXd off_ls = ts - Eigen::MatrixXd::Identity(n, n);
        const Eigen::MatrixXd off_cf =
            closed * s - Eigen::MatrixXd::Identity(n, n);
        for (int i = 0; i < n; ++i)
          EXPECT_LE(off_ls.row(i).squaredNorm(),
                    off_cf.row(i).squaredNorm() + 1e-6)
              << what;
      }
    }
  }
}

TEST(DemultiplexTest, SquareMatricesAreInverted) {
  const Model m = CreateModel(ModelType::kHadamard, 7, 1);
  const Eigen::MatrixXd t = DemultiplexClosedForm(m.multiplex.cast<double>());
  EXPECT_LT(
      (t * m.multiplex.cast<double>() - Eigen::MatrixXd::Identity(7, 7)).norm(),
      1e-9);
}

}  // namespace
}  // namespace mesoscan
