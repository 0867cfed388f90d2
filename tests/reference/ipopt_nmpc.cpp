#include "ipopt_nmpc.hpp"

#include <ceres/jet.h>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <array>
#include <cmath>

namespace zeus::reference::testing {
namespace {

using Ipopt::Index;
using Ipopt::Number;
using Jet = ceres::Jet<double, 6>;
constexpr double kInf = 2e19;

// Variables per step k: a_k, delta_k, then x_k+1 (x, y, heading, v): 6 per step.
// Constraints per step k: the model (4 rows), jerk, steering rate, lateral acceleration.
class BicycleNlp final : public Ipopt::TNLP {
 public:
  BicycleNlp(const NmpcConfig& c, const NmpcProblem& p, IpoptNmpcResult& out)
      : c_(c), p_(p), n_(c.horizon), out_(out) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = 6 * n_;
    m = 7 * n_;
    nnz_jac = 0;
    for (int k = 0; k < n_; ++k)
      nnz_jac += 4 * (1 + 2 + (k > 0 ? 4 : 0)) + 2 * (k > 0 ? 2 : 1) + (k > 0 ? 2 : 1);
    nnz_h = 0;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index, Number* xl, Number* xu, Index, Number* gl, Number* gu) override {
    const NmpcLimits& l = c_.limits;
    for (int k = 0; k < n_; ++k) {
      Number* lo = xl + 6 * k;
      Number* hi = xu + 6 * k;
      lo[0] = l.accel_min, hi[0] = l.accel_max;
      lo[1] = -l.steer_max, hi[1] = l.steer_max;
      for (int i = 2; i < 5; ++i) lo[i] = -kInf, hi[i] = kInf;
      lo[5] = l.speed_min, hi[5] = l.speed_max;
      for (int i = 0; i < 4; ++i) gl[7 * k + i] = gu[7 * k + i] = 0;
      gl[7 * k + 4] = -l.jerk_max * c_.dt, gu[7 * k + 4] = l.jerk_max * c_.dt;
      gl[7 * k + 5] = -l.steer_rate_max * c_.dt, gu[7 * k + 5] = l.steer_rate_max * c_.dt;
      gl[7 * k + 6] = -l.lat_accel_max, gu[7 * k + 6] = l.lat_accel_max;
    }
    return true;
  }

  bool get_starting_point(Index, bool, Number* z, bool, Number*, Number*, Index, bool,
                          Number*) override {
    std::array<double, 4> x = as_array(p_.x0);
    for (int k = 0; k < n_; ++k) {
      z[6 * k] = 0;
      z[6 * k + 1] = 0;
      x = bicycle_step<double>(x, {0.0, 0.0}, c_.wheelbase_m, c_.dt);
      for (int i = 0; i < 4; ++i) z[6 * k + 2 + i] = x[i];
    }
    return true;
  }

  bool eval_f(Index, const Number* z, bool, Number& f) override {
    f = 0;
    for (int k = 0; k < n_; ++k) {
      const Number* x = z + 6 * k + 2;
      const double w = k + 1 == n_ ? c_.weights.terminal : 1.0;
      const std::array<double, 4> e = errors(k, x);
      f += w * (c_.weights.longitudinal * e[0] * e[0] + c_.weights.lateral * e[1] * e[1] +
                c_.weights.heading * e[2] * e[2] + c_.weights.speed * e[3] * e[3]);
      const double da = z[6 * k] - previous(z, k, 0), dd = z[6 * k + 1] - previous(z, k, 1);
      f += c_.weights.accel_change * da * da + c_.weights.steer_change * dd * dd;
    }
    return true;
  }

  bool eval_grad_f(Index n, const Number* z, bool, Number* grad) override {
    for (Index i = 0; i < n; ++i) grad[i] = 0;
    for (int k = 0; k < n_; ++k) {
      const Number* x = z + 6 * k + 2;
      const double w = k + 1 == n_ ? c_.weights.terminal : 1.0;
      const std::array<double, 4> e = errors(k, x);
      const double heading = p_.reference[static_cast<std::size_t>(k)].heading;
      const double ch = std::cos(heading), sh = std::sin(heading);
      const double glon = 2 * w * c_.weights.longitudinal * e[0];
      const double glat = 2 * w * c_.weights.lateral * e[1];
      grad[6 * k + 2] += glon * ch - glat * sh;
      grad[6 * k + 3] += glon * sh + glat * ch;
      grad[6 * k + 4] += 2 * w * c_.weights.heading * e[2];
      grad[6 * k + 5] += 2 * w * c_.weights.speed * e[3];
      for (int j = 0; j < 2; ++j) {
        const double r = j == 0 ? c_.weights.accel_change : c_.weights.steer_change;
        const double d = 2 * r * (z[6 * k + j] - previous(z, k, j));
        grad[6 * k + j] += d;
        if (k > 0) grad[6 * (k - 1) + j] -= d;
      }
    }
    return true;
  }

  bool eval_g(Index, const Number* z, bool, Index, Number* g) override {
    for (int k = 0; k < n_; ++k) {
      const std::array<double, 4> xk = state(z, k);
      const std::array<double, 4> next =
          bicycle_step<double>(xk, {z[6 * k], z[6 * k + 1]}, c_.wheelbase_m, c_.dt);
      for (int i = 0; i < 4; ++i) g[7 * k + i] = z[6 * k + 2 + i] - next[i];
      g[7 * k + 4] = z[6 * k] - previous(z, k, 0);
      g[7 * k + 5] = z[6 * k + 1] - previous(z, k, 1);
      g[7 * k + 6] = xk[3] * xk[3] * std::tan(z[6 * k + 1]) / c_.wheelbase_m;
    }
    return true;
  }

  bool eval_jac_g(Index, const Number* z, bool, Index, Index, Index* rows, Index* cols,
                  Number* values) override {
    Index e = 0;
    auto put = [&](Index r, Index col, double v) {
      if (values) {
        values[e] = v;
      } else {
        rows[e] = r;
        cols[e] = col;
      }
      ++e;
    };
    for (int k = 0; k < n_; ++k) {
      std::array<Jet, 4> xj;
      std::array<Jet, 2> uj{};
      std::array<double, 4> xk{};
      if (z) xk = state(z, k);
      for (int i = 0; i < 4; ++i) xj[i] = Jet(xk[i], i);
      if (z) uj = {Jet(z[6 * k], 4), Jet(z[6 * k + 1], 5)};
      const std::array<Jet, 4> next = bicycle_step(xj, uj, c_.wheelbase_m, c_.dt);
      for (int i = 0; i < 4; ++i) {
        const Index r = 7 * k + i;
        put(r, 6 * k + 2 + i, 1);
        for (int j = 0; j < 2; ++j) put(r, 6 * k + j, -next[i].v[4 + j]);
        if (k > 0)
          for (int j = 0; j < 4; ++j) put(r, 6 * (k - 1) + 2 + j, -next[i].v[j]);
      }
      for (int j = 0; j < 2; ++j) {
        put(7 * k + 4 + j, 6 * k + j, 1);
        if (k > 0) put(7 * k + 4 + j, 6 * (k - 1) + j, -1);
      }
      const double v = xk[3];
      const double steer = z ? z[6 * k + 1] : 0;
      const double cs = std::cos(steer);
      put(7 * k + 6, 6 * k + 1, v * v / (c_.wheelbase_m * cs * cs));
      if (k > 0) put(7 * k + 6, 6 * (k - 1) + 5, 2 * v * std::tan(steer) / c_.wheelbase_m);
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index, const Number* z, const Number*,
                         const Number*, Index, const Number*, const Number*, Number obj,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    out_.solved = status == Ipopt::SUCCESS;
    out_.objective = obj;
    out_.inputs.clear();
    out_.states.clear();
    for (int k = 0; k < n_; ++k) {
      out_.inputs.push_back({z[6 * k], z[6 * k + 1]});
      out_.states.push_back(as_state(state(z, k + 1)));
    }
  }

 private:
  std::array<double, 4> state(const Number* z, int k) const {
    if (k == 0) return as_array(p_.x0);
    const Number* x = z + 6 * (k - 1) + 2;
    return {x[0], x[1], x[2], x[3]};
  }
  double previous(const Number* z, int k, int j) const {
    if (k > 0) return z[6 * (k - 1) + j];
    return j == 0 ? p_.previous.accel : p_.previous.steer;
  }
  // Longitudinal, lateral, heading and speed error of x_k+1 in its reference's frame.
  std::array<double, 4> errors(int k, const Number* x) const {
    const VehicleState& r = p_.reference[static_cast<std::size_t>(k)];
    const double dx = x[0] - r.x, dy = x[1] - r.y;
    const double ch = std::cos(r.heading), sh = std::sin(r.heading);
    return {ch * dx + sh * dy, -sh * dx + ch * dy, x[2] - r.heading, x[3] - r.speed};
  }

  const NmpcConfig& c_;
  const NmpcProblem& p_;
  int n_;
  IpoptNmpcResult& out_;
};

}  // namespace

IpoptNmpcResult solve_with_ipopt(const NmpcConfig& config, const NmpcProblem& problem,
                                 double tolerance) {
  IpoptNmpcResult out;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetNumericValue("tol", tolerance);
  app->Options()->SetIntegerValue("max_iter", 3000);
  // Only a converged answer is a reference: no early stop at the "acceptable" level.
  app->Options()->SetNumericValue("acceptable_tol", tolerance);
  app->Options()->SetIntegerValue("acceptable_iter", 3000);
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetIntegerValue("limited_memory_max_history", 50);
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    out.status = "initialisation failed";
    return out;
  }
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = new BicycleNlp(config, problem, out);
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);
  out.status = "Ipopt status " + std::to_string(static_cast<int>(status));
  out.solved = out.solved && status == Ipopt::Solve_Succeeded;
  if (Ipopt::IsValid(app->Statistics())) out.iterations = app->Statistics()->IterationCount();
  return out;
}

}  // namespace zeus::reference::testing
