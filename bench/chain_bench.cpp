// Dynamics of a 6-joint serial chain (tests/data/robots/test_chain6.urdf: 4 revolute, 2 prismatic
// joints, general geometry): M(q) by the CRBA, C(q, qd) qd + g(q) by the RNEA and g(q), the three
// quantities a simulator step or an identification residual needs. The target: <= 2 us for
// the three together (BM_ChainMCqdG). The state changes each iteration so nothing is hoisted.
// The shipped 6-DoF arm (configs/robots/puma560.*): the same three (BM_Puma560MCqdG) and the
// plant's M and F with its three flexible joints, 9 coordinates (BM_Puma560PlantDynamics).
// The *Kernel benchmarks: the same three by the simulator's double kernel with its constants
// precomputed (model/chain_kernel.hpp), and the PUMA plant's accelerations by it
// (BM_Puma560PlantAccelerationsKernel: M, every force and the solve, what one RK4 stage needs;
// every angle changes per iteration, as in an RK4 stage where no joint is held).
#include <benchmark/benchmark.h>

#include <string>

#include "pbtune/io/robot_plant.hpp"
#include "pbtune/io/urdf_plant.hpp"
#include "pbtune/model/chain_kernel.hpp"

namespace {

pbtune::SerialChain<double> Chain() {
  pbtune::SerialChain<double> c =
      pbtune::LoadUrdfChain(std::string(PBTUNE_SOURCE_DIR) + "/tests/data/robots/test_chain6.urdf")
          .chain;
  c.gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
  return c;
}

void BM_ChainMCqdG(benchmark::State& state) {
  const pbtune::SerialChain<double> c = Chain();
  double q[6] = {0.1, -0.4, 0.05, 1.2, 0.02, -0.7}, v[6] = {0.3, -0.2, 0.1, 0.5, -0.05, 1.0};
  double M[36], h[6], g[6];
  for (auto _ : state) {
    pbtune::DynamicsTermsInto(c, q, v, M, h, g);
    benchmark::DoNotOptimize(M);
    benchmark::DoNotOptimize(h);
    benchmark::DoNotOptimize(g);
    q[0] += 1e-6;
  }
}
BENCHMARK(BM_ChainMCqdG);

// The same three by the three separate calls (each computes the joint transforms again).
void BM_ChainMCqdGSeparately(benchmark::State& state) {
  const pbtune::SerialChain<double> c = Chain();
  double q[6] = {0.1, -0.4, 0.05, 1.2, 0.02, -0.7}, v[6] = {0.3, -0.2, 0.1, 0.5, -0.05, 1.0};
  double M[36], h[6], g[6];
  for (auto _ : state) {
    pbtune::MassMatrixInto(c, q, M);
    pbtune::BiasForcesInto(c, q, v, h);
    pbtune::GravityInto(c, q, g);
    benchmark::DoNotOptimize(M);
    benchmark::DoNotOptimize(h);
    benchmark::DoNotOptimize(g);
    q[0] += 1e-6;
  }
}
BENCHMARK(BM_ChainMCqdGSeparately);

void BM_ChainMassMatrix(benchmark::State& state) {
  const pbtune::SerialChain<double> c = Chain();
  double q[6] = {0.1, -0.4, 0.05, 1.2, 0.02, -0.7}, M[36];
  for (auto _ : state) {
    pbtune::MassMatrixInto(c, q, M);
    benchmark::DoNotOptimize(M);
    q[0] += 1e-6;
  }
}
BENCHMARK(BM_ChainMassMatrix);

void BM_ChainRnea(benchmark::State& state) {
  const pbtune::SerialChain<double> c = Chain();
  double q[6] = {0.1, -0.4, 0.05, 1.2, 0.02, -0.7}, v[6] = {0.3, -0.2, 0.1, 0.5, -0.05, 1.0}, h[6];
  for (auto _ : state) {
    pbtune::BiasForcesInto(c, q, v, h);
    benchmark::DoNotOptimize(h);
    q[0] += 1e-6;
  }
}
BENCHMARK(BM_ChainRnea);

void BM_Puma560MCqdG(benchmark::State& state) {
  pbtune::SerialChain<double> c =
      pbtune::LoadUrdfChain(std::string(PBTUNE_SOURCE_DIR) + "/configs/robots/puma560.urdf").chain;
  c.gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
  double q[6] = {0.1, 0.8, 3.0, 0.05, 0.7, -0.2}, v[6] = {0.3, -0.2, 0.1, 0.5, -0.05, 1.0};
  double M[36], h[6], g[6];
  for (auto _ : state) {
    pbtune::DynamicsTermsInto(c, q, v, M, h, g);
    benchmark::DoNotOptimize(M);
    benchmark::DoNotOptimize(h);
    benchmark::DoNotOptimize(g);
    q[0] += 1e-6;
  }
}
BENCHMARK(BM_Puma560MCqdG);

void BM_Puma560PlantDynamics(benchmark::State& state) {
  const pbtune::UrdfPlant p =
      pbtune::LoadUrdfPlant(std::string(PBTUNE_SOURCE_DIR) + "/configs/robots/puma560.yaml");
  double q[9] = {0.1, 0.8, 3.0, 0.1001, 0.7995, 3.0002, 0.05, 0.7, -0.2};
  double v[9] = {0.3, -0.2, 0.1, 0.31, -0.21, 0.1, 0.5, -0.05, 1.0}, tau[9] = {0};
  double M[81], F[9];
  for (auto _ : state) {
    pbtune::ChainPlantDynamicsInto(p.params, q, v, tau, M, F);
    benchmark::DoNotOptimize(M);
    benchmark::DoNotOptimize(F);
    q[0] += 1e-6;
  }
}
BENCHMARK(BM_Puma560PlantDynamics);

void BM_ChainMCqdGKernel(benchmark::State& state) {
  const pbtune::ChainKernel c(Chain());
  double q[6] = {0.1, -0.4, 0.05, 1.2, 0.02, -0.7}, v[6] = {0.3, -0.2, 0.1, 0.5, -0.05, 1.0};
  double M[36], h[6], g[6];
  for (auto _ : state) {
    c.TermsInto(q, v, M, h, g);
    benchmark::DoNotOptimize(M);
    benchmark::DoNotOptimize(h);
    benchmark::DoNotOptimize(g);
    q[0] += 1e-6;
  }
}
BENCHMARK(BM_ChainMCqdGKernel);

void BM_Puma560MCqdGKernel(benchmark::State& state) {
  pbtune::SerialChain<double> chain =
      pbtune::LoadUrdfChain(std::string(PBTUNE_SOURCE_DIR) + "/configs/robots/puma560.urdf").chain;
  chain.gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
  const pbtune::ChainKernel c(chain);
  double q[6] = {0.1, 0.8, 3.0, 0.05, 0.7, -0.2}, v[6] = {0.3, -0.2, 0.1, 0.5, -0.05, 1.0};
  double M[36], h[6], g[6];
  for (auto _ : state) {
    c.TermsInto(q, v, M, h, g);
    benchmark::DoNotOptimize(M);
    benchmark::DoNotOptimize(h);
    benchmark::DoNotOptimize(g);
    q[0] += 1e-6;
  }
}
BENCHMARK(BM_Puma560MCqdGKernel);

void BM_Puma560PlantAccelerationsKernel(benchmark::State& state) {
  const pbtune::Plant plant = pbtune::PlantFromUrdf(
      pbtune::LoadUrdfPlant(std::string(PBTUNE_SOURCE_DIR) + "/configs/robots/puma560.yaml"));
  const pbtune::ChainPlantKernel k(plant.params);
  double q[9] = {0.1, 0.8, 3.0, 0.1001, 0.7995, 3.0002, 0.05, 0.7, -0.2};
  double v[9] = {0.3, -0.2, 0.1, 0.31, -0.21, 0.1, 0.5, -0.05, 1.0}, tau[9] = {0};
  bool stuck[9] = {false};
  double a[9], stick[9];
  for (auto _ : state) {
    k.Accelerations(q, v, tau, stuck, a, stick);
    benchmark::DoNotOptimize(a);
    for (double& x : q) x += 1e-6;  // every angle: the kernel keeps the last sines and cosines
  }
}
BENCHMARK(BM_Puma560PlantAccelerationsKernel);

}  // namespace

BENCHMARK_MAIN();
