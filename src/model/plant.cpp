#include "pbtune/model/plant.hpp"
#include "format_internal.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "pbtune/error.hpp"

namespace pbtune {
namespace {

using detail::Num;

// The chain's q* for actuated targets theta* (Plant::Equilibrium): Newton's method on the
// unactuated rows r(q_u) = grad_{q_u} V(q) with the Jacobian by central differences; the actuated
// coordinates (motors, rigid links) stay at their targets.
Vec ChainEquilibrium(const Plant& plant, const Vec& qa_star) {
  const int n = plant.n(), m = plant.m(), l = plant.l();
  Vec q(n);
  q.tail(m) = qa_star;
  const ChainPlantParams<double>& c = plant.params.chain;
  for (int j = 0; j < c.joints(); ++j) {
    if (c.drives[j].flexible) q[c.LinkIndex(j)] = qa_star[j];  // theta*: exact without gravity
  }
  if (l == 0) return q;
  auto residual = [&](const Vec& x) -> Vec { return PotentialGradient(plant.params, x).head(l); };
  Vec r = residual(q);
  double scale = 0.0;
  for (const auto& d : c.drives) scale = std::max(scale, d.flexible ? d.stiffness : 0.0);
  for (int iter = 0; iter < 50; ++iter) {
    if (!r.allFinite()) break;
    if (r.cwiseAbs().maxCoeff() <= 1e-13 * scale * (1.0 + q.head(l).cwiseAbs().maxCoeff())) {
      return q;
    }
    Mat J(l, l);
    for (int k = 0; k < l; ++k) {
      const double h = 1e-6 * (1.0 + std::abs(q[k]));
      Vec qp = q, qm = q;
      qp[k] += h, qm[k] -= h;
      J.col(k) = (residual(qp) - residual(qm)) / (2.0 * h);
    }
    const Vec dq = J.partialPivLu().solve(-r);
    q.head(l) += dq;
    r = residual(q);
    if (dq.cwiseAbs().maxCoeff() <= 1e-15 * (1.0 + q.head(l).cwiseAbs().maxCoeff())) return q;
  }
  std::ostringstream s;
  s << plant.name << ": no equilibrium of the links holds the actuated target (Newton's method "
    << "on grad_{q_u} V = 0 did not converge; residual " << r.cwiseAbs().maxCoeff() << " "
    << plant.ForceUnit() << "): a joint's spring is too weak for the gravity it holds";
  throw NumericalError(s.str());
}

void RequirePositive(const std::string& key, int index, const std::string& what, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw InvalidParameter(key, index, what + " is " + Num(value) + "; it must be positive");
  }
}

}  // namespace

namespace {

// A prismatic single axis, or a chain of prismatic joints (Validate keeps a chain's joints of one
// type): positions in m, forces in N.
bool Prismatic(const PlantParams<double>& p) {
  if (p.family == PlantFamily::kChain) {
    return !p.chain.chain.bodies.empty() &&
           p.chain.chain.bodies.front().type == ChainJointType::kPrismatic;
  }
  return p.family == PlantFamily::kSingleAxis && p.joint == JointKind::kPrismatic;
}

}  // namespace

const char* Plant::PositionUnit() const { return Prismatic(params) ? "m" : "rad"; }
const char* Plant::ForceUnit() const { return Prismatic(params) ? "N" : "N m"; }
const char* Plant::VelocityUnit() const { return Prismatic(params) ? "m/s" : "rad/s"; }

const char* ToString(PlantFamily family) { return NameIn(kPlantFamilyNames, family); }
const char* ToString(JointKind joint) { return NameIn(kJointKindNames, joint); }
const char* ToString(ParamKind kind) { return NameIn(kParamKindNames, kind); }
bool ParsePlantFamily(const std::string& name, PlantFamily& family) {
  return ValueIn(kPlantFamilyNames, name, family);
}
bool ParseJointKind(const std::string& name, JointKind& joint) {
  return ValueIn(kJointKindNames, name, joint);
}
bool ParseParamKind(const std::string& name, ParamKind& kind) {
  return ValueIn(kParamKindNames, name, kind);
}

bool ParameterExists(PlantFamily family, const ParameterId& id) {
  // Levels per direction: the friction's (coulomb, breakaway, stribeck_velocity, viscous) only.
  const bool per_direction = id.kind == ParamKind::kCoulomb || id.kind == ParamKind::kBreakaway ||
                             id.kind == ParamKind::kStribeckVelocity ||
                             id.kind == ParamKind::kViscous;
  if (id.direction != 0 && (!per_direction || (id.direction != 1 && id.direction != -1))) {
    return false;
  }
  if (family == PlantFamily::kChain) return id.coordinate >= 0;
  if (id.kind == ParamKind::kSpringDamping || id.kind == ParamKind::kPayloadMass ||
      id.kind == ParamKind::kPayloadComX || id.kind == ParamKind::kPayloadComY ||
      id.kind == ParamKind::kPayloadComZ || IsLinkInertial(id.kind)) {
    return false;
  }
  const bool quanser = family == PlantFamily::kQuanser2Dsfj;
  const int n = quanser ? 4 : 1;
  if (id.coordinate < 0 || id.coordinate >= n) return false;
  if (id.kind == ParamKind::kInertia) return !quanser || id.coordinate >= 2;
  if (id.kind == ParamKind::kSpringStiffness) return quanser && id.coordinate >= 2;
  return true;
}

bool ChainHasParameter(const PlantParams<double>& p, const ParameterId& id) {
  const ChainPlantParams<double>& c = p.chain;
  const int l = c.l(), n = c.n();
  if (id.coordinate < 0 || id.coordinate >= n) return false;
  switch (id.kind) {
    case ParamKind::kInertia: return id.coordinate >= l;
    case ParamKind::kSpringStiffness:
    case ParamKind::kSpringDamping:
      return id.coordinate >= l && c.drives[id.coordinate - l].flexible;
    case ParamKind::kPayloadMass:
    case ParamKind::kPayloadComX:
    case ParamKind::kPayloadComY:
    case ParamKind::kPayloadComZ: return id.coordinate == c.LinkIndex(c.joints() - 1);
    default:
      if (IsLinkInertial(id.kind)) {
        for (int j = 0; j < c.joints(); ++j) {
          if (c.LinkIndex(j) == id.coordinate) return true;
        }
        return false;
      }
      return true;
  }
}

std::string Plant::ParameterKey(ParamKind kind) const {
  // One name per quantity, the plant file's: a prismatic axis has a mass (parameters.mass).
  if (kind == ParamKind::kInertia && Prismatic(params)) { return "mass"; }
  return ToString(kind);
}

std::string Plant::ParameterName(const ParameterId& id) const {
  const char* dir = id.direction > 0 ? ".positive" : id.direction < 0 ? ".negative" : "";
  return coordinates[id.coordinate] + "." + ParameterKey(id.kind) + dir;
}

std::string Plant::ParameterUnit(const ParameterId& id) const {
  const std::string f = ForceUnit(), x = PositionUnit();
  switch (id.kind) {
    case ParamKind::kCoulomb:
    case ParamKind::kBreakaway:
    case ParamKind::kOffset: return f;
    case ParamKind::kStribeckVelocity: return VelocityUnit();
    case ParamKind::kViscous: return f + " s/" + x;
    case ParamKind::kInertia: return x == "m" ? "kg" : "kg m^2";
    case ParamKind::kSpringStiffness: return f + "/" + x;
    case ParamKind::kSpringDamping: return f + " s/" + x;
    case ParamKind::kPayloadMass: return "kg";
    case ParamKind::kPayloadComX:
    case ParamKind::kPayloadComY:
    case ParamKind::kPayloadComZ: return "m";
    case ParamKind::kLinkMass: return "kg";
    case ParamKind::kLinkComX:
    case ParamKind::kLinkComY:
    case ParamKind::kLinkComZ: return "m";
    case ParamKind::kLinkIxx:
    case ParamKind::kLinkIxy:
    case ParamKind::kLinkIxz:
    case ParamKind::kLinkIyy:
    case ParamKind::kLinkIyz:
    case ParamKind::kLinkIzz: return "kg m^2";
  }
  return "";
}

bool Plant::HasFriction() const {
  for (const auto& f : params.friction) {
    if (f.active()) return true;
  }
  return false;
}

Vec Plant::Equilibrium(const Vec& qa_star) const {
  if (params.family == PlantFamily::kChain) return ChainEquilibrium(*this, qa_star);
  Vec q(n());
  // Both families: grad_{q_u} V = K_s (q_u - q_a) = 0 gives q_u* = q_a* (2DSFJ); n = m otherwise.
  q.head(l()) = qa_star.head(l());
  q.tail(m()) = qa_star;
  return q;
}

namespace {

// The rules of Plant::Validate, in the order it checks them.

// Masses and stiffnesses of the family: positive, and a positive definite link inertia matrix.
void ValidateFamilyParameters(const PlantParams<double>& p) {
  if (p.family == PlantFamily::kQuanser2Dsfj) {
    RequirePositive("parameters.a1", -1, "a1", p.a1);
    RequirePositive("parameters.a2", -1, "a2", p.a2);
    for (int i = 0; i < 2; ++i) {
      RequirePositive("parameters.motor_inertia", i, "motor inertia I_" + std::to_string(i + 1),
                      p.motor_inertia[i]);
      RequirePositive("parameters.spring_stiffness", i,
                      "spring stiffness K_s" + std::to_string(i + 1), p.spring[i]);
    }
    // M_u positive definite for every q_u2: a2 (a1 + a2 - 2|b|) > (a2 + |b|)^2 - ... reduces to
    // a1 a2 - b^2 > 0 at cos = +-1.
    if (!(p.a1 * p.a2 - p.b * p.b > 0.0) || !std::isfinite(p.b)) {
      throw InvalidParameter("parameters.b", -1,
                             "b is " + Num(p.b) + "; the link inertia matrix needs a1 a2 > b^2 (" +
                                 Num(p.a1 * p.a2) + ")");
    }
  } else if (p.family == PlantFamily::kSingleAxis) {
    RequirePositive("parameters.inertia", -1, "inertia", p.inertia);
    if (!std::isfinite(p.load_force)) {
      throw InvalidParameter("parameters.load_force", -1, "load_force must be finite");
    }
  }
}

// The chain's sizes, bodies and drives (the overlay's keys: joints.<joint>.<section>.<key>).
void ValidateChain(const PlantParams<double>& p) {
  const ChainPlantParams<double>& c = p.chain;
  const int nj = c.joints();
  if (nj < 1) throw InvalidParameter("joints", -1, "the chain has no moving joint");
  if (static_cast<int>(c.drives.size()) != nj) {
    throw InvalidParameter("joints", -1,
                           "the chain has " + std::to_string(nj) + " joints and " +
                               std::to_string(c.drives.size()) + " drives");
  }
  if (c.n() > kMaxDof || c.m() > kMaxDof / 2) {
    throw InvalidParameter("joints", -1,
                           "the chain has " + std::to_string(c.n()) + " coordinates and " +
                               std::to_string(c.m()) + " inputs; pbtune simulates at most " +
                               std::to_string(kMaxDof) + " coordinates and " +
                               std::to_string(kMaxDof / 2) + " inputs");
  }
  if (!c.chain.gravity.allFinite()) throw InvalidParameter("gravity", -1, "gravity must be finite");
  for (int j = 0; j < nj; ++j) {
    const ChainBody<double>& b = c.chain.bodies[j];
    const ChainJointDrive<double>& d = c.drives[j];
    const std::string at = "joints." + b.joint;
    if (b.type != c.chain.bodies.front().type) {
      throw InvalidParameter(at, -1,
                             "joint " + b.joint + " is " +
                                 (b.type == ChainJointType::kPrismatic ? "prismatic" : "revolute") +
                                 " and joint " + c.chain.bodies.front().joint +
                                 " is not; pbtune's files have one unit per quantity, so a "
                                 "chain's joints must be all revolute or all prismatic");
    }
    if (!(b.mass > 0.0) || !std::isfinite(b.mass) || !b.com.allFinite() || !b.inertia.allFinite()) {
      throw InvalidParameter(at, -1,
                             "the body moved by joint " + b.joint + " has mass " + Num(b.mass) +
                                 "; it needs a positive finite mass and finite inertia");
    }
    if (d.flexible) {
      RequirePositive(at + ".flexible.stiffness", -1, "stiffness of joint " + b.joint, d.stiffness);
      RequirePositive(at + ".flexible.motor_inertia", -1, "motor inertia of joint " + b.joint,
                      d.motor_inertia);
    } else if (!(d.motor_inertia >= 0.0) || !std::isfinite(d.motor_inertia)) {
      throw InvalidParameter(at + ".rigid.motor_inertia", -1,
                             "motor inertia of joint " + b.joint + " is " + Num(d.motor_inertia) +
                                 "; it must be >= 0");
    }
    if (d.link_viscous != 0.0 || d.motor_viscous != 0.0 || d.spring_damping != 0.0) {
      throw InvalidParameter(at, -1,
                             "the drive of joint " + b.joint +
                                 " holds viscous terms; a chain plant keeps them in damping");
    }
  }
}

void ValidateDamping(const Plant& plant) {
  const PlantParams<double>& p = plant.params;
  const int nn = plant.n();
  if (p.damping.rows() != nn || p.damping.cols() != nn) {
    throw InvalidParameter("damping", -1, "damping must have " + std::to_string(nn) + " entries");
  }
  for (int i = 0; i < nn; ++i) {
    if (!(p.damping(i, i) >= 0.0) || !std::isfinite(p.damping(i, i))) {
      throw InvalidParameter("damping", i,
                             "damping of " + plant.coordinates[i] + " is " + Num(p.damping(i, i)) +
                                 "; it must be >= 0");
    }
    for (int j = 0; j < nn; ++j) {
      if (std::abs(p.damping(i, j) - p.damping(j, i)) > 1e-12 * (1 + std::abs(p.damping(i, j)))) {
        throw InvalidParameter("damping", i, "damping matrix must be symmetric");
      }
    }
  }
  if (p.family == PlantFamily::kChain) {
    // The springs' damping couples link and motor: only the whole of D says it dissipates.
    const double lowest = Eigen::SelfAdjointEigenSolver<Mat>(p.damping).eigenvalues().minCoeff();
    if (lowest < -1e-12 * (1.0 + p.damping.cwiseAbs().maxCoeff())) {
      throw InvalidParameter("damping", -1,
                             "the damping matrix has the eigenvalue " + Num(lowest) +
                                 "; it must be positive semidefinite");
    }
  }
}

void ValidateFriction(const Plant& plant) {
  const PlantParams<double>& p = plant.params;
  const int nn = plant.n();
  if (static_cast<int>(p.friction.size()) != nn) {
    throw InvalidParameter("friction", -1, "friction must be given for all coordinates");
  }
  for (int i = 0; i < nn; ++i) {
    const DryFriction<double>& f = p.friction[i];
    const std::string where = "friction." + plant.coordinates[i];
    // Each direction's levels (one pass when symmetric). A breakaway level below the Coulomb
    // level is valid: the sliding level then rises from F_s to F_c.
    for (int dir : {1, -1}) {
      if (dir < 0 && !f.asymmetric) break;
      const FrictionSide<double> sd = f.Side(dir);
      const std::string of =
          plant.coordinates[i] +
          (f.asymmetric ? (dir > 0 ? " (positive motion)" : " (negative motion)") : "");
      if (!(sd.coulomb >= 0.0) || !std::isfinite(sd.coulomb)) {
        throw InvalidParameter(
            where + ".coulomb", i,
            "Coulomb level of " + of + " is " + Num(sd.coulomb) + "; it must be >= 0");
      }
      if (!(sd.breakaway >= 0.0) || !std::isfinite(sd.breakaway)) {
        throw InvalidParameter(
            where + ".breakaway", i,
            "breakaway level of " + of + " is " + Num(sd.breakaway) + "; it must be >= 0");
      }
      if (!(sd.stribeck_velocity >= 0.0) || !std::isfinite(sd.stribeck_velocity)) {
        throw InvalidParameter(where + ".stribeck_velocity", i,
                               "Stribeck velocity of " + of + " is " + Num(sd.stribeck_velocity) +
                                   "; it must be >= 0");
      }
      if (!(sd.stribeck_exponent > 0.0) || !std::isfinite(sd.stribeck_exponent)) {
        throw InvalidParameter(
            where + ".stribeck_exponent", i,
            "Stribeck exponent of " + of + " is " + Num(sd.stribeck_exponent) + "; it must be > 0");
      }
      if (!(sd.viscous >= 0.0) || !std::isfinite(sd.viscous)) {
        throw InvalidParameter(
            where + ".viscous", i,
            "viscous friction of " + of + " is " + Num(sd.viscous) + "; it must be >= 0");
      }
    }
    if (!std::isfinite(f.offset)) {
      throw InvalidParameter(where + ".offset", i, "offset must be finite");
    }
  }
}

void ValidateActuatorAndEncoder(const Plant& plant) {
  const int nn = plant.n();
  const int mm = plant.m();
  if (plant.actuator.limit.size() != mm || plant.actuator.force_per_amp.size() != mm) {
    throw InvalidParameter("actuator.limit", -1,
                           "actuator limits must have " + std::to_string(mm) + " entries");
  }
  for (int i = 0; i < mm; ++i) {
    const std::string& joint = plant.coordinates[plant.l() + i];
    if (!(plant.actuator.limit[i] > 0.0)) {
      throw InvalidParameter("actuator.limit", i,
                             "actuator limit of " + joint + " is " + Num(plant.actuator.limit[i]) +
                                 "; it must be positive");
    }
    RequirePositive("actuator.force_per_amp", i, "force per amp of " + joint,
                    plant.actuator.force_per_amp[i]);
  }
  if (plant.encoder.resolution.size() != nn) {
    throw InvalidParameter("encoder", -1, "encoder must have " + std::to_string(nn) + " entries");
  }
  for (int i = 0; i < nn; ++i) {
    if (!(plant.encoder.resolution[i] >= 0.0) || !std::isfinite(plant.encoder.resolution[i])) {
      throw InvalidParameter("encoder", i,
                             "encoder resolution of " + plant.coordinates[i] + " is " +
                                 Num(plant.encoder.resolution[i]) + "; it must be >= 0");
    }
  }
}

void ValidateUncertainty(const Plant& plant) {
  for (const ParameterUncertainty& u : plant.uncertainty) {
    const std::string key = "standard_deviation." + plant.ParameterName(u.id);
    if (!(u.std_dev >= 0.0) || !std::isfinite(u.std_dev)) {
      throw InvalidParameter(key, -1,
                             "standard deviation of " + plant.ParameterName(u.id) + " is " +
                                 Num(u.std_dev) + "; a standard deviation must be >= 0 and finite");
    }
  }
}

}  // namespace

void Plant::Validate() const {
  if (params.family == PlantFamily::kChain) ValidateChain(params);
  const int nn = n();
  if (static_cast<int>(coordinates.size()) != nn) {
    throw InvalidParameter("coordinates", -1,
                           "the plant has " + std::to_string(nn) + " coordinates, " +
                               std::to_string(coordinates.size()) + " names were given");
  }
  ValidateFamilyParameters(params);
  ValidateDamping(*this);
  ValidateFriction(*this);
  ValidateActuatorAndEncoder(*this);
  ValidateUncertainty(*this);
}

Plant Plant::Ideal() const {
  Plant p = *this;
  p.name = name + " (ideal)";
  for (auto& f : p.params.friction) f = DryFriction<double>{};
  p.actuator.limit.setConstant(std::numeric_limits<double>::infinity());
  p.encoder.resolution.setZero();
  return p;
}

Plant MakeQuanser2Dsfj() {
  Plant p;
  p.name = "Quanser 2-DoF serial flexible joint";
  p.params.family = PlantFamily::kQuanser2Dsfj;
  p.params.damping = Mat::Zero(4, 4);
  p.params.damping.diagonal() << 0.38, 0.30, 0.30, 0.14;
  p.params.friction.assign(4, DryFriction<double>{});
  p.coordinates = {"link1", "link2", "motor1", "motor2"};
  p.actuator.limit = Vec::Constant(2, std::numeric_limits<double>::infinity());
  p.actuator.force_per_amp = Vec::Ones(2);
  p.encoder.resolution = Vec::Zero(4);
  return p;
}

Plant MakeSingleAxis(JointKind joint, double inertia, double damping) {
  Plant p;
  p.name = "single axis";
  p.params.family = PlantFamily::kSingleAxis;
  p.params.joint = joint;
  p.params.inertia = inertia;
  p.params.damping = Mat::Constant(1, 1, damping);
  p.params.friction.assign(1, DryFriction<double>{});
  p.coordinates = {"axis"};
  p.actuator.limit = Vec::Constant(1, std::numeric_limits<double>::infinity());
  p.actuator.force_per_amp = Vec::Ones(1);
  p.encoder.resolution = Vec::Zero(1);
  return p;
}

}  // namespace pbtune
