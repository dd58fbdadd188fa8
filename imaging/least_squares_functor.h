// The types Eigen's Levenberg-Marquardt (unsupported/Eigen/NonLinearOptimization) asks of a
// functor with a run-time number of parameters and residuals; a functor derives from this and
// adds inputs(), values(), operator()(x, f) and df(x, jacobian).
#pragma once

#include <Eigen/Core>

namespace avatar {

struct DynamicLeastSquaresFunctor {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
};

}  // namespace avatar
