// The floor: the physics of one rig-like Experiment 1 run written as one plain C++ loop, without
// pbtune's machinery (no modes, no event location, no configurable scenarios or recording), for
// comparison with SimulateConfigScenario/exp1_red_rig. The 2DSFJ of configs/paper/exp1_red.yaml
// (parameters, friction, limits, encoder and lag gains read from it): 10 states (8 plant, 2 lag),
// RK4 at 1 ms, the law sampled at 1 kHz on quantised motor angles, Coulomb-Stribeck friction
// with the direction frozen over a step, a motor at rest held while its force is inside the
// breakaway band, a velocity that changes sign inside a step set to 0 (no cut of the step), and
// every sample recorded (t, q, qdot, u, x_c, H_d). Not pbtune's hybrid semantics: a floor for the
// arithmetic, not a reference for the trajectory.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "pbtune/io/config.hpp"

namespace {

struct Physics {
  double a12, a2, b, inertia[2], spring[2], damping[4];
  double fc[2], dfs[2], vs[2], fs[2];  // motors' friction
};

// dx of the plant (8 states); stuck motors are held (their net force in hold).
inline void Rhs(const Physics& p, const double* x, const double* u, const int* dir,
                const bool* stuck, double* dx, double* hold) {
  const double* q = x;
  const double* v = x + 4;
  const double c = std::cos(q[1]), s = std::sin(q[1]);
  double F[4];
  for (int i = 0; i < 4; ++i) F[i] = -p.damping[i] * v[i];
  for (int j = 0; j < 2; ++j) {
    if (dir[j] != 0) {
      const double r = v[2 + j] / p.vs[j];
      F[2 + j] -= dir[j] * (p.fc[j] + p.dfs[j] * std::exp(-r * r));
    }
    F[2 + j] += u[j];
  }
  const double m00 = p.a12 + 2.0 * p.b * c, m01 = p.a2 + p.b * c, m11 = p.a2, bs = p.b * s;
  const double f0 = p.spring[0] * (q[0] - q[2]), f1 = p.spring[1] * (q[1] - q[3]);
  F[0] += bs * (2.0 * v[0] * v[1] + v[1] * v[1]) - f0;
  F[1] += -bs * v[0] * v[0] - f1;
  F[2] += f0;
  F[3] += f1;
  const double det = m00 * m11 - m01 * m01;
  dx[4] = (m11 * F[0] - m01 * F[1]) / det;
  dx[5] = (m00 * F[1] - m01 * F[0]) / det;
  for (int j = 0; j < 2; ++j) {
    hold[j] = F[2 + j];
    dx[6 + j] = stuck[j] ? 0.0 : F[2 + j] / p.inertia[j];
  }
  dx[0] = v[0], dx[1] = v[1], dx[2] = stuck[0] ? 0.0 : v[2], dx[3] = stuck[1] ? 0.0 : v[3];
}

void PlainReferenceLoop(benchmark::State& state) {
  const pbtune::SimulateConfig cfg =
      pbtune::LoadSimulateConfig(std::string(PBTUNE_SOURCE_DIR) + "/configs/paper/exp1_red.yaml");
  const pbtune::PlantParams<double>& pp = cfg.plant.params;
  Physics p{};
  p.a12 = pp.a1 + pp.a2, p.a2 = pp.a2, p.b = pp.b;
  for (int j = 0; j < 2; ++j) {
    p.inertia[j] = pp.motor_inertia[j], p.spring[j] = pp.spring[j];
    const pbtune::DryFriction<double>& f = pp.friction[2 + j];
    p.fc[j] = f.coulomb, p.fs[j] = f.breakaway, p.dfs[j] = f.breakaway - f.coulomb;
    p.vs[j] = f.stribeck_velocity;
  }
  for (int i = 0; i < 4; ++i) p.damping[i] = pp.damping(i, i);
  const pbtune::LagGains& g = cfg.controller.lag;
  const pbtune::Scenario& sc = cfg.FindScenario("step");
  const double h = 1.0 / cfg.options.sample_rate;
  const long steps = std::lround(sc.duration / h);
  double decay[2], res[2], limit[2];
  for (int j = 0; j < 2; ++j) {
    decay[j] = std::exp(-g.R_c[j] * g.K_I[j] * h);
    res[j] = cfg.plant.encoder.resolution[2 + j];
    limit[j] = cfg.plant.actuator.limit[j];
  }
  const std::size_t ns = static_cast<std::size_t>(steps) + 1;
  std::vector<double> rt(ns), rq(4 * ns), rv(4 * ns), ru(2 * ns), rxc(2 * ns), rhd(ns);
  for (auto _ : state) {
    double x[8] = {}, xc[2] = {};
    for (long k = 0;; ++k) {
      double e[2], u[2];
      for (int j = 0; j < 2; ++j) {
        e[j] = res[j] * std::round(x[2 + j] / res[j]) - sc.target[j];
        u[j] = std::clamp(-g.K_P[j] * e[j] - g.K_I[j] * (xc[j] - e[j]), -limit[j], limit[j]);
      }
      const double c = std::cos(x[1]);
      const double* v = x + 4;
      const double kinetic =
          0.5 * ((p.a12 + 2.0 * p.b * c) * v[0] * v[0] + 2.0 * (p.a2 + p.b * c) * v[0] * v[1] +
                 p.a2 * v[1] * v[1] + p.inertia[0] * v[2] * v[2] + p.inertia[1] * v[3] * v[3]);
      const double d0 = x[0] - x[2], d1 = x[1] - x[3];
      double storage = 0.0;
      for (int j = 0; j < 2; ++j) {
        const double z = xc[j] - e[j];
        storage += 0.5 * (g.K_P[j] * e[j] * e[j] + g.K_I[j] * z * z);
      }
      const std::size_t r = static_cast<std::size_t>(k);
      rt[r] = static_cast<double>(k) * h;
      for (int i = 0; i < 4; ++i) rq[4 * r + i] = x[i], rv[4 * r + i] = x[4 + i];
      ru[2 * r] = u[0], ru[2 * r + 1] = u[1], rxc[2 * r] = xc[0], rxc[2 * r + 1] = xc[1];
      rhd[r] = kinetic + 0.5 * (p.spring[0] * d0 * d0 + p.spring[1] * d1 * d1) + storage;
      if (k == steps) break;
      int dir[2] = {};
      bool stuck[2] = {};
      for (int j = 0; j < 2; ++j) {
        if (x[6 + j] == 0.0)
          stuck[j] = true;
        else
          dir[j] = x[6 + j] > 0.0 ? 1 : -1;
      }
      double k1[8], k2[8], k3[8], k4[8], y[8], hold[2];
      Rhs(p, x, u, dir, stuck, k1, hold);
      for (int j = 0; j < 2; ++j) {
        if (stuck[j] && std::abs(hold[j]) > p.fs[j]) {
          stuck[j] = false, dir[j] = hold[j] > 0.0 ? 1 : -1;
          Rhs(p, x, u, dir, stuck, k1, hold);
        }
      }
      for (int i = 0; i < 8; ++i) y[i] = x[i] + 0.5 * h * k1[i];
      Rhs(p, y, u, dir, stuck, k2, hold);
      for (int i = 0; i < 8; ++i) y[i] = x[i] + 0.5 * h * k2[i];
      Rhs(p, y, u, dir, stuck, k3, hold);
      for (int i = 0; i < 8; ++i) y[i] = x[i] + h * k3[i];
      Rhs(p, y, u, dir, stuck, k4, hold);
      for (int i = 0; i < 8; ++i) x[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
      for (int j = 0; j < 2; ++j) {
        if (dir[j] != 0 && x[6 + j] * dir[j] < 0.0) x[6 + j] = 0.0;
      }
      for (int j = 0; j < 2; ++j) xc[j] = e[j] + (xc[j] - e[j]) * decay[j];
    }
    benchmark::DoNotOptimize(rq.back());
    benchmark::DoNotOptimize(rhd.back());
  }
  state.counters["rk4_steps"] = static_cast<double>(steps);
}

}  // namespace

BENCHMARK(PlainReferenceLoop)->Unit(benchmark::kMicrosecond);
// Fixed iteration counts for callgrind (scripts/performance.sh: the count of 11 runs minus that
// of 1 run, divided by 10, leaves out loading the config).
BENCHMARK(PlainReferenceLoop)->Iterations(1);
BENCHMARK(PlainReferenceLoop)->Iterations(11);
