// The calibration optimiser: the GP surrogate interpolates what it was fitted to, and Bayesian
// optimisation finds a minimum of the Branin function (0.397887) in 50 evaluations, better than
// random search with the same budget.
#include "avatar/dem/diagnose/bayesian_optimiser.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

using namespace avatar;

namespace {

double branin(const std::vector<double>& p) {
  const double x = p[0], y = p[1], pi = M_PI;
  const double b = 5.1 / (4 * pi * pi), c = 5 / pi, t = 1 / (8 * pi);
  return std::pow(y - b * x * x + c * x - 6, 2) + 10 * (1 - t) * std::cos(x) + 10;
}

}  // namespace

TEST_CASE("Gaussian process interpolates smooth data", "[diagnose]") {
  std::vector<Eigen::VectorXd> x;
  std::vector<double> y;
  for (int i = 0; i < 8; ++i) {
    Eigen::VectorXd u(1);
    u[0] = i / 7.0;
    x.push_back(u);
    y.push_back(std::sin(4 * u[0]));
  }
  const GaussianProcess gp(x, y);
  double mean, sd;
  for (std::size_t i = 0; i < x.size(); ++i) {
    gp.predict(x[i], mean, sd);
    CHECK(mean == Approx(y[i]).margin(0.01));
  }
  Eigen::VectorXd between(1);
  between[0] = 0.5 / 7.0 + 3 / 7.0;
  gp.predict(between, mean, sd);
  CHECK(mean == Approx(std::sin(4 * between[0])).margin(0.02));
}

TEST_CASE("Bayesian optimisation of the Branin function", "[diagnose]") {
  ParameterBox box{{-5.0, 0.0}, {10.0, 15.0}, {false, false}};
  OptimiserOptions o;
  o.evaluations = 50;
  const OptimiserResult r = minimiseBayesian(branin, box, o);
  INFO("best " << r.bestValue << " at " << r.best[0] << ", " << r.best[1]);
  CHECK(r.values.size() == 50);
  CHECK(r.bestValue < 0.397887 + 0.1);
  CHECK(r.bestValue == Approx(branin(r.best)));
  // Random search with the same budget, 20 times: its median best is well above.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(-5, 10), uy(0, 15);
  std::vector<double> randomBest;
  for (int trial = 0; trial < 20; ++trial) {
    double best = 1e300;
    for (int i = 0; i < 50; ++i) best = std::min(best, branin({ux(rng), uy(rng)}));
    randomBest.push_back(best);
  }
  std::sort(randomBest.begin(), randomBest.end());
  CHECK(r.bestValue < randomBest[10]);
  // Log-scaled axes and no parameters at all.
  ParameterBox logBox{{1e3}, {1e6}, {true}};
  OptimiserOptions twelve;  // the Latin hypercube, then the compass search alone
  twelve.evaluations = 12;
  twelve.polish = 1.0;
  const OptimiserResult s = minimiseBayesian(
      [](const std::vector<double>& p) { return std::pow(std::log10(p[0]) - 4.5, 2); }, logBox,
      twelve);
  CHECK(std::log10(s.best[0]) == Approx(4.5).margin(0.05));
  const OptimiserResult none =
      minimiseBayesian([](const std::vector<double>&) { return 2.0; }, ParameterBox{}, {});
  CHECK(none.values.size() == 1);
  CHECK_THROWS_WITH(minimiseBayesian(branin, ParameterBox{{1.0}, {0.5}, {false}}),
                    Catch::Contains("lower < upper"));
}

TEST_CASE("a start point is evaluated first and the search ends no worse than it", "[diagnose]") {
  // Started at one of Branin's three minima (pi, 2.275), in a budget too small to find one from
  // scratch: the start is the first evaluation and the best is at most its value.
  ParameterBox box{{-5.0, 0.0}, {10.0, 15.0}, {false, false}};
  OptimiserOptions o;
  o.evaluations = 8;
  o.start = {{M_PI, 2.275}};
  const OptimiserResult r = minimiseBayesian(branin, box, o);
  REQUIRE(r.values.size() == 8);
  CHECK(r.evaluated[0] == o.start[0]);  // to the bit: a simulation run again is the same
  CHECK(r.values[0] == Approx(0.397887).margin(1e-5));
  CHECK(r.bestValue <= r.values[0]);
  // Outside the box it is clamped onto it (the log axis too); a wrong size is refused.
  ParameterBox logBox{{1e3}, {1e6}, {true}};
  OptimiserOptions c;
  c.evaluations = 3;
  c.start = {{1e9}};
  const OptimiserResult s =
      minimiseBayesian([](const std::vector<double>& p) { return p[0]; }, logBox, c);
  CHECK(s.evaluated[0][0] == 1e6);
  o.start = {{1.0}};
  CHECK_THROWS_WITH(minimiseBayesian(branin, box, o), Catch::Contains("needs 2 parameters"));
}

// Automatic relevance determination: data that vary along one axis only leave the other axis a
// longer length scale. (With one scale for both, the analytic hidden-shape diagnosis's search
// for stiffness and friction ended at friction 0.63 for 0.45: test_diagnosis.cpp.)
TEST_CASE("Gaussian process fits a length scale per axis", "[diagnose]") {
  std::vector<Eigen::VectorXd> x;
  std::vector<double> y;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 20; ++i) {
    Eigen::VectorXd p(2);
    p << u(rng), u(rng);
    x.push_back(p);
    y.push_back(std::sin(8 * p[0]));
  }
  const GaussianProcess gp(x, y);
  INFO("length scales " << gp.lengthScales().transpose());
  CHECK(gp.lengthScales()[1] > 3 * gp.lengthScales()[0]);
  // The fit still interpolates: a point between the data, off the data's axis 1 values.
  Eigen::VectorXd at(2);
  at << 0.4, 0.77;
  double mean, sd;
  gp.predict(at, mean, sd);
  CHECK(mean == Approx(std::sin(8 * 0.4)).margin(0.05));
}

TEST_CASE("indifference intervals: a parameter the objective does not see spans its box",
          "[diagnose]") {
  // f(x, y) = 1 + 100 (y - 0.5)^2: blind to x. Within 0.02 of the best, y may move by
  // sqrt(0.02 / 100) = 0.014 (in the unit box: the same), x anywhere.
  const ParameterBox box{{0.0, 0.0}, {1.0, 1.0}, {false, false}};
  auto f = [](const std::vector<double>& p) { return 1.0 + 100.0 * (p[1] - 0.5) * (p[1] - 0.5); };
  OptimiserOptions o;
  o.evaluations = 30;
  const OptimiserResult r = minimiseBayesian(f, box, o);
  REQUIRE(r.bestValue < 1.001);
  const std::vector<IndifferenceInterval> intervals = indifferenceIntervals(r, box, 0.02);
  REQUIRE(intervals.size() == 2);
  const IndifferenceInterval& x = intervals[0];
  const IndifferenceInterval& y = intervals[1];
  CHECK(x.axis == 0);
  CHECK(x.lowerEnd[0] < 0.02);
  CHECK(x.upperEnd[0] > 0.98);
  CHECK(x.lowerEnd[1] == r.best[1]);  // the other parameter held at the best's
  // The surrogate's valley, not the exact one: y's interval about 0.5 within a few steps.
  CHECK(y.lowerEnd[1] < 0.5);
  CHECK(y.upperEnd[1] > 0.5);
  CHECK(y.unitWidth < 0.1);
  CHECK(f(y.lowerEnd) < 1.0 + 0.02 * 2);
  CHECK(f(y.upperEnd) < 1.0 + 0.02 * 2);
  // Samples: a full-box interval its two ends and three points between (a quarter of the box
  // apart at most); a narrow one its ends only.
  REQUIRE(x.samples.size() == 5);
  for (std::size_t k = 1; k < x.samples.size(); ++k)
    CHECK(x.samples[k][0] - x.samples[k - 1][0] <= 0.25 + 1e-9);
  CHECK(y.samples.size() == 2);
}
