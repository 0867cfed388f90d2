// The dense QP solver against problems whose solutions are known in closed form, and against
// its own KKT conditions on random problems.
#include "zeus/reference/control/dense_qp.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <limits>
#include <random>

namespace zeus::reference {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

QpProblem unconstrained(int n) {
  QpProblem qp;
  qp.H = Eigen::MatrixXd::Identity(n, n);
  qp.g = Eigen::VectorXd::Zero(n);
  qp.lb = Eigen::VectorXd::Constant(n, -kInf);
  qp.ub = Eigen::VectorXd::Constant(n, kInf);
  qp.A.resize(0, n);
  qp.lA.resize(0);
  qp.uA.resize(0);
  return qp;
}

TEST(DenseQp, UnconstrainedIsTheNewtonStep) {
  QpProblem qp = unconstrained(2);
  qp.H << 4, 1, 1, 3;
  qp.g << 1, 2;
  const QpResult r = solve_qp(qp, {});
  ASSERT_EQ(r.status, QpStatus::kSolved);
  const Eigen::Vector2d expected = -qp.H.ldlt().solve(qp.g);
  EXPECT_NEAR((r.x - expected).norm(), 0, 1e-9);
}

TEST(DenseQp, ActiveBoundIsProjected) {
  // min (x0 - 3)^2 + (x1 + 2)^2 with x in [-1, 1]^2: the corner (1, -1).
  QpProblem qp = unconstrained(2);
  qp.H *= 2;
  qp.g << -6, 4;
  qp.lb.setConstant(-1);
  qp.ub.setConstant(1);
  const QpResult r = solve_qp(qp, {});
  ASSERT_EQ(r.status, QpStatus::kSolved);
  EXPECT_NEAR(r.x[0], 1, 1e-8);
  EXPECT_NEAR(r.x[1], -1, 1e-8);
  // Upper bound binds on x0 (multiplier +), lower on x1 (multiplier -): 2(x - c) + y = 0.
  EXPECT_NEAR(r.bound_multipliers[0], 4, 1e-6);
  EXPECT_NEAR(r.bound_multipliers[1], -2, 1e-6);
}

TEST(DenseQp, RowConstraintGivesTheProjectionOntoAHalfPlane) {
  // Nearest point to (2, 2) with x0 + x1 <= 1: (0.5, 0.5).
  QpProblem qp = unconstrained(2);
  qp.g << -2, -2;
  qp.A.resize(1, 2);
  qp.A << 1, 1;
  qp.lA.resize(1);
  qp.uA.resize(1);
  qp.lA << -kInf;
  qp.uA << 1;
  const QpResult r = solve_qp(qp, {});
  ASSERT_EQ(r.status, QpStatus::kSolved);
  EXPECT_NEAR(r.x[0], 0.5, 1e-8);
  EXPECT_NEAR(r.x[1], 0.5, 1e-8);
}

TEST(DenseQp, EqualityRowHolds) {
  QpProblem qp = unconstrained(3);
  qp.A.resize(1, 3);
  qp.A << 1, 2, 3;
  qp.lA = qp.uA = Eigen::VectorXd::Constant(1, 14);
  const QpResult r = solve_qp(qp, {});
  ASSERT_EQ(r.status, QpStatus::kSolved);
  // Minimum-norm solution of a'x = 14: x = 14 a / |a|^2 = (1, 2, 3).
  EXPECT_NEAR((r.x - Eigen::Vector3d(1, 2, 3)).norm(), 0, 1e-7);
}

TEST(DenseQp, InfeasibleConstraintsAreReported) {
  QpProblem qp = unconstrained(1);
  qp.lb.setConstant(0);
  qp.ub.setConstant(1);
  qp.A.resize(1, 1);
  qp.A << 1;
  qp.lA = qp.uA = Eigen::VectorXd::Constant(1, 5);
  const QpResult r = solve_qp(qp, {});
  EXPECT_NE(r.status, QpStatus::kSolved);
}

TEST(DenseQp, InconsistentSizesAreBadInput) {
  QpProblem qp = unconstrained(2);
  qp.g.resize(3);
  EXPECT_EQ(solve_qp(qp, {}).status, QpStatus::kBadInput);
  QpProblem crossed = unconstrained(1);
  crossed.lb.setConstant(1);
  crossed.ub.setConstant(0);
  EXPECT_EQ(solve_qp(crossed, {}).status, QpStatus::kBadInput);
}

// Random strictly convex QPs with boxes and rows: the result satisfies the KKT conditions.
TEST(DenseQp, RandomProblemsSatisfyKkt) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 12, m = 20;
    Eigen::MatrixXd l(n, n);
    for (int i = 0; i < n * n; ++i) l.data()[i] = normal(rng);
    QpProblem qp;
    qp.H = l * l.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    qp.g = Eigen::VectorXd::NullaryExpr(n, [&] { return 5 * normal(rng); });
    qp.lb = Eigen::VectorXd::Constant(n, -1);
    qp.ub = Eigen::VectorXd::Constant(n, 1);
    qp.A = Eigen::MatrixXd::NullaryExpr(m, n, [&] { return normal(rng); });
    qp.lA = Eigen::VectorXd::Constant(m, -2);
    qp.uA = Eigen::VectorXd::Constant(m, 2);
    const QpResult r = solve_qp(qp, {});
    ASSERT_EQ(r.status, QpStatus::kSolved) << "trial " << trial;
    const Eigen::VectorXd stationarity =
        qp.H * r.x + qp.g + r.bound_multipliers + qp.A.transpose() * r.row_multipliers;
    EXPECT_LT(stationarity.lpNorm<Eigen::Infinity>(), 1e-6) << "trial " << trial;
    const Eigen::VectorXd ax = qp.A * r.x;
    for (int i = 0; i < n; ++i) {
      EXPECT_LE(std::abs(r.x[i]), 1 + 1e-8);
      // Complementarity: a multiplier only where its side binds, with the right sign.
      // Complementarity: multiplier times the distance to its side vanishes, and the sign
      // names the side (+ upper, - lower).
      const double y = r.bound_multipliers[i];
      EXPECT_LT(std::abs(y) * (y > 0 ? 1 - r.x[i] : r.x[i] + 1), 1e-7) << "trial " << trial;
    }
    for (int i = 0; i < m; ++i) {
      EXPECT_LE(std::abs(ax[i]), 2 + 1e-8);
      const double y = r.row_multipliers[i];
      EXPECT_LT(std::abs(y) * (y > 0 ? 2 - ax[i] : ax[i] + 2), 1e-7) << "trial " << trial;
    }
  }
}

}  // namespace
}  // namespace zeus::reference
