// M, C qd and g of a URDF chain at `repeats` states (DynamicsTermsInto), for callgrind instruction
// counts of the chain dynamics (docs/performance.md, "Chain dynamics"): the difference between two
// repeat counts divided by the difference of the counts is the cost of one call, without the
// loading. Usage: pbtune_chain_repeat <file.urdf> <repeats> [kernel]; with `kernel` the same three
// by ChainKernel::TermsInto (model/chain_kernel.hpp, the simulator's double path). Prints a
// checksum (so that nothing is optimised away), nothing else.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "pbtune/io/urdf_plant.hpp"
#include "pbtune/model/chain_kernel.hpp"

int main(int argc, char** argv) {
  if (argc != 3 && !(argc == 4 && std::string(argv[3]) == "kernel")) {
    std::fprintf(stderr, "usage: pbtune_chain_repeat <file.urdf> <repeats> [kernel]\n");
    return 2;
  }
  pbtune::SerialChain<double> c = pbtune::LoadUrdfChain(argv[1]).chain;
  c.gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
  const long repeats = std::atol(argv[2]);
  const int n = c.dof();
  double q[pbtune::kMaxChainDof], v[pbtune::kMaxChainDof];
  double M[pbtune::kMaxChainDof * pbtune::kMaxChainDof], h[pbtune::kMaxChainDof],
      g[pbtune::kMaxChainDof];
  for (int i = 0; i < n; ++i) q[i] = 0.1 * (i + 1), v[i] = 0.2 - 0.05 * i;
  const bool kernel = argc == 4;
  const pbtune::ChainKernel fast(c);
  double sum = 0.0;
  for (long k = 0; k < repeats; ++k) {
    if (kernel) {
      fast.TermsInto(q, v, M, h, g);
    } else {
      pbtune::DynamicsTermsInto(c, q, v, M, h, g);
    }
    sum += M[n * n - 1] + h[0] + g[n - 1];
    q[0] += 1e-6;
  }
  std::printf("%.17g\n", sum);
  return 0;
}
