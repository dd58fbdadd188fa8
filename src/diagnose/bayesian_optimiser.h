// Calibration with few simulations: Bayesian optimisation with a Gaussian-process surrogate
// (the field's practice for DEM calibration, e.g. Cheng et al. 2018, GrainLearning). Each
// evaluation is a set of simulations, so the optimiser spends effort on the surrogate instead:
// a Latin hypercube start, then each next point maximises the expected improvement of a GP
// (squared-exponential kernel, length scale and noise by maximum marginal likelihood on a grid)
// fitted to everything evaluated so far (to its log when all values are positive), and a
// compass search from the best point for the last evaluations. Neither Eigen
// nor the other dependencies offer one; the linear algebra is Eigen's (Cholesky).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <vector>

namespace avatar {

struct ParameterBox {
  std::vector<double> lower, upper;
  std::vector<bool> logScale;  ///< searched in log10 (stiffnesses, moduli)
  std::size_t dimensions() const { return lower.size(); }
};

struct OptimiserOptions {
  std::size_t evaluations = 16;   ///< total objective evaluations (initial design included)
  std::size_t initial = 0;        ///< Latin hypercube points first; 0: 2 d + 1
  std::size_t candidates = 2000;  ///< random points the expected improvement is maximised over
  /// Share of the evaluations kept for a compass search from the best point at the end: the
  /// surrogate finds the valley, the search its floor.
  double polish = 0.35;
  /// Points (in the parameters' own units, clamped into the box) evaluated before the Latin
  /// hypercube, within the same budget: a nested model's search starts from where the model it
  /// extends was best, so it fits its calibration data at least as well.
  std::vector<std::vector<double>> start;
  uint32_t seed = 1;
};

struct OptimiserResult {
  std::vector<double> best;  ///< in the parameters' own units
  double bestValue = 0.0;
  std::vector<std::vector<double>> evaluated;  ///< every point, in evaluation order
  std::vector<double> values;
};

/// Minimises `objective` over the box (zero dimensions: one evaluation of the empty point).
OptimiserResult minimiseBayesian(const std::function<double(const std::vector<double>&)>& objective,
                                 const ParameterBox& box, const OptimiserOptions& options = {});

/// A point's coordinates in the unit box (log10 on log-scale axes), clamped into [0, 1].
Eigen::VectorXd unitCoordinates(const ParameterBox& box, const std::vector<double>& point);

/// Along one parameter axis from the best point, the ends of the interval where the GP
/// surrogate of the evaluated values stays within `tolerance` of its value at the best (the
/// other parameters held at the best's): what the calibration data cannot tell from the best.
/// A parameter they do not see spans the box; a sharply found one, a step or two. Ends in the
/// parameters' units (an end that did not move is the best itself, to the bit); unitWidth in
/// the unit box (log10 on log-scale axes). `samples`: the points to run to know what the
/// interval holds, its ends that moved and, a feature not being monotone along it, points
/// between them no more than a quarter of the box apart (a full-box interval: 5 points).
struct IndifferenceInterval {
  std::size_t axis = 0;
  std::vector<double> lowerEnd, upperEnd;
  double unitWidth = 0.0;
  std::vector<std::vector<double>> samples;
};
std::vector<IndifferenceInterval> indifferenceIntervals(const OptimiserResult& result,
                                                        const ParameterBox& box, double tolerance);

/// The GP surrogate on points in [0, 1]^d, exposed for tests and plots.
class GaussianProcess {
 public:
  /// Fits to (x, y): y standardised, a length scale per axis (automatic relevance
  /// determination) and the noise chosen by marginal likelihood.
  GaussianProcess(const std::vector<Eigen::VectorXd>& x, const std::vector<double>& y);
  /// Posterior mean and standard deviation at a point, in y's units.
  void predict(const Eigen::VectorXd& at, double& mean, double& sd) const;
  /// The length scale of each axis, in the unit box.
  const Eigen::VectorXd& lengthScales() const { return lengths_; }

 private:
  double kernel(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const;
  std::vector<Eigen::VectorXd> x_;
  Eigen::VectorXd alpha_;
  Eigen::MatrixXd lower_;  ///< Cholesky factor of K + noise I
  Eigen::VectorXd lengths_;
  double mean_ = 0.0, scale_ = 1.0, noise_ = 1e-6;
};

}  // namespace avatar
