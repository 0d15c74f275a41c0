// The chain family's dynamics for T = double, with what is constant precomputed once per plant:
// the simulator's hot path for a URDF plant (as Quanser2DsfjKernel in plant.hpp is the 2DSFJ's).
// The templated functions of serial_chain.hpp and chain_plant.hpp stay the definition (and the
// path of ceres::Jet, whose inertial parameters are T); this kernel computes the same quantities
// in another order of floating-point operations, so it agrees with them to rounding (tested to
// 1e-12 relative, and with orocos-kdl to 1e-10).
//
// What is precomputed (RBDA = R. Featherstone, Rigid Body Dynamics Algorithms, Springer 2008):
// * each joint's frame turned so that its axis is z: body i's joint frame J_i has the axes
//   Ra_i of the body frame with Ra_i e_z = axis_i (Ra_i = 1 when the axis is z already). Joint i
//   then moves J_i by Rz(q_i) (revolute) or by q_i e_z (prismatic) after the fixed transform
//   from J_{i-1}: rotation Rf_i = Ra_{i-1}^T R0_i Ra_i, translation Ra_{i-1}^T p_i (R0_i, p_i:
//   the URDF origin). So a joint transform is X_i = rot(Rz(q_i)^T Rf_i^T) xlt(r_i): one sine and
//   cosine and two rows of a 3 x 3 matrix per revolute joint, and S_i = (e_z, 0) or (0, e_z),
//   so S^T f and I S pick entries instead of multiplying by the axis;
// * the kind of each fixed rotation Rf_i^T: one of the 24 signed permutations (DH-like frames:
//   twists of 0, +-90, 180 degrees; every joint of the shipped PUMA 560 and Pelican) or general.
//   For a signed permutation P, E = Rz(q)^T P is applied as the permutation with signs (no
//   arithmetic) and the turn by (cos q, sin q) (4 products), E^T I E as P^T (Rz I Rz^T) P, each
//   compiled per kind and chosen by one jump per joint; a general Rf keeps E formed (3 x 3
//   products). A rotation within kFixedRotationTolerance = 1e-14 of a signed permutation, entry
//   by entry, is taken as it (an rpy of 1.5707963267948966 leaves entries of about 1e-16 where
//   the twist has 0): a change of the model far below the 1e-12 to which the kernel agrees
//   with the templated path;
// * each body's inertia (m, h = m c, Ibar about the frame origin, RBDA eq. 2.63) in J_i;
// * the plant's coordinates of each joint, its drive, and the nonzero entries of D.
//
// Algorithms (as serial_chain.hpp): the RNEA (RBDA table 5.1) for C qd + g, the CRBA (table 6.2)
// for M, g from the composite inertias, then the free coordinates' block of M solved by LDL^T
// without pivoting. The RNEA's forward pass carries w, dw and the classical acceleration ac of
// each frame's origin (Luh, Walker and Paul's form), and the body force is written with
// Jacobi's identity as (Ibar dw + w x Ibar w + h x ac, m ac - h x dw - w x (h x w)): one
// transform and one cross product per body fewer than the spatial I a + v x* I v. The RNEA's
// backward pass and the composite inertias go in one pass, and of what crosses joint 1 only
// its projection on joint 0 is computed. A joint on its parent's origin (r = 0) is compiled
// without the translation's terms. The motors of flexible joints have a diagonal inertia
// (Spong's model, no coupling with the links in M), so they are solved one by one and only the
// links' block (at most 6 x 6 here) is factorised. The articulated-body algorithm is not used: a
// stuck coordinate is a row and column left out of the dense solve, which ABA can only do in its
// hybrid form, and for 6 joints the solve is the small part of the cost (docs/performance.md,
// "Chain dynamics").
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "pbtune/model/plant.hpp"
#include "pbtune/model/serial_chain.hpp"

namespace pbtune {

// The rigid-body chain (serial_chain.hpp) for double with its constants precomputed.
class ChainKernel {
 public:
  // chain.dof() <= kMaxChainDof; every axis nonzero (the loaders check both).
  explicit ChainKernel(const SerialChain<double>& chain);

  int dof() const { return static_cast<int>(bodies_.size()); }

  // M(q) (row-major dof x dof), h = C(q, qd) qd + g(q) and, when g is not null, g(q); N m (N),
  // kg m^2 (kg): as DynamicsTermsInto of serial_chain.hpp.
  void TermsInto(const double* q, const double* qd, double* M, double* h, double* g) const;
  // 1/2 qd^T M(q) qd + V_gravity(q), J: as the kinetic energy plus GravityPotential.
  double Energy(const double* q, const double* qd) const;

  // The fixed rotations with their own arithmetic: the 24 signed permutations (kinds 0..23,
  // 0 the identity); any other is kGeneral. A rotation within kFixedRotationTolerance of one,
  // entry by entry, is taken as that one (a URDF's rpy of 1.5707963267948966 gives entries of
  // 1e-16 where the DH twist has 0).
  static constexpr int kFixedRotations = 24;
  static constexpr int kGeneral = -1;
  static constexpr double kFixedRotationTolerance = 1e-14;
  // Per joint, the kind of its fixed rotation Rf^T (for tests and benchmarks).
  std::vector<int> FixedRotationKinds() const;

  // Kinematic and inertial constants of one joint and the body it moves, in its joint frame.
  struct Body {
    int kind;           // of Ef: 0..kFixedRotations - 1 or kGeneral
    double Ef[3][3];    // Rf^T: J_{i-1} coordinates -> J_i coordinates at q_i = 0
    double r[3];        // m, J_i's origin at q_i = 0 in J_{i-1} coordinates
    bool revolute;      // else prismatic
    bool shift;         // r != 0 or prismatic (else X_i is a rotation alone)
    double m;           // kg
    double h[3];        // kg m, m c in J_i
    double Ibar[3][3];  // kg m^2, about J_i's origin
  };

 private:
  friend class ChainPlantKernel;
  std::vector<Body> bodies_;
  double gravity_[3];  // m/s^2, base frame
};

// The sines and cosines of the last joint angles, by the angles' bits: a joint held by friction
// keeps its angle through the RK4 stages and steps, and a recorded sample's energy is taken at
// the state of the next step's first stage.
struct ChainTrigCache {
  std::uint64_t bits[kMaxChainDof];
  double s[kMaxChainDof], c[kMaxChainDof];
  ChainTrigCache() {
    for (int i = 0; i < kMaxChainDof; ++i) {
      bits[i] = 0x7ff8000000000001u;  // a NaN's, whose sine and cosine are NaN
      s[i] = c[i] = std::numeric_limits<double>::quiet_NaN();
    }
  }
};

// The chain plant (chain_plant.hpp with the damping of plant.hpp) for double: DynamicsInto
// followed by SolveMass, fused, and EnergyOf. One kernel is one simulation's: it keeps the sines
// and cosines of the last angles it saw (ChainTrigCache, changed by its const functions), so it
// is not to be shared between threads; its results are those without the cache, bit for bit.
class ChainPlantKernel {
 public:
  // p.family == PlantFamily::kChain.
  explicit ChainPlantKernel(const PlantParams<double>& p);

  // qddot for generalized force tau (input, friction and external forces), holding every
  // coordinate with stuck[i] (a_i = 0, its holding force in stick[i]); as DynamicsInto followed
  // by SolveMass. stuck may be null (nothing held).
  void Accelerations(const double* q, const double* v, const double* tau, const bool* stuck,
                     double* a, double* stick) const;
  // H = 1/2 qd^T M qd + V_gravity + V_spring, J: as EnergyOf.
  double Energy(const double* q, const double* v) const;

 private:
  // A joint's drive; its viscous and spring dampings are entries of damping_.
  struct Drive {
    int link;      // plant coordinate of the joint's link
    int actuated;  // plant coordinate of its actuated coordinate (the link when rigid)
    bool flexible;
    double motor_inertia, stiffness;
  };
  struct DampingEntry {
    int i, j;
    double d;
  };
  ChainKernel chain_;
  mutable ChainTrigCache trig_;
  std::vector<Drive> drives_;
  std::vector<int> link_order_;        // joints by increasing plant coordinate of their link
  std::vector<DampingEntry> damping_;  // nonzero entries of D with the drives' dampings, by row
  int n_;
};

}  // namespace pbtune
