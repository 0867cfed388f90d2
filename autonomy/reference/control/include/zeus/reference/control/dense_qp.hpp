// A small dense convex QP solver:
//   minimise 1/2 x'Hx + g'x  subject to  lb <= x <= ub,  lA <= A x <= uA
// (H symmetric positive definite; infinite bounds are absent constraints), by Mehrotra's
// primal-dual interior-point method with a Cholesky factorisation of the reduced normal
// matrix H + C'DC each iteration. Chosen over an active set for a predictable iteration count
// (10-20 whatever the number of active constraints, so the worst case is the typical case) and
// over ADMM for its accuracy at that count (1e-9 KKT residual, needed to agree with Ipopt).
#pragma once

#include <Eigen/Core>

namespace zeus::reference {

struct QpProblem {
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  Eigen::VectorXd lb, ub;  // size n; -inf/+inf where unbounded
  Eigen::MatrixXd A;       // m x n (m may be 0)
  Eigen::VectorXd lA, uA;  // size m
};

struct QpSettings {
  int max_iterations = 60;
  double tolerance = 1e-9;  // on the scaled KKT residuals and the complementarity gap
};

enum class QpStatus { kSolved, kMaxIterations, kInfeasible, kNotPositiveDefinite, kBadInput };
const char* to_string(QpStatus status);

struct QpResult {
  QpStatus status = QpStatus::kBadInput;
  Eigen::VectorXd x;
  // Multipliers, signed: positive where the upper side binds, negative for the lower side.
  Eigen::VectorXd bound_multipliers;  // size n
  Eigen::VectorXd row_multipliers;    // size m
  int iterations = 0;
  double objective = 0;
};

// Starts from x0 when it has the right size (else from 0); the slacks start from it too.
QpResult solve_qp(const QpProblem& qp, const QpSettings& settings,
                  const Eigen::VectorXd& x0 = Eigen::VectorXd());

}  // namespace zeus::reference
