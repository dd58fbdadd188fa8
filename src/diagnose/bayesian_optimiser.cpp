#include "avatar/dem/diagnose/bayesian_optimiser.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

namespace avatar {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Negative log marginal likelihood of standardised y under a kernel matrix (with noise).
double negativeLogLikelihood(const Eigen::MatrixXd& k, const Eigen::VectorXd& y) {
  const Eigen::LLT<Eigen::MatrixXd> llt(k);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  const Eigen::VectorXd a = llt.solve(y);
  const Eigen::MatrixXd l = llt.matrixL();
  return 0.5 * y.dot(a) + l.diagonal().array().log().sum() +
         0.5 * double(y.size()) * std::log(2 * kPi);
}

double normalPdf(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2 * kPi); }
double normalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

}  // namespace

GaussianProcess::GaussianProcess(const std::vector<Eigen::VectorXd>& x,
                                 const std::vector<double>& y)
    : x_(x) {
  if (x.empty() || x.size() != y.size()) throw std::invalid_argument("GP: one value per point");
  const std::size_t n = x.size();
  mean_ = std::accumulate(y.begin(), y.end(), 0.0) / double(n);
  double var = 0.0;
  for (double v : y) var += (v - mean_) * (v - mean_) / double(n);
  scale_ = var > 0 ? std::sqrt(var) : 1.0;
  Eigen::VectorXd ys(n);
  for (std::size_t i = 0; i < n; ++i) ys[Eigen::Index(i)] = (y[i] - mean_) / scale_;
  // Length scales and noise by maximum marginal likelihood over a small grid: one scale for
  // every axis first, then each axis's own in turn (two sweeps). A calibration's error is often
  // a valley narrow across one parameter and long along another (the stiffness sets the strain
  // to the peak sharply, the friction the stress ratio broadly): one scale for both modelled
  // the valley as noise and stalled the search 0.2 of the box in friction from its floor.
  // (Eigen, TBB and OpenVDB have no GP; the likelihood over a grid keeps it dependency-free.)
  const std::size_t d = x.front().size();
  auto matrix = [&](double noise) {
    Eigen::MatrixXd k(n, n);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        k(Eigen::Index(i), Eigen::Index(j)) = kernel(x[i], x[j]) + (i == j ? noise : 0.0);
    return k;
  };
  const std::vector<double> grid = {0.03, 0.05, 0.07, 0.1,  0.13, 0.17, 0.22,
                                    0.3,  0.4,  0.55, 0.75, 1.0,  1.5};
  const std::vector<double> noises = {1e-8, 1e-6, 1e-4, 1e-3, 1e-2, 0.05, 0.2};
  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXd bestLengths = Eigen::VectorXd::Constant(Eigen::Index(d), 0.3);
  auto tryLengths = [&](const Eigen::VectorXd& lengths) {
    lengths_ = lengths;
    for (double noise : noises) {
      const double nll = negativeLogLikelihood(matrix(noise), ys);
      if (nll < best) {
        best = nll;
        bestLengths = lengths;
        noise_ = noise;
      }
    }
  };
  for (double length : grid) tryLengths(Eigen::VectorXd::Constant(Eigen::Index(d), length));
  for (int sweep = 0; sweep < 2 && d > 1; ++sweep)
    for (Eigen::Index a = 0; a < Eigen::Index(d); ++a)
      for (double length : grid) {
        Eigen::VectorXd lengths = bestLengths;
        lengths[a] = length;
        tryLengths(lengths);
      }
  lengths_ = bestLengths;
  const Eigen::MatrixXd k = matrix(noise_);
  const Eigen::LLT<Eigen::MatrixXd> llt(k);
  if (llt.info() != Eigen::Success) throw std::runtime_error("GP: kernel matrix not positive");
  lower_ = llt.matrixL();
  alpha_ = llt.solve(ys);
}

double GaussianProcess::kernel(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
  return std::exp(-0.5 * (a - b).cwiseQuotient(lengths_).squaredNorm());
}

void GaussianProcess::predict(const Eigen::VectorXd& at, double& mean, double& sd) const {
  const Eigen::Index n = Eigen::Index(x_.size());
  Eigen::VectorXd k(n);
  for (Eigen::Index i = 0; i < n; ++i) k[i] = kernel(at, x_[std::size_t(i)]);
  const Eigen::VectorXd v = lower_.triangularView<Eigen::Lower>().solve(k);
  mean = mean_ + scale_ * k.dot(alpha_);
  sd = scale_ * std::sqrt(std::max(1e-12, 1.0 - v.squaredNorm()));
}

// The inverse of unitCoordinates.
static std::vector<double> parametersAt(const ParameterBox& box, const Eigen::VectorXd& u) {
  std::vector<double> p(box.dimensions());
  for (std::size_t a = 0; a < p.size(); ++a) {
    const double t = u[Eigen::Index(a)];
    p[a] = box.logScale[a]
               ? std::pow(10.0, std::log10(box.lower[a]) +
                                    t * (std::log10(box.upper[a]) - std::log10(box.lower[a])))
               : box.lower[a] + t * (box.upper[a] - box.lower[a]);
  }
  return p;
}

Eigen::VectorXd unitCoordinates(const ParameterBox& box, const std::vector<double>& p) {
  const std::size_t d = box.dimensions();
  Eigen::VectorXd u(static_cast<Eigen::Index>(d));
  for (std::size_t a = 0; a < d; ++a) {
    const double t = box.logScale[a] ? (std::log10(p[a]) - std::log10(box.lower[a])) /
                                           (std::log10(box.upper[a]) - std::log10(box.lower[a]))
                                     : (p[a] - box.lower[a]) / (box.upper[a] - box.lower[a]);
    u[Eigen::Index(a)] = std::clamp(t, 0.0, 1.0);  // rounding at the bounds
  }
  return u;
}

// The surrogate, not more runs: a calibration's runs are the diagnosis's cost, and the GP fitted
// to them already says where the objective is flat (its length scale along a parameter the
// data do not see is long). Scanned in steps of 1 % of the box; the objective modelled as the
// optimiser models it (its log when all values are positive).
std::vector<IndifferenceInterval> indifferenceIntervals(const OptimiserResult& r,
                                                        const ParameterBox& box, double tolerance) {
  std::vector<IndifferenceInterval> out;
  const std::size_t d = box.dimensions();
  if (d == 0 || r.evaluated.size() < 2) return out;
  const bool positive =
      std::all_of(r.values.begin(), r.values.end(), [](double v) { return v > 0; });
  std::vector<Eigen::VectorXd> unit;
  std::vector<double> modelled;
  for (std::size_t k = 0; k < r.evaluated.size(); ++k) {
    unit.push_back(unitCoordinates(box, r.evaluated[k]));
    modelled.push_back(positive ? std::log(r.values[k]) : r.values[k]);
  }
  const GaussianProcess gp(unit, modelled);
  auto value = [&](const Eigen::VectorXd& u) {
    double mean, sd;
    gp.predict(u, mean, sd);
    return positive ? std::exp(mean) : mean;
  };
  const Eigen::VectorXd best = unitCoordinates(box, r.best);
  const double limit = value(best) + tolerance;
  for (std::size_t a = 0; a < d; ++a) {
    const auto axis = Eigen::Index(a);
    double ends[2];
    for (int side = 0; side < 2; ++side) {
      const double direction = side == 0 ? -1.0 : 1.0;
      Eigen::VectorXd u = best;
      ends[side] = best[axis];
      for (double t = best[axis] + 0.01 * direction; t >= -1e-12 && t <= 1 + 1e-12;
           t += 0.01 * direction) {
        u[axis] = std::clamp(t, 0.0, 1.0);
        if (!(value(u) <= limit)) break;
        ends[side] = u[axis];
      }
    }
    IndifferenceInterval i;
    i.axis = a;
    i.unitWidth = ends[1] - ends[0];
    Eigen::VectorXd lo = best, hi = best;
    lo[axis] = ends[0];
    hi[axis] = ends[1];
    // The best's own coordinate where an end did not move (the best at a bound, or a sharp
    // valley): exact, so that end is the best run again, not a new simulation.
    i.lowerEnd = ends[0] < best[axis] ? parametersAt(box, lo) : r.best;
    i.upperEnd = ends[1] > best[axis] ? parametersAt(box, hi) : r.best;
    if (ends[0] < best[axis]) i.samples.push_back(i.lowerEnd);
    const int between = int(std::ceil(i.unitWidth / 0.25 - 1e-9)) - 1;
    for (int k = 1; k <= between; ++k) {
      Eigen::VectorXd u = best;
      u[axis] = ends[0] + i.unitWidth * double(k) / double(between + 1);
      i.samples.push_back(parametersAt(box, u));
    }
    if (ends[1] > best[axis]) i.samples.push_back(i.upperEnd);
    out.push_back(i);
  }
  return out;
}

OptimiserResult minimiseBayesian(const std::function<double(const std::vector<double>&)>& objective,
                                 const ParameterBox& box, const OptimiserOptions& o) {
  const std::size_t d = box.dimensions();
  if (box.upper.size() != d || box.logScale.size() != d)
    throw std::invalid_argument("optimiser: lower, upper and logScale need one entry each");
  for (std::size_t a = 0; a < d; ++a)
    if (!(box.upper[a] > box.lower[a]) || (box.logScale[a] && !(box.lower[a] > 0)))
      throw std::invalid_argument("optimiser: parameter " + std::to_string(a) +
                                  " needs lower < upper (and lower > 0 on a log scale)");
  auto toParameters = [&](const Eigen::VectorXd& u) { return parametersAt(box, u); };
  auto toUnit = [&](const std::vector<double>& p) { return unitCoordinates(box, p); };
  OptimiserResult r;
  std::vector<Eigen::VectorXd> unit;
  // `exact`: the parameters themselves where u came from them (a start point), so a start run
  // again is the same simulation to the bit (a DEM run is chaotic in its stiffness' last bit).
  auto evaluate = [&](const Eigen::VectorXd& u, const std::vector<double>* exact = nullptr) {
    const std::vector<double> p = exact ? *exact : toParameters(u);
    const double v = objective(p);
    if (!std::isfinite(v)) throw std::runtime_error("optimiser: the objective is not finite");
    unit.push_back(u);
    r.evaluated.push_back(p);
    r.values.push_back(v);
  };
  if (d == 0) {
    evaluate(Eigen::VectorXd());
    r.best = r.evaluated[0];
    r.bestValue = r.values[0];
    return r;
  }
  for (const std::vector<double>& p : o.start) {
    if (r.values.size() == o.evaluations) break;
    if (p.size() != d)
      throw std::invalid_argument("optimiser: a start point needs " + std::to_string(d) +
                                  " parameters, not " + std::to_string(p.size()));
    std::vector<double> inBox(d);
    for (std::size_t a = 0; a < d; ++a) inBox[a] = std::clamp(p[a], box.lower[a], box.upper[a]);
    evaluate(toUnit(inBox), &inBox);
  }
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  // Latin hypercube: one point per stratum on each axis, strata shuffled per axis.
  const std::size_t initial =
      std::min(o.evaluations - r.values.size(), o.initial ? o.initial : 2 * d + 1);
  std::vector<std::vector<std::size_t>> strata(d);
  for (std::size_t a = 0; a < d; ++a) {
    strata[a].resize(initial);
    std::iota(strata[a].begin(), strata[a].end(), 0);
    std::shuffle(strata[a].begin(), strata[a].end(), rng);
  }
  for (std::size_t i = 0; i < initial; ++i) {
    Eigen::VectorXd u(static_cast<Eigen::Index>(d));
    for (std::size_t a = 0; a < d; ++a)
      u[Eigen::Index(a)] = (double(strata[a][i]) + uniform(rng)) / double(initial);
    evaluate(u);
  }
  const std::size_t polish = std::size_t(std::floor(o.polish * double(o.evaluations)));
  const std::size_t surrogate = std::max(initial, o.evaluations - std::min(polish, o.evaluations));
  while (r.values.size() < surrogate) {
    // Errors span decades (a poor start is 100x the optimum): the surrogate models their log when
    // all are positive, which keeps the valley resolved.
    const bool positive =
        std::all_of(r.values.begin(), r.values.end(), [](double v) { return v > 0; });
    std::vector<double> modelled = r.values;
    if (positive)
      for (double& v : modelled) v = std::log(v);
    const GaussianProcess gp(unit, modelled);
    const double best = *std::min_element(modelled.begin(), modelled.end());
    Eigen::VectorXd chosen;
    double bestGain = -1.0;
    auto expectedImprovement = [&](const Eigen::VectorXd& u) {
      double mean, sd;
      gp.predict(u, mean, sd);
      const double z = (best - mean) / sd;
      return (best - mean) * normalCdf(z) + sd * normalPdf(z);
    };
    for (std::size_t c = 0; c < o.candidates; ++c) {
      Eigen::VectorXd u(static_cast<Eigen::Index>(d));
      // Half the candidates near the best point so far (the surrogate's valley), half anywhere.
      const std::size_t at =
          std::size_t(std::min_element(r.values.begin(), r.values.end()) - r.values.begin());
      std::normal_distribution<double> near(0.0, c % 4 == 1 ? 0.1 : 0.02);
      for (std::size_t a = 0; a < d; ++a)
        u[Eigen::Index(a)] =
            c % 2 ? std::clamp(unit[at][Eigen::Index(a)] + near(rng), 0.0, 1.0) : uniform(rng);
      const double gain = expectedImprovement(u);
      if (gain > bestGain) {
        bestGain = gain;
        chosen = u;
      }
    }
    evaluate(chosen);
  }
  // Compass search: a step along each axis and back from the best point, kept where it
  // improves, halved after a round without improvement.
  std::size_t at =
      std::size_t(std::min_element(r.values.begin(), r.values.end()) - r.values.begin());
  Eigen::VectorXd centre = unit[at];
  double centreValue = r.values[at], step = 0.03;
  while (r.values.size() < o.evaluations) {
    bool improved = false;
    for (std::size_t a = 0; a < 2 * d && r.values.size() < o.evaluations; ++a) {
      Eigen::VectorXd u = centre;
      const Eigen::Index axis = Eigen::Index(a / 2);
      u[axis] = std::clamp(u[axis] + (a % 2 ? -step : step), 0.0, 1.0);
      if (u == centre) continue;
      evaluate(u);
      if (!(r.values.back() < centreValue)) continue;
      centre = u;
      centreValue = r.values.back();
      improved = true;
      // A step that improves is followed by doubled ones along the same line while they do: a
      // valley narrow across one axis and long along another holds the surrogate's best point
      // far from the floor (a stiffness-friction valley: 0.2 of the box in friction away after
      // the surrogate, which steps of 0.03 did not cross in the budget).
      for (double further = 2 * step; r.values.size() < o.evaluations; further *= 2) {
        Eigen::VectorXd v = centre;
        v[axis] = std::clamp(v[axis] + (a % 2 ? -further : further), 0.0, 1.0);
        if (v == centre) break;
        evaluate(v);
        if (!(r.values.back() < centreValue)) break;
        centre = v;
        centreValue = r.values.back();
      }
    }
    if (!improved) step *= 0.5;
    if (step < 1e-4) break;
  }
  at = std::size_t(std::min_element(r.values.begin(), r.values.end()) - r.values.begin());
  r.best = r.evaluated[at];
  r.bestValue = r.values[at];
  return r;
}

}  // namespace avatar
