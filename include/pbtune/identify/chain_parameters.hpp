// A chain link's own inertial parameters as identify reads and sets them (ParamKind::kLinkMass ..
// kLinkIzz, plant.hpp): the body that joint j moves (every link fixed to it lumped in, the
// overlay's `inertial` override applied), WITHOUT the payload that the tip body also holds
// (chain_plant.hpp: the payload is a point mass already added to the last body). Mass in kg,
// centre of mass in m (the link's frame), rotational inertia about the centre of mass in kg m^2
// (the link frame's axes); a product of inertia sets both of its symmetric entries.
//
// The dynamics depend on a body only through its mass m, first moment h = m c and rotational
// inertia about the joint's frame, Ibar = I_c + m (c^T c 1 - c c^T) (serial_chain.hpp): the
// parameters here enter nonlinearly (m and c through their products), and only some combinations
// of them act at all on a given chain (its base parameters). The identifiability check of
// identify (identify.hpp) names the free parameters of a combination the logs do not determine.
#pragma once

#include <string>
#include <vector>

#include "pbtune/model/plant.hpp"

namespace pbtune {

// The joint whose link coordinate is c (precondition: ChainHasParameter of a link kind).
template <typename T>
int LinkJointOf(const ChainPlantParams<T>& c, int coordinate) {
  for (int j = 0; j < c.joints(); ++j) {
    if (c.LinkIndex(j) == coordinate) return j;
  }
  return c.joints() - 1;  // unreachable under the precondition
}

// Body j of the chain without the payload (the tip's point mass taken out).
template <typename T>
ChainBody<T> OwnBody(const ChainPlantParams<T>& c, int j) {
  ChainBody<T> b = c.chain.bodies[static_cast<std::size_t>(j)];
  if (j == c.joints() - 1 && c.payload_mass != T(0.0))
    AddPointMass(b, T(-c.payload_mass), c.payload_com);
  return b;
}

// The member of a body that a link kind names.
template <typename T>
T& LinkMember(ChainBody<T>& b, ParamKind kind) {
  const LinkEntry e = LinkEntryOf(kind);
  if (kind == ParamKind::kLinkMass) return b.mass;
  if (kind == ParamKind::kLinkComX || kind == ParamKind::kLinkComY || kind == ParamKind::kLinkComZ)
    return b.com[e.row];
  return b.inertia(e.row, e.col);
}

template <typename T>
T LinkParameterValue(const ChainPlantParams<T>& c, const ParameterId& id) {
  ChainBody<T> b = OwnBody(c, LinkJointOf(c, id.coordinate));
  return LinkMember(b, id.kind);
}

// Sets a link's own parameter to `value`: the payload taken out of the tip body, the member set
// (both entries of a product of inertia), the payload put back.
template <typename T>
void SetLinkParameter(ChainPlantParams<T>& c, const ParameterId& id, const T& value) {
  const int j = LinkJointOf(c, id.coordinate);
  ChainBody<T> b = OwnBody(c, j);
  LinkMember(b, id.kind) = value;
  const LinkEntry e = LinkEntryOf(id.kind);
  if (id.kind != ParamKind::kLinkMass && id.kind != ParamKind::kLinkComX &&
      id.kind != ParamKind::kLinkComY && id.kind != ParamKind::kLinkComZ)
    b.inertia(e.col, e.row) = value;
  if (j == c.joints() - 1 && c.payload_mass != T(0.0))
    AddPointMass(b, c.payload_mass, c.payload_com);
  c.chain.bodies[static_cast<std::size_t>(j)] = b;
}

// Why (mass, rotational inertia about the centre of mass) are not those of a body, or "" when
// they are: mass > 0 and finite; the tensor symmetric, finite, positive definite and its
// principal moments each at most the sum of the other two (the triangle inequalities), to a
// relative 1e-12. The message gives the principal moments (kg m^2).
std::string InertialProblem(double mass, const Eigen::Matrix3d& inertia);

// Throws NumericalError (exit 3) when the own inertial parameters (OwnBody) of a link with a
// parameter in `free` are not a body's (InertialProblem), naming the link's joint: an estimate
// that no body has. Does nothing for another family.
void CheckLinkInertials(const Plant& plant, const std::vector<ParameterId>& free);

}  // namespace pbtune
