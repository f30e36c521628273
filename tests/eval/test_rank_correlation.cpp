// Spearman's rank correlation against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <liex/eval/rank_correlation.hpp>

TEST(RankCorrelation, AverageRanksShareTies) {
  const std::vector<double> x{10, 20, 20, 5, 30};
  const auto r = liex::average_ranks(x);
  const std::vector<double> expected{2, 3.5, 3.5, 1, 5};
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_DOUBLE_EQ(r[i], expected[i]);
}

TEST(RankCorrelation, MonotoneRelationsGiveOneOrMinusOne) {
  const std::vector<double> a{1, 2, 3, 4, 5}, up{1, 4, 9, 16, 100}, down{9, 7, 3, 0, -5};
  EXPECT_DOUBLE_EQ(liex::spearman_correlation(a, up), 1.0);
  EXPECT_DOUBLE_EQ(liex::spearman_correlation(a, down), -1.0);
}

TEST(RankCorrelation, TextbookExampleWithTies) {
  // Ranks a = (1, 2.5, 2.5, 4), b = (1, 3, 2, 4): Pearson of the ranks = 4.5 / sqrt(4.5 · 5) = 0.948683.
  const std::vector<double> a{1, 2, 2, 3}, b{10, 30, 20, 40};
  EXPECT_NEAR(liex::spearman_correlation(a, b), 4.5 / std::sqrt(4.5 * 5.0), 1e-12);
}

TEST(RankCorrelation, DegenerateAndInvalidInput) {
  const std::vector<double> c{2, 2, 2}, a{1, 2, 3}, shorter{1, 2};
  EXPECT_TRUE(std::isnan(liex::spearman_correlation(c, a)));
  EXPECT_TRUE(std::isnan(liex::spearman_correlation(std::vector<double>{1}, std::vector<double>{2})));
  EXPECT_THROW(liex::spearman_correlation(a, shorter), std::invalid_argument);
  const std::vector<double> with_nan{1, NAN, 3};
  EXPECT_THROW(liex::spearman_correlation(a, with_nan), std::invalid_argument);
}
