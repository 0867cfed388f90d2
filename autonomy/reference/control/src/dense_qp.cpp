#include "zeus/reference/control/dense_qp.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace zeus::reference {

const char* to_string(QpStatus status) {
  switch (status) {
    case QpStatus::kSolved:
      return "solved";
    case QpStatus::kMaxIterations:
      return "iteration limit";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kNotPositiveDefinite:
      return "Hessian not positive definite";
    case QpStatus::kBadInput:
      return "inconsistent sizes or bounds";
  }
  return "?";
}

namespace {

// One finite side of a bound or row: sign * value(x) <= limit, slack s = limit - sign * value.
struct Side {
  bool row = false;  // a row of A, else a bound of x
  int index = 0;
  double sign = 1;
  double limit = 0;
};

double max_step(const Eigen::VectorXd& v, const Eigen::VectorXd& dv) {
  double alpha = 1;
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (dv[i] < 0) alpha = std::min(alpha, -v[i] / dv[i]);
  return alpha;
}

bool consistent(const QpProblem& qp) {
  const Eigen::Index n = qp.H.rows();
  if (qp.H.cols() != n || qp.g.size() != n || qp.lb.size() != n || qp.ub.size() != n) return false;
  const Eigen::Index m = qp.A.rows();
  if (m > 0 && qp.A.cols() != n) return false;
  if (qp.lA.size() != m || qp.uA.size() != m) return false;
  return (qp.lb.array() <= qp.ub.array()).all() && (qp.lA.array() <= qp.uA.array()).all() &&
         qp.H.allFinite() && qp.g.allFinite() && qp.A.allFinite();
}

}  // namespace

QpResult solve_qp(const QpProblem& qp, const QpSettings& settings, const Eigen::VectorXd& x0) {
  QpResult result;
  if (!consistent(qp)) return result;
  const Eigen::Index n = qp.H.rows();
  const Eigen::Index m_rows = qp.A.rows();

  std::vector<Side> sides;
  sides.reserve(static_cast<std::size_t>(2 * (n + m_rows)));
  for (int j = 0; j < n; ++j) {
    if (std::isfinite(qp.lb[j])) sides.push_back({false, j, -1, -qp.lb[j]});
    if (std::isfinite(qp.ub[j])) sides.push_back({false, j, 1, qp.ub[j]});
  }
  for (int r = 0; r < m_rows; ++r) {
    if (std::isfinite(qp.lA[r])) sides.push_back({true, r, -1, -qp.lA[r]});
    if (std::isfinite(qp.uA[r])) sides.push_back({true, r, 1, qp.uA[r]});
  }
  const auto m = static_cast<Eigen::Index>(sides.size());

  Eigen::VectorXd x = x0.size() == n ? x0 : Eigen::VectorXd::Zero(n);
  Eigen::VectorXd s(m), z = Eigen::VectorXd::Ones(m);
  Eigen::VectorXd ax = m_rows > 0 ? Eigen::VectorXd(qp.A * x) : Eigen::VectorXd(0);
  auto value = [&](const Side& side, const Eigen::VectorXd& xv, const Eigen::VectorXd& axv) {
    return side.sign * (side.row ? axv[side.index] : xv[side.index]);
  };
  for (Eigen::Index i = 0; i < m; ++i)
    s[i] = std::max(sides[i].limit - value(sides[i], x, ax), 1.0);

  // C'v for a per-side vector v, split into its bound and row parts.
  auto scatter = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd bounds = Eigen::VectorXd::Zero(n);
    Eigen::VectorXd rows = Eigen::VectorXd::Zero(m_rows);
    for (Eigen::Index i = 0; i < m; ++i)
      (sides[i].row ? rows[sides[i].index] : bounds[sides[i].index]) += sides[i].sign * v[i];
    Eigen::VectorXd out = bounds;
    if (m_rows > 0) out += qp.A.transpose() * rows;
    return out;
  };

  const double scale_d = 1 + qp.g.lpNorm<Eigen::Infinity>();
  double scale_p = 1;
  for (const Side& side : sides) scale_p = std::max(scale_p, std::abs(side.limit));

  Eigen::VectorXd rp(m), rd(n), d(m), w(m), dx(n), ds(m), dz(m), adx(m_rows);
  Eigen::MatrixXd normal(n, n);
  Eigen::LLT<Eigen::MatrixXd> llt(n);
  result.status = QpStatus::kMaxIterations;
  for (int it = 0; it < settings.max_iterations; ++it) {
    result.iterations = it + 1;
    for (Eigen::Index i = 0; i < m; ++i) rp[i] = value(sides[i], x, ax) - sides[i].limit + s[i];
    rd = qp.H * x + qp.g + scatter(z);
    const double mu = m > 0 ? s.dot(z) / static_cast<double>(m) : 0;
    if (rd.lpNorm<Eigen::Infinity>() <= settings.tolerance * scale_d &&
        (m == 0 || rp.lpNorm<Eigen::Infinity>() <= settings.tolerance * scale_p) &&
        mu <= settings.tolerance) {
      result.status = QpStatus::kSolved;
      break;
    }
    if (z.size() > 0 && z.maxCoeff() > 1e12) {
      result.status = QpStatus::kInfeasible;
      break;
    }

    // Reduced normal matrix H + C' diag(z/s) C; a bound side adds to the diagonal only.
    d = z.cwiseQuotient(s);
    normal = qp.H;
    Eigen::VectorXd row_weight = Eigen::VectorXd::Zero(m_rows);
    for (Eigen::Index i = 0; i < m; ++i) {
      if (sides[i].row)
        row_weight[sides[i].index] += d[i];
      else
        normal(sides[i].index, sides[i].index) += d[i];
    }
    if (m_rows > 0) normal.noalias() += qp.A.transpose() * row_weight.asDiagonal() * qp.A;
    llt.compute(normal);
    if (llt.info() != Eigen::Success) {
      result.status = QpStatus::kNotPositiveDefinite;
      break;
    }

    // Solves for a complementarity target rc (s.*z - target), giving dx, ds, dz.
    auto newton = [&](const Eigen::VectorXd& rc) {
      w = (z.cwiseProduct(rp) - rc).cwiseQuotient(s);
      dx = llt.solve(-rd - scatter(w));
      if (m_rows > 0) adx = qp.A * dx;
      for (Eigen::Index i = 0; i < m; ++i) {
        const double cdx = value(sides[i], dx, adx);
        ds[i] = -rp[i] - cdx;
        dz[i] = (-rc[i] + z[i] * rp[i] + z[i] * cdx) / s[i];
      }
    };

    // Predictor (affine scaling), then Mehrotra's centring and second-order correction.
    Eigen::VectorXd rc = s.cwiseProduct(z);
    newton(rc);
    const double alpha_aff = std::min(max_step(s, ds), max_step(z, dz));
    const double mu_aff =
        m > 0 ? (s + alpha_aff * ds).dot(z + alpha_aff * dz) / static_cast<double>(m) : 0;
    const double sigma = mu > 0 ? std::pow(mu_aff / mu, 3) : 0;
    rc += ds.cwiseProduct(dz);
    rc.array() -= sigma * mu;
    newton(rc);
    const double alpha = std::min(1.0, 0.995 * std::min(max_step(s, ds), max_step(z, dz)));
    x += alpha * dx;
    s += alpha * ds;
    z += alpha * dz;
    if (m_rows > 0) ax = qp.A * x;
  }

  result.x = x;
  result.objective = 0.5 * x.dot(qp.H * x) + qp.g.dot(x);
  result.bound_multipliers = Eigen::VectorXd::Zero(n);
  result.row_multipliers = Eigen::VectorXd::Zero(m_rows);
  for (Eigen::Index i = 0; i < m; ++i)
    (sides[i].row ? result.row_multipliers[sides[i].index]
                  : result.bound_multipliers[sides[i].index]) += sides[i].sign * z[i];
  return result;
}

}  // namespace zeus::reference
