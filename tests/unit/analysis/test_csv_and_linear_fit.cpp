#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "mesopart/analysis/csv.hpp"
#include "mesopart/analysis/linear_fit.hpp"
#include "mesopart/core/error.hpp"

using namespace mesopart;

TEST(CsvTable, HeaderRowsAndTenSignificantDigits) {
  CsvTable table({"r", "g"});
  table.add_row({0.125, 1.0 / 3.0});
  table.add_row({2.0, std::numeric_limits<double>::quiet_NaN()});
  table.add_row({-1e-20, -std::numeric_limits<double>::infinity()});
  EXPECT_EQ(table.rows(), 3u);
  EXPECT_EQ(table.str(), "r,g\n0.125,0.3333333333\n2,nan\n-1e-20,-inf\n");
  std::ostringstream out;
  table.write(out);
  EXPECT_EQ(out.str(), table.str());
}

TEST(CsvTable, RejectsWrongRowLengthAndBadNames) {
  CsvTable table({"a", "b", "c"});
  EXPECT_THROW(table.add_row({1.0, 2.0}), Error);
  EXPECT_THROW(CsvTable({"a", "b,c"}), Error);
  EXPECT_THROW(CsvTable({"a", ""}), Error);
  EXPECT_THROW(CsvTable(std::vector<std::string>{}), Error);
}

TEST(LineFit, ExactLineHasZeroErrors) {
  const std::vector<double> x{0, 1, 2, 3, 4}, y{1, 3, 5, 7, 9};
  const LineFit fit = fit_line(x, y);
  EXPECT_NEAR(fit.slope, 2.0, 1e-14);
  EXPECT_NEAR(fit.intercept, 1.0, 1e-14);
  EXPECT_NEAR(fit.slope_error, 0.0, 1e-14);
  EXPECT_NEAR(fit.intercept_error, 0.0, 1e-14);
  EXPECT_EQ(fit.n_points, 5u);
  EXPECT_NEAR(fit(10.0), 21.0, 1e-12);
}

TEST(LineFit, MatchesNumpyPolyfitWithResidualErrors) {
  // Reference: numpy.polyfit(x, y, 1, cov='unscaled') scaled by sum(res^2)/(n-2).
  const std::vector<double> x{1, 2, 3, 4, 5}, y{1.1, 1.9, 3.2, 3.9, 5.1};
  const LineFit fit = fit_line(x, y);
  EXPECT_NEAR(fit.slope, 1.0, 1e-12);
  EXPECT_NEAR(fit.intercept, 0.04, 1e-12);
  EXPECT_NEAR(fit.slope_error, 0.04898979, 1e-8);
  EXPECT_NEAR(fit.intercept_error, 0.16248077, 1e-8);
  EXPECT_NEAR(fit.chi2, 0.072, 1e-12);
}

TEST(LineFit, WeightedFitUsesSigmas) {
  const std::vector<double> x{1, 2, 3, 4, 5}, y{1.1, 1.9, 3.2, 3.9, 5.1};
  // Equal sigmas: the same line, with errors s / sqrt(Sxx) (Sxx = 10).
  const std::vector<double> equal(5, 0.2);
  const LineFit same = fit_line(x, y, equal);
  EXPECT_NEAR(same.slope, 1.0, 1e-12);
  EXPECT_NEAR(same.slope_error, 0.2 / std::sqrt(10.0), 1e-12);
  EXPECT_NEAR(same.chi2, 0.072 / 0.04, 1e-10);
  // A point with a huge sigma is all but ignored: the fit goes through the other four.
  const std::vector<double> xo{0, 1, 2, 3, 4}, yo{1, 3, 100, 7, 9}, so{1, 1, 1e8, 1, 1};
  const LineFit outlier = fit_line(xo, yo, so);
  EXPECT_NEAR(outlier.slope, 2.0, 1e-9);
  EXPECT_NEAR(outlier.intercept, 1.0, 1e-9);
}

TEST(LineFit, RejectsDegenerateInput) {
  const std::vector<double> one{1.0}, two{1.0, 2.0}, same_x{3.0, 3.0, 3.0}, y3{1, 2, 3};
  EXPECT_THROW(fit_line(one, one), Error);
  EXPECT_THROW(fit_line(two, y3), Error);
  EXPECT_THROW(fit_line(same_x, y3), Error);
  const std::vector<double> bad_sigma{1.0, 0.0, 1.0};
  EXPECT_THROW(fit_line(y3, y3, bad_sigma), Error);
  // Two points: a line, but no error estimate from residuals.
  const LineFit fit2 = fit_line(two, two);
  EXPECT_NEAR(fit2.slope, 1.0, 1e-14);
  EXPECT_TRUE(std::isnan(fit2.slope_error));
}
