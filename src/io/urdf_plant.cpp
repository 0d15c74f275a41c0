#include "pbtune/io/urdf_plant.hpp"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>

#include "config_internal.hpp"
#include "pbtune/error.hpp"
#include "pbtune/identify/chain_parameters.hpp"
#include "yaml_reader.hpp"

namespace pbtune {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

std::string Num(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

// The structure of the URDF as written, with line numbers, read with tinyxml2 before urdfdom:
// urdfdom reports its errors through console_bridge (not to a caller) and without lines.
struct XmlJoint {
  std::string name, type, parent, child;
  int line{0};
  bool has_limit{false}, has_mimic{false};
};
struct XmlLink {
  std::string name;
  int line{0};
  bool has_inertial{false};
};

[[noreturn]] void FailAt(const std::string& file, int line, const std::string& element,
                         const std::string& message) {
  throw InputError(file + ":" + std::to_string(line) + ": " + element + ": " + message);
}

void ReadStructure(const std::string& path, std::vector<XmlJoint>& joints,
                   std::vector<XmlLink>& links) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
    const int line = doc.ErrorLineNum();
    throw InputError(path + ":" + std::to_string(line) + ": not a readable XML file (" +
                     std::string(doc.ErrorStr() ? doc.ErrorStr() : "") + ")");
  }
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) throw InputError(path + ":1: no <robot> element (not a URDF)");
  for (const tinyxml2::XMLElement* e = robot->FirstChildElement("link"); e != nullptr;
       e = e->NextSiblingElement("link")) {
    XmlLink l;
    l.name = e->Attribute("name") ? e->Attribute("name") : "";
    l.line = e->GetLineNum();
    l.has_inertial = e->FirstChildElement("inertial") != nullptr;
    if (l.name.empty()) FailAt(path, l.line, "link", "a <link> needs a name");
    for (const XmlLink& o : links) {
      if (o.name == l.name) {
        FailAt(path, l.line, "link '" + l.name + "'",
               "defined twice (first at line " + std::to_string(o.line) + ")");
      }
    }
    links.push_back(l);
  }
  for (const tinyxml2::XMLElement* e = robot->FirstChildElement("joint"); e != nullptr;
       e = e->NextSiblingElement("joint")) {
    XmlJoint j;
    j.name = e->Attribute("name") ? e->Attribute("name") : "";
    j.type = e->Attribute("type") ? e->Attribute("type") : "";
    j.line = e->GetLineNum();
    const std::string el = "joint '" + j.name + "'";
    if (j.name.empty()) FailAt(path, j.line, "joint", "a <joint> needs a name");
    const tinyxml2::XMLElement* parent = e->FirstChildElement("parent");
    const tinyxml2::XMLElement* child = e->FirstChildElement("child");
    if (parent == nullptr || parent->Attribute("link") == nullptr) {
      FailAt(path, j.line, el, "needs <parent link=\"...\"/>");
    }
    if (child == nullptr || child->Attribute("link") == nullptr) {
      FailAt(path, j.line, el, "needs <child link=\"...\"/>");
    }
    j.parent = parent->Attribute("link");
    j.child = child->Attribute("link");
    j.has_limit = e->FirstChildElement("limit") != nullptr;
    j.has_mimic = e->FirstChildElement("mimic") != nullptr;
    for (const XmlJoint& o : joints) {
      if (o.name == j.name) {
        FailAt(path, j.line, el, "defined twice (first at line " + std::to_string(o.line) + ")");
      }
    }
    joints.push_back(j);
  }
}

const XmlLink* FindLink(const std::vector<XmlLink>& links, const std::string& name) {
  for (const XmlLink& l : links) {
    if (l.name == name) return &l;
  }
  return nullptr;
}

// The rules of a fixed-base serial chain, in the order a reader would look for them.
// Returns the joints from the root to the tip.
std::vector<const XmlJoint*> CheckSerial(const std::string& path,
                                         const std::vector<XmlJoint>& joints,
                                         const std::vector<XmlLink>& links, std::string& root) {
  if (links.empty()) throw InputError(path + ":1: the URDF has no <link>");
  for (const XmlJoint& j : joints) {
    const std::string el = "joint '" + j.name + "'";
    if (j.type == "floating" || j.type == "planar") {
      FailAt(path, j.line, el,
             "type " + j.type +
                 " (a floating base or a planar joint); pbtune handles fixed-base "
                 "serial chains of revolute, continuous, prismatic and fixed joints");
    }
    if (j.type != "revolute" && j.type != "continuous" && j.type != "prismatic" &&
        j.type != "fixed") {
      FailAt(path, j.line, el,
             "unknown type '" + j.type + "' (expected revolute, continuous, prismatic or fixed)");
    }
    if (j.has_mimic) {
      FailAt(path, j.line, el, "<mimic> joints are not supported (each joint is a coordinate)");
    }
    if ((j.type == "revolute" || j.type == "prismatic") && !j.has_limit) {
      FailAt(path, j.line, el,
             "a " + j.type +
                 " joint needs <limit effort=... velocity=... lower=... upper=...> "
                 "(URDF); an unlimited revolute joint is type continuous");
    }
    if (FindLink(links, j.parent) == nullptr) {
      FailAt(path, j.line, el, "parent link '" + j.parent + "' is not defined");
    }
    if (FindLink(links, j.child) == nullptr) {
      FailAt(path, j.line, el, "child link '" + j.child + "' is not defined");
    }
    if (j.parent == j.child)
      FailAt(path, j.line, el, "joins link '" + j.child + "' to itself (a closed chain)");
  }
  std::map<std::string, const XmlJoint*> parent_of, child_of;
  for (const XmlJoint& j : joints) {
    auto seen = parent_of.find(j.child);
    if (seen != parent_of.end()) {
      FailAt(path, j.line, "joint '" + j.name + "'",
             "link '" + j.child + "' is already the child of joint '" + seen->second->name +
                 "' (line " + std::to_string(seen->second->line) +
                 "): a closed chain; pbtune needs a serial chain");
    }
    parent_of[j.child] = &j;
    auto branch = child_of.find(j.parent);
    if (branch != child_of.end()) {
      FailAt(path, j.line, "joint '" + j.name + "'",
             "link '" + j.parent + "' already has the child joint '" + branch->second->name +
                 "' (line " + std::to_string(branch->second->line) +
                 "): the tree branches; pbtune needs a serial chain");
    }
    child_of[j.parent] = &j;
  }
  std::vector<const XmlLink*> roots;
  for (const XmlLink& l : links) {
    if (parent_of.count(l.name) == 0) roots.push_back(&l);
  }
  if (roots.empty()) {
    FailAt(path, links.front().line, "link '" + links.front().name + "'",
           "every link has a parent joint: the joints form a closed loop");
  }
  if (roots.size() > 1) {
    FailAt(path, roots[1]->line, "link '" + roots[1]->name + "'",
           "has no parent joint, as link '" + roots[0]->name +
               "': the URDF is not one connected chain");
  }
  root = roots[0]->name;
  std::vector<const XmlJoint*> path_joints;
  std::string at = root;
  for (auto it = child_of.find(at); it != child_of.end(); it = child_of.find(at)) {
    path_joints.push_back(it->second);
    at = it->second->child;
    if (path_joints.size() > joints.size()) break;  // unreachable: parents are unique
  }
  return path_joints;
}

Matrix3d RotationOf(const urdf::Rotation& r) {
  return Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
}
Vector3d VectorOf(const urdf::Vector3& v) { return Vector3d(v.x, v.y, v.z); }

// A body's inertia about its centre of mass, as (m, c, I_c) in one frame.
struct Lump {
  double m{0.0};
  Vector3d c{Vector3d::Zero()};
  Matrix3d I{Matrix3d::Zero()};
};
Matrix3d Parallel(const Vector3d& d) { return d.dot(d) * Matrix3d::Identity() - d * d.transpose(); }
Lump Combine(const Lump& a, const Lump& b) {
  Lump o;
  o.m = a.m + b.m;
  if (o.m <= 0.0) return o;
  o.c = (a.m * a.c + b.m * b.c) / o.m;
  o.I = a.I + a.m * Parallel(a.c - o.c) + b.I + b.m * Parallel(b.c - o.c);
  return o;
}

// The link's <inertial> in a frame where the link frame has pose (R, p).
Lump LinkLump(const urdf::Link& link, const Matrix3d& R, const Vector3d& p) {
  Lump o;
  if (!link.inertial) return o;
  const urdf::Inertial& in = *link.inertial;
  Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Matrix3d Ri = R * RotationOf(in.origin.rotation);
  o.m = in.mass;
  o.c = p + R * VectorOf(in.origin.position);
  o.I = Ri * I * Ri.transpose();
  return o;
}

void CheckInertial(const std::string& path, const XmlLink& xl, const urdf::Link& link,
                   bool moved_directly) {
  const std::string el = "link '" + xl.name + "'";
  if (!link.inertial) {
    if (moved_directly) {
      FailAt(path, xl.line, el,
             "has no <inertial>; a link moved by a joint needs its mass and inertia");
    }
    return;
  }
  const urdf::Inertial& in = *link.inertial;
  if (!(in.mass > 0.0) || !std::isfinite(in.mass)) {
    FailAt(path, xl.line, el, "mass is " + Num(in.mass) + " kg; it must be > 0");
  }
  Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!I.allFinite()) FailAt(path, xl.line, el, "the inertia tensor must be finite");
  const Vector3d e = Eigen::SelfAdjointEigenSolver<Matrix3d>(I).eigenvalues();
  // Principal moments of a physical body: >= 0 and each at most the sum of the other two.
  const double tol = 1e-12 * std::max(1e-300, e.cwiseAbs().maxCoeff());
  if (e.minCoeff() < -tol || e[2] > e[0] + e[1] + tol) {
    FailAt(path, xl.line, el,
           "the inertia tensor's principal moments (" + Num(e[0]) + ", " + Num(e[1]) + ", " +
               Num(e[2]) +
               " kg m^2) are not those of a body (each >= 0 and at most the sum of "
               "the other two)");
  }
}

}  // namespace

UrdfChain LoadUrdfChain(const std::string& path) {
  std::vector<XmlJoint> joints;
  std::vector<XmlLink> links;
  ReadStructure(path, joints, links);
  UrdfChain out;
  const std::vector<const XmlJoint*> serial = CheckSerial(path, joints, links, out.root_link);

  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);  // the library never prints
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(path);
  if (!model) {
    throw InputError(path +
                     ":1: urdfdom could not read the URDF (a malformed origin, axis, "
                     "limit or inertial attribute)");
  }
  // Walk root to tip: (R, p) is the current link's pose in the frame of the last moving body
  // (the base before the first moving joint).
  Matrix3d R = Matrix3d::Identity();
  Vector3d p = Vector3d::Zero();
  Lump body;
  bool moving_seen = false;
  auto close_body = [&] {
    if (!moving_seen) return;
    ChainBody<double>& b = out.chain.bodies.back();
    b.mass = body.m, b.com = body.c, b.inertia = body.I;
  };
  for (const XmlJoint* xj : serial) {
    const urdf::JointConstSharedPtr joint = model->getJoint(xj->name);
    const urdf::LinkConstSharedPtr child = model->getLink(xj->child);
    const XmlLink& xl = *FindLink(links, xj->child);
    const urdf::Pose& o = joint->parent_to_joint_origin_transform;
    const Matrix3d Rc = R * RotationOf(o.rotation);
    const Vector3d pc = p + R * VectorOf(o.position);
    const std::string el = "joint '" + xj->name + "'";
    if (joint->type == urdf::Joint::FIXED) {
      if (moving_seen) {
        CheckInertial(path, xl, *child, false);
        body = Combine(body, LinkLump(*child, Rc, pc));
      }
      R = Rc, p = pc;
      continue;
    }
    close_body();
    CheckInertial(path, xl, *child, true);
    ChainBody<double> b;
    b.joint = xj->name;
    b.type = joint->type == urdf::Joint::PRISMATIC ? ChainJointType::kPrismatic
                                                   : ChainJointType::kRevolute;
    const Vector3d axis = VectorOf(joint->axis);
    if (!(axis.norm() > 1e-9)) FailAt(path, xj->line, el, "the joint axis must not be zero");
    b.axis = axis.normalized();
    b.origin_rotation = Rc;
    b.origin_translation = pc;
    out.chain.bodies.push_back(b);
    out.joint_line.push_back(xj->line);
    out.effort.push_back(joint->limits ? joint->limits->effort : 0.0);
    if (joint->limits && joint->type != urdf::Joint::CONTINUOUS &&
        !(joint->limits->lower <= joint->limits->upper)) {
      FailAt(path, xj->line, el,
             "limit lower " + Num(joint->limits->lower) + " > upper " + Num(joint->limits->upper));
    }
    if (out.chain.dof() > kMaxChainDof) {
      FailAt(path, xj->line, el, "more than " + std::to_string(kMaxChainDof) + " moving joints");
    }
    body = LinkLump(*child, Matrix3d::Identity(), Vector3d::Zero());
    moving_seen = true;
    R = Matrix3d::Identity(), p = Vector3d::Zero();
  }
  close_body();
  if (!moving_seen) {
    throw InputError(path + ":1: the URDF has no revolute, continuous or prismatic joint");
  }
  out.tip_link = serial.back()->child;
  return out;
}

namespace {

// The friction entry of one side (config.cpp's schema), with its values checked here: the
// chain plant has no Plant::Validate yet.
void ParseFrictionEntry(const YamlNode& node, DryFriction<double>& f) {
  f = detail::ParseDryFriction(node);
  for (int dir : {1, -1}) {
    const FrictionSide<double> s = f.Side(dir);
    const std::string side =
        f.asymmetric ? (dir > 0 ? " (positive motion)" : " (negative motion)") : "";
    auto check = [&](const char* key, double x, bool strict) {
      if (strict ? !(x > 0.0) : !(x >= 0.0)) {
        node.Locate(key, -1).Fail(std::string(key) + side + " is " + Num(x) + "; it must be " +
                                  (strict ? "> 0" : ">= 0"));
      }
    };
    check("coulomb", s.coulomb, false);
    check("breakaway", s.breakaway, false);
    check("stribeck_velocity", s.stribeck_velocity, false);
    check("stribeck_exponent", s.stribeck_exponent, true);
    check("viscous", s.viscous, false);
  }
}

double NonNegative(const YamlNode& parent, const std::string& key, const std::string& unit) {
  const auto node = parent.Find(key);
  if (!node) return 0.0;
  const double x = node->Number();
  if (!(x >= 0.0)) node->Fail("expected a value >= 0 (" + unit + "), got " + Num(x));
  return x;
}

double Positive(const YamlNode& parent, const std::string& key, const std::string& unit) {
  const YamlNode node = parent.Child(key, unit);
  const double x = node.Number();
  if (!(x > 0.0)) node.Fail("expected a value > 0 (" + unit + "), got " + Num(x));
  return x;
}

// One side (link or motor) of a joint: viscous damping, dry friction, encoder.
// `per_rev` converts counts per revolution of this side's shaft into the coordinate's unit.
void ParseSide(const YamlNode& side, bool prismatic, double gear, double& viscous,
               DryFriction<double>& friction, double& resolution) {
  side.CheckKeys({"viscous", "friction", "counts_per_rev", "resolution"});
  viscous = NonNegative(side, "viscous", prismatic ? "N s/m" : "N m s/rad");
  if (auto f = side.Find("friction")) ParseFrictionEntry(*f, friction);
  if (side.Has("counts_per_rev") && side.Has("resolution")) {
    side.Fail("give one of counts_per_rev or resolution");
  }
  if (auto c = side.Find("counts_per_rev")) {
    if (prismatic) c->Fail("counts_per_rev applies to revolute joints; give resolution (m/count)");
    const double counts = c->Number();
    if (!(counts >= 0.0)) c->Fail("counts_per_rev must be >= 0 (0 = exact)");
    resolution = counts > 0.0 ? 2.0 * M_PI / (counts * gear) : 0.0;
  } else if (auto r = side.Find("resolution")) {
    resolution = r->Number();
    if (!(resolution >= 0.0)) r->Fail("resolution must be >= 0 (0 = exact)");
  }
}

// Every overlay joint is a moving joint of the URDF (the other direction: DriveEntries).
void CheckJointNames(const YamlNode& joints, const UrdfChain& uc, const std::string& urdf_path) {
  for (const auto& [name, entry] : joints.Items()) {
    bool found = false;
    for (const auto& b : uc.chain.bodies) found = found || b.joint == name;
    if (!found) {
      std::string list;
      for (const auto& b : uc.chain.bodies) list += (list.empty() ? "" : ", ") + b.joint;
      joints.Locate(name, -1).Fail("the URDF " + urdf_path + " has no moving joint '" + name +
                                   "' in its chain (moving joints: " + list + ")");
    }
  }
}

// The entry of every moving joint of the URDF, in chain order, with its kind (rigid or
// flexible) set in `drives`.
std::vector<YamlNode> DriveEntries(const YamlNode& joints, const UrdfChain& uc,
                                   const std::string& urdf_path,
                                   std::vector<ChainJointDrive<double>>& drives) {
  const int nj = uc.chain.dof();
  drives.assign(nj, ChainJointDrive<double>{});
  std::vector<YamlNode> entries;
  for (int j = 0; j < nj; ++j) {
    const std::string& name = uc.chain.bodies[j].joint;
    const auto entry = joints.Find(name);
    if (!entry) {
      joints.Fail("no entry for joint '" + name + "' (" + urdf_path + ":" +
                  std::to_string(uc.joint_line[j]) +
                  "); every moving joint needs one (rigid or "
                  "flexible)");
    }
    entries.push_back(*entry);
    const YamlNode& e = *entry;
    e.CheckKeys({"rigid", "flexible", "link", "motor", "actuator", "inertial"});
    if (e.Has("rigid") == e.Has("flexible")) {
      e.Fail("give exactly one of rigid: {...} or flexible: {...}");
    }
    ChainJointDrive<double>& d = drives[j];
    d.flexible = e.Has("flexible");
    if (d.flexible && !e.Child("flexible").IsMap()) {
      e.Child("flexible").Fail("expected a map {motor_inertia, gear_ratio, stiffness, damping}");
    }
    if (!d.flexible && e.Has("motor")) {
      e.Child("motor").Fail(
          "a rigid joint has one coordinate: give its damping and friction under link");
    }
  }
  return entries;
}

// The rigid or flexible section of a joint's entry into its drive; returns the gear ratio.
double ParseDrive(const YamlNode& e, bool prismatic, ChainJointDrive<double>& d) {
  const std::string inertia_unit = prismatic ? "kg" : "kg m^2";
  const std::string stiffness_unit = prismatic ? "N/m" : "N m/rad";
  const std::string damping_unit = prismatic ? "N s/m" : "N m s/rad";
  const YamlNode drive = e.Child(d.flexible ? "flexible" : "rigid");
  double gear = 1.0;
  if (d.flexible) {
    drive.CheckKeys({"motor_inertia", "gear_ratio", "stiffness", "damping"});
    const double Jm = Positive(drive, "motor_inertia", inertia_unit + " at the motor shaft");
    if (drive.Has("gear_ratio")) gear = Positive(drive, "gear_ratio", "motor turns per joint turn");
    d.motor_inertia = gear * gear * Jm;
    d.stiffness = Positive(drive, "stiffness", stiffness_unit);
    d.spring_damping = NonNegative(drive, "damping", damping_unit);
  } else {
    if (!drive.IsMap())
      drive.Fail("expected a map {motor_inertia, gear_ratio} (rigid: {} for none)");
    drive.CheckKeys({"motor_inertia", "gear_ratio"});
    if (drive.Has("gear_ratio")) gear = Positive(drive, "gear_ratio", "motor turns per joint turn");
    d.motor_inertia =
        gear * gear * NonNegative(drive, "motor_inertia", inertia_unit + " at the motor shaft");
  }
  return gear;
}

// A joint's actuator: {limit, unit, force_per_amp}; a limit in A becomes a force.
void ParseJointActuator(const YamlNode& act, const std::string& force_unit, double& limit_out,
                        double& force_per_amp) {
  act.CheckKeys({"limit", "unit", "force_per_amp"});
  if (act.Has("force_per_amp")) force_per_amp = Positive(act, "force_per_amp", force_unit + "/A");
  std::string unit = force_unit;
  if (auto u = act.Find("unit")) unit = u->String();
  if (unit != force_unit && unit != "A") {
    act.Child("unit").Fail("expected '" + force_unit + "' or 'A', got '" + unit + "'");
  }
  if (act.Has("limit")) {
    double limit = Positive(act, "limit", unit);
    if (unit == "A") {
      if (!act.Has("force_per_amp")) act.Fail("unit A needs force_per_amp");
      limit *= force_per_amp;
    }
    limit_out = limit;
  }
}

// A joint's `inertial` override: {mass: kg, com: [x, y, z] m, inertia: {ixx, ixy, ixz, iyy, iyz,
// izz} kg m^2}, each optional (at least one), replacing that part of the body the joint moves
// (its link with every link fixed to it lumped in), in the link's frame, the inertia about the
// centre of mass along the frame's axes; the products of inertia default to 0. A tensor given
// must be a body's (InertialProblem: positive definite, the triangle inequalities).
void ParseInertialOverride(const YamlNode& node, ChainBody<double>& b) {
  if (!node.IsMap() || node.size() == 0) {
    node.Fail(
        "expected a map {mass, com, inertia} (kg, m in the link's frame, kg m^2 about the "
        "centre of mass), at least one of them");
  }
  node.CheckKeys({"mass", "com", "inertia"});
  if (node.Has("mass")) b.mass = Positive(node, "mass", "kg");
  if (auto com = node.Find("com")) {
    const Vec c = com->Vector(3, "m");
    b.com = Vector3d(c[0], c[1], c[2]);
  }
  if (auto in = node.Find("inertia")) {
    if (!in->IsMap())
      in->Fail("expected a map {ixx, ixy, ixz, iyy, iyz, izz} in kg m^2 (products default to 0)");
    in->CheckKeys({"ixx", "ixy", "ixz", "iyy", "iyz", "izz"});
    const auto moment = [&](const char* key) { return in->Child(key, "kg m^2").Number(); };
    const double ixy = in->NumberOr("ixy", 0.0), ixz = in->NumberOr("ixz", 0.0),
                 iyz = in->NumberOr("iyz", 0.0);
    Matrix3d I;
    I << moment("ixx"), ixy, ixz, ixy, moment("iyy"), iyz, ixz, iyz, moment("izz");
    const std::string problem = InertialProblem(b.mass, I);
    if (!problem.empty()) in->Fail(problem);
    b.inertia = I;
  }
}

// Every joint must move some inertia of its own: M(0) of the link coordinates, with a rigid
// joint's rotor N^2 J_m on its diagonal, is positive definite. It is not when a joint moves only
// bodies without mass off its axis and without rotational inertia about it (a massless or
// point-mass link on the axis), or when its motion repeats that of joints before it; the
// simulator could not solve for its acceleration. The first joint whose leading block of M is
// singular is named.
void CheckMovesInertia(const ChainPlantParams<double>& params, const UrdfChain& uc,
                       const std::string& urdf_path) {
  const int nj = params.joints();
  std::vector<double> q(nj, 0.0), flat(nj * nj);
  MassMatrixInto(params.chain, q.data(), flat.data());
  Eigen::MatrixXd M(nj, nj);
  for (int i = 0; i < nj; ++i) {
    for (int j = 0; j < nj; ++j) M(i, j) = flat[i * nj + j];
    if (!params.drives[i].flexible) M(i, i) += params.drives[i].motor_inertia;
  }
  const double scale = std::max(1e-300, M.diagonal().cwiseAbs().maxCoeff());
  for (int k = 0; k < nj; ++k) {
    // The pivot of joint k in M's Cholesky factor: what joint k moves beyond joints 0..k-1.
    const Eigen::LLT<Eigen::MatrixXd> llt(M.topLeftCorner(k + 1, k + 1));
    const double pivot = llt.info() == Eigen::Success ? llt.matrixL()(k, k) : 0.0;
    if (!(pivot * pivot > 1e-12 * scale)) {
      const bool prismatic = params.chain.bodies[k].type == ChainJointType::kPrismatic;
      FailAt(urdf_path, uc.joint_line[k], "joint '" + params.chain.bodies[k].joint + "'",
             std::string("moves no inertia of its own at q = 0 (the joint-space inertia M is "
                         "singular there, pivot ") +
                 Num(pivot * pivot) + (prismatic ? " kg" : " kg m^2") +
                 "): the links it moves need a mass off its axis or a rotational inertia "
                 "about it" +
                 (params.drives[k].flexible ? "" : ", or the overlay a motor_inertia"));
    }
  }
}

}  // namespace

UrdfPlant LoadUrdfPlant(const std::string& overlay_path) {
  const YamlNode root = YamlNode::LoadFile(overlay_path);
  root.CheckKeys({"name", "urdf", "gravity", "joints", "payload"});
  UrdfPlant plant;
  const YamlNode urdf_node = root.Child("urdf", "path of the URDF file, relative to this file");
  namespace fs = std::filesystem;
  fs::path urdf(urdf_node.String());
  if (!urdf.is_absolute()) urdf = fs::path(overlay_path).parent_path() / urdf;
  plant.urdf_path = urdf.lexically_normal().string();
  if (!fs::exists(plant.urdf_path)) urdf_node.Fail("no such file: " + plant.urdf_path);
  const UrdfChain uc = LoadUrdfChain(plant.urdf_path);
  plant.name = root.Has("name") ? root.Child("name").String() : uc.tip_link;
  ChainPlantParams<double>& params = plant.params;
  params.chain = uc.chain;
  const YamlNode gravity = root.Child("gravity", "[gx, gy, gz] in m/s^2, the URDF base frame");
  params.chain.gravity = gravity.Vector(3, "m/s^2");

  const YamlNode joints = root.Child("joints", "one entry per moving joint of the URDF");
  const int nj = uc.chain.dof();
  CheckJointNames(joints, uc, plant.urdf_path);
  const std::vector<YamlNode> entries = DriveEntries(joints, uc, plant.urdf_path, params.drives);
  plant.coordinates.assign(params.n(), "");
  params.friction.assign(params.n(), DryFriction<double>{});
  plant.encoder_resolution = Eigen::VectorXd::Zero(params.n());
  plant.actuator_limit = Eigen::VectorXd::Constant(nj, std::numeric_limits<double>::infinity());
  plant.force_per_amp = Eigen::VectorXd::Ones(nj);
  plant.force_per_amp_given = true;
  for (int j = 0; j < nj; ++j) {
    const YamlNode& e = entries[j];
    ChainJointDrive<double>& d = params.drives[j];
    const bool prismatic = uc.chain.bodies[j].type == ChainJointType::kPrismatic;
    const double gear = ParseDrive(e, prismatic, d);
    const int li = params.LinkIndex(j), ai = params.ActuatedIndex(j);
    const std::string& name = uc.chain.bodies[j].joint;
    plant.coordinates[li] = name;
    if (auto link = e.Find("link")) {
      ParseSide(*link, prismatic, 1.0, d.link_viscous, params.friction[li],
                plant.encoder_resolution[li]);
    }
    if (d.flexible) {
      plant.coordinates[ai] = name + "_motor";
      if (auto motor = e.Find("motor")) {
        ParseSide(*motor, prismatic, gear, d.motor_viscous, params.friction[ai],
                  plant.encoder_resolution[ai]);
      }
    }
    if (auto inertial = e.Find("inertial"))
      ParseInertialOverride(*inertial, params.chain.bodies[j]);
    if (uc.effort[j] > 0.0) plant.actuator_limit[j] = uc.effort[j];
    const auto act = e.Find("actuator");
    if (act) {
      ParseJointActuator(*act, prismatic ? "N" : "N m", plant.actuator_limit[j],
                         plant.force_per_amp[j]);
    }
    if (!act || !act->Has("force_per_amp")) plant.force_per_amp_given = false;
  }
  if (auto payload = root.Find("payload")) {
    // A point mass on the last moving link (its frame, the URDF's <inertial> frame of that link),
    // added to that body's inertia; the URDF is not changed.
    payload->CheckKeys({"mass", "com"});
    const double mass = Positive(*payload, "mass", "kg");
    const Vec com = payload->Child("com", "[x, y, z] in m, the last link's frame").Vector(3, "m");
    params.payload_mass = mass;
    params.payload_com = Vector3d(com[0], com[1], com[2]);
    AddPointMass(params.chain.bodies.back(), params.payload_mass, params.payload_com);
  }
  CheckMovesInertia(params, uc, plant.urdf_path);
  return plant;
}

}  // namespace pbtune
