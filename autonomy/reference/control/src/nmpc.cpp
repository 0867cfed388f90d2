#include "zeus/reference/control/nmpc.hpp"

#include <ceres/jet.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace zeus::reference {

const char* to_string(NmpcStatus status) {
  switch (status) {
    case NmpcStatus::kSolved:
      return "solved";
    case NmpcStatus::kIterationLimit:
      return "SQP iteration limit";
    case NmpcStatus::kQpFailed:
      return "QP failed";
    case NmpcStatus::kBadInput:
      return "bad input";
  }
  return "?";
}

namespace {

using Jet = ceres::Jet<double, 6>;

double wrap(double a) {
  a = std::remainder(a, 2 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2 * std::numbers::pi : a;
}

// Position, heading and speed error of a state against its reference, weighted: e'Qe.
Eigen::Matrix4d stage_weight(const NmpcWeights& w, const VehicleState& ref, double factor) {
  const double c = std::cos(ref.heading), s = std::sin(ref.heading);
  Eigen::Matrix4d q = Eigen::Matrix4d::Zero();
  const Eigen::Vector2d along(c, s), left(-s, c);
  q.topLeftCorner<2, 2>() =
      w.longitudinal * along * along.transpose() + w.lateral * left * left.transpose();
  q(2, 2) = w.heading;
  q(3, 3) = w.speed;
  return factor * q;
}

Eigen::Vector4d stage_error(const VehicleState& x, const VehicleState& ref) {
  return {x.x - ref.x, x.y - ref.y, wrap(x.heading - ref.heading), x.speed - ref.speed};
}

double lat_accel(double v, double steer, double wheelbase) {
  return v * v * std::tan(steer) / wheelbase;
}

// The reference's headings moved by whole turns so that the first is within pi of x0's.
NmpcProblem aligned(const NmpcProblem& p) {
  NmpcProblem out = p;
  if (out.reference.empty()) return out;
  const double turns =
      std::round((out.reference.front().heading - p.x0.heading) / (2 * std::numbers::pi));
  for (VehicleState& r : out.reference) r.heading -= turns * 2 * std::numbers::pi;
  return out;
}

ControlInput clamp_input(const ControlInput& u, const NmpcLimits& l) {
  return {std::clamp(u.accel, l.accel_min, l.accel_max),
          std::clamp(u.steer, -l.steer_max, l.steer_max)};
}

bool valid(const NmpcConfig& c, const NmpcProblem& p) {
  const auto finite = [](const VehicleState& s) {
    return std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.heading) &&
           std::isfinite(s.speed);
  };
  if (c.horizon < 1 || !(c.dt > 0) || !(c.wheelbase_m > 0)) return false;
  if (p.reference.size() != static_cast<std::size_t>(c.horizon)) return false;
  if (!finite(p.x0) || !std::isfinite(p.previous.accel) || !std::isfinite(p.previous.steer))
    return false;
  return std::all_of(p.reference.begin(), p.reference.end(), finite);
}

// Everything one SQP iteration needs about the current inputs: the rollout, its
// linearisation condensed into S (d x_k+1 / dU), and the QP in the input step.
struct Linearisation {
  std::vector<VehicleState> states;  // N + 1
  Eigen::MatrixXd S;                 // 4N x 2N
};

Linearisation linearise(const NmpcConfig& c, const VehicleState& x0,
                        const std::vector<ControlInput>& u) {
  const int n = c.horizon;
  Linearisation lin;
  lin.states.resize(static_cast<std::size_t>(n) + 1);
  lin.states[0] = x0;
  lin.S = Eigen::MatrixXd::Zero(4 * n, 2 * n);
  for (int k = 0; k < n; ++k) {
    const VehicleState& xk = lin.states[static_cast<std::size_t>(k)];
    const std::array<double, 4> xa = as_array(xk);
    std::array<Jet, 4> xj;
    for (int i = 0; i < 4; ++i) xj[i] = Jet(xa[i], i);
    const std::array<Jet, 2> uj{Jet(u[static_cast<std::size_t>(k)].accel, 4),
                                Jet(u[static_cast<std::size_t>(k)].steer, 5)};
    const std::array<Jet, 4> next = bicycle_step(xj, uj, c.wheelbase_m, c.dt);
    Eigen::Matrix4d a;
    Eigen::Matrix<double, 4, 2> b;
    std::array<double, 4> nv;
    for (int i = 0; i < 4; ++i) {
      nv[i] = next[i].a;
      for (int j = 0; j < 4; ++j) a(i, j) = next[i].v[j];
      for (int j = 0; j < 2; ++j) b(i, j) = next[i].v[4 + j];
    }
    lin.states[static_cast<std::size_t>(k) + 1] = as_state(nv);
    if (k > 0) lin.S.block(4 * k, 0, 4, 2 * k) = a * lin.S.block(4 * (k - 1), 0, 4, 2 * k);
    lin.S.block(4 * k, 2 * k, 4, 2) = b;
  }
  return lin;
}

Eigen::VectorXd to_vector(const std::vector<ControlInput>& u) {
  Eigen::VectorXd v(2 * static_cast<Eigen::Index>(u.size()));
  for (std::size_t k = 0; k < u.size(); ++k) {
    v[2 * static_cast<Eigen::Index>(k)] = u[k].accel;
    v[2 * static_cast<Eigen::Index>(k) + 1] = u[k].steer;
  }
  return v;
}

std::vector<ControlInput> to_inputs(const Eigen::VectorXd& v) {
  std::vector<ControlInput> u(static_cast<std::size_t>(v.size() / 2));
  for (std::size_t k = 0; k < u.size(); ++k)
    u[k] = {v[2 * static_cast<Eigen::Index>(k)], v[2 * static_cast<Eigen::Index>(k) + 1]};
  return u;
}

QpProblem build_qp(const NmpcConfig& c, const NmpcProblem& p, const std::vector<ControlInput>& u,
                   const Linearisation& lin) {
  const int n = c.horizon;
  const NmpcLimits& l = c.limits;
  const NmpcWeights& w = c.weights;
  const Eigen::VectorXd ubar = to_vector(u);
  QpProblem qp;

  // Tracking: sum over stages of (e_k + S_k dU)' Q_k (e_k + S_k dU).
  Eigen::MatrixXd qs(4 * n, 2 * n);
  Eigen::VectorXd qe(4 * n);
  for (int k = 1; k <= n; ++k) {
    const VehicleState& ref = p.reference[static_cast<std::size_t>(k) - 1];
    const Eigen::Matrix4d q = stage_weight(w, ref, k == n ? w.terminal : 1.0);
    qs.middleRows(4 * (k - 1), 4) = q * lin.S.middleRows(4 * (k - 1), 4);
    qe.segment(4 * (k - 1), 4) = q * stage_error(lin.states[static_cast<std::size_t>(k)], ref);
  }
  // Input changes: D U - d0, with d0 holding the input applied last.
  Eigen::MatrixXd dmat = Eigen::MatrixXd::Identity(2 * n, 2 * n);
  for (int i = 2; i < 2 * n; ++i) dmat(i, i - 2) = -1;
  Eigen::VectorXd d0 = Eigen::VectorXd::Zero(2 * n);
  d0[0] = p.previous.accel;
  d0[1] = p.previous.steer;
  const Eigen::VectorXd r = Eigen::Vector2d(w.accel_change, w.steer_change).replicate(n, 1);
  const Eigen::VectorXd change = dmat * ubar - d0;

  qp.H = 2 * (lin.S.transpose() * qs + dmat.transpose() * r.asDiagonal() * dmat);
  qp.g = 2 * (lin.S.transpose() * qe + dmat.transpose() * r.cwiseProduct(change));

  qp.lb.resize(2 * n);
  qp.ub.resize(2 * n);
  for (int k = 0; k < n; ++k) {
    qp.lb[2 * k] = l.accel_min - ubar[2 * k];
    qp.ub[2 * k] = l.accel_max - ubar[2 * k];
    qp.lb[2 * k + 1] = -l.steer_max - ubar[2 * k + 1];
    qp.ub[2 * k + 1] = l.steer_max - ubar[2 * k + 1];
  }

  // Rows: jerk, steering rate, speed, lateral acceleration (N each).
  qp.A = Eigen::MatrixXd::Zero(4 * n, 2 * n);
  qp.lA.resize(4 * n);
  qp.uA.resize(4 * n);
  const double dj = l.jerk_max * c.dt, dd = l.steer_rate_max * c.dt;
  for (int k = 0; k < n; ++k) {
    qp.A.row(k) = dmat.row(2 * k);
    qp.lA[k] = -dj - change[2 * k];
    qp.uA[k] = dj - change[2 * k];
    qp.A.row(n + k) = dmat.row(2 * k + 1);
    qp.lA[n + k] = -dd - change[2 * k + 1];
    qp.uA[n + k] = dd - change[2 * k + 1];
    const double v_next = lin.states[static_cast<std::size_t>(k) + 1].speed;
    qp.A.row(2 * n + k) = lin.S.row(4 * k + 3);
    qp.lA[2 * n + k] = l.speed_min - v_next;
    qp.uA[2 * n + k] = l.speed_max - v_next;
    const double v = lin.states[static_cast<std::size_t>(k)].speed;
    const double steer = ubar[2 * k + 1];
    const double lat = lat_accel(v, steer, c.wheelbase_m);
    const double dlat_dv = 2 * v * std::tan(steer) / c.wheelbase_m;
    const double cs = std::cos(steer);
    const double dlat_dsteer = v * v / (c.wheelbase_m * cs * cs);
    if (k > 0) qp.A.row(3 * n + k) = dlat_dv * lin.S.row(4 * (k - 1) + 3);
    qp.A(3 * n + k, 2 * k + 1) += dlat_dsteer;
    qp.lA[3 * n + k] = -l.lat_accel_max - lat;
    qp.uA[3 * n + k] = l.lat_accel_max - lat;
  }
  return qp;
}

// Sum of every constraint's violation (the merit's penalty term) and the largest one.
std::pair<double, double> violations(const NmpcConfig& c, const NmpcProblem& p,
                                     const std::vector<ControlInput>& u,
                                     const std::vector<VehicleState>& x) {
  const NmpcLimits& l = c.limits;
  double sum = 0, worst = 0;
  auto add = [&](double value, double lo, double hi) {
    const double v = std::max({0.0, lo - value, value - hi});
    sum += v;
    worst = std::max(worst, v);
  };
  ControlInput prev = p.previous;
  for (std::size_t k = 0; k < u.size(); ++k) {
    add(u[k].accel, l.accel_min, l.accel_max);
    add(u[k].steer, -l.steer_max, l.steer_max);
    add(u[k].accel - prev.accel, -l.jerk_max * c.dt, l.jerk_max * c.dt);
    add(u[k].steer - prev.steer, -l.steer_rate_max * c.dt, l.steer_rate_max * c.dt);
    add(x[k + 1].speed, l.speed_min, l.speed_max);
    add(lat_accel(x[k].speed, u[k].steer, c.wheelbase_m), -l.lat_accel_max, l.lat_accel_max);
    prev = u[k];
  }
  return {sum, worst};
}

double objective_of(const NmpcConfig& c, const NmpcProblem& p, const std::vector<ControlInput>& u,
                    const std::vector<VehicleState>& x) {
  const NmpcWeights& w = c.weights;
  double j = 0;
  for (int k = 1; k <= c.horizon; ++k) {
    const VehicleState& ref = p.reference[static_cast<std::size_t>(k) - 1];
    const Eigen::Vector4d e = stage_error(x[static_cast<std::size_t>(k)], ref);
    j += e.dot(stage_weight(w, ref, k == c.horizon ? w.terminal : 1.0) * e);
  }
  ControlInput prev = p.previous;
  for (const ControlInput& uk : u) {
    j += w.accel_change * (uk.accel - prev.accel) * (uk.accel - prev.accel) +
         w.steer_change * (uk.steer - prev.steer) * (uk.steer - prev.steer);
    prev = uk;
  }
  return j;
}

}  // namespace

std::vector<VehicleState> rollout(const NmpcConfig& config, const VehicleState& x0,
                                  const std::vector<ControlInput>& inputs) {
  std::vector<VehicleState> x{x0};
  x.reserve(inputs.size() + 1);
  for (const ControlInput& u : inputs)
    x.push_back(as_state(bicycle_step<double>(as_array(x.back()), {u.accel, u.steer},
                                              config.wheelbase_m, config.dt)));
  return x;
}

double nmpc_objective(const NmpcConfig& config, const NmpcProblem& problem,
                      const std::vector<ControlInput>& inputs) {
  const NmpcProblem p = aligned(problem);
  return objective_of(config, p, inputs, rollout(config, p.x0, inputs));
}

double nmpc_violation(const NmpcConfig& config, const NmpcProblem& problem,
                      const std::vector<ControlInput>& inputs) {
  return violations(config, problem, inputs, rollout(config, problem.x0, inputs)).second;
}

Nmpc::Nmpc(NmpcConfig config) : config_(std::move(config)) {}

NmpcSolution Nmpc::solve(const NmpcProblem& raw,
                         const std::optional<std::vector<ControlInput>>& initial) {
  NmpcSolution out;
  const auto n = static_cast<std::size_t>(config_.horizon);
  if (!valid(config_, raw) || (initial && initial->size() != n)) return out;
  NmpcProblem p = aligned(raw);
  p.previous = clamp_input(p.previous, config_.limits);

  std::vector<ControlInput> u(n, ControlInput{0, p.previous.steer});
  if (initial) {
    u = *initial;
  } else if (warm_) {
    const double elapsed = (p.time - warm_->time) / config_.dt;
    const auto shift = static_cast<std::size_t>(std::clamp(std::round(elapsed), 0.0, 1e6));
    for (std::size_t k = 0; k < n; ++k) u[k] = warm_->inputs[std::min(k + shift, n - 1)];
  }
  for (ControlInput& uk : u) uk = clamp_input(uk, config_.limits);

  double rho = 10;
  std::vector<VehicleState> x = rollout(config_, p.x0, u);
  double merit = objective_of(config_, p, u, x) + rho * violations(config_, p, u, x).first;
  out.status = NmpcStatus::kIterationLimit;
  for (int it = 0; it < config_.max_sqp_iterations; ++it) {
    out.sqp_iterations = it + 1;
    const Linearisation lin = linearise(config_, p.x0, u);
    const QpProblem qp = build_qp(config_, p, u, lin);
    const QpResult step = solve_qp(qp, config_.qp);
    out.qp_iterations += step.iterations;
    if (step.status != QpStatus::kSolved) {
      out.status = NmpcStatus::kQpFailed;
      break;
    }
    rho = std::max(rho, 2 * std::max(step.bound_multipliers.lpNorm<Eigen::Infinity>(),
                                     step.row_multipliers.lpNorm<Eigen::Infinity>()));
    merit = objective_of(config_, p, u, x) + rho * violations(config_, p, u, x).first;
    // Backtracking on the l1 merit function.
    const Eigen::VectorXd ubar = to_vector(u);
    double alpha = 1;
    std::vector<ControlInput> trial;
    std::vector<VehicleState> trial_x;
    double trial_merit = merit;
    for (int halving = 0; halving < 12; ++halving, alpha *= 0.5) {
      trial = to_inputs(ubar + alpha * step.x);
      trial_x = rollout(config_, p.x0, trial);
      trial_merit = objective_of(config_, p, trial, trial_x) +
                    rho * violations(config_, p, trial, trial_x).first;
      if (trial_merit <= merit + 1e-12 * (1 + std::abs(merit))) break;
    }
    u = std::move(trial);
    x = std::move(trial_x);
    merit = trial_merit;
    if (alpha * step.x.lpNorm<Eigen::Infinity>() < config_.sqp_tolerance) {
      out.status = NmpcStatus::kSolved;
      break;
    }
  }
  out.inputs = u;
  out.predicted = x;
  out.objective = objective_of(config_, p, u, x);
  out.max_violation = violations(config_, p, u, x).second;
  warm_ = Warm{p.time, u};
  return out;
}

}  // namespace zeus::reference
