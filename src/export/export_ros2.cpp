#include "pbtune/export/export.hpp"

#include <cctype>
#include <cmath>
#include <sstream>

#include "export_text.hpp"
#include "format_internal.hpp"
#include "pbtune/control/compensation.hpp"
#include "pbtune/error.hpp"

namespace pbtune {

using namespace export_detail;
using detail::Exact;

// ---------------------------------------------------------------------------------------------
// ros2_control

std::string ExportRos2Control(const DiscreteLaw& law, const std::string& name) {
  law.Validate();
  RequireIdentifier(name, "controller name");
  const double rate = law.sample_rate;
  if (rate != std::floor(rate) || rate > 1e9) {
    throw InputError("sample_rate " + Exact(rate) +
                     " Hz is not a whole number of Hz; ros2_control's update_rate is an integer");
  }
  const char* type = law.family == ControllerType::kLag            ? "LagCompensator"
                     : law.family == ControllerType::kSaturatedLag ? "SaturatedLagCompensator"
                                                                   : "Pid";
  std::ostringstream s;
  s << "# pbtune export: ros2_control parameters of the discrete-time " << FamilyTitle(law) << ".\n"
    << ProvenanceText(law, "# ") << "# Units: SI. Positions " << law.position_unit << ", efforts "
    << law.force_unit << ", times s, rates Hz; each number's unit is beside it.\n"
    << RateText(law, "# ")
    << "# The controller type names the ros2_control plugin that wraps the exported C step\n"
    << "# (pbtune export --format c); pbtune does not ship that plugin. See docs/export.md.\n"
    << LawText(law, "# ");
  s << "controller_manager:\n  ros__parameters:\n"
    << "    update_rate: " << static_cast<long long>(rate)
    << "  # Hz, the rate the law was derived for; the controller must refuse another\n"
    << "    " << name << ":\n      type: pbtune_controllers/" << type << "\n\n";
  s << name << ":\n  ros__parameters:\n";
  s << "    joints: [";
  for (int i = 0; i < law.m(); ++i) s << (i ? ", " : "") << law.joints[i];
  s << "]  # the plant's actuated coordinates: the order of the law's arrays\n"
    << "    command_interfaces: [effort]  # " << law.force_unit << "\n"
    << "    state_interfaces: [position]  # " << law.position_unit << ", the encoder reading\n"
    << "    family: " << ToString(law.family) << "\n";
  if (law.family == ControllerType::kPid) {
    s << "    anti_windup: " << ToString(law.anti_windup) << "\n";
    if (law.anti_windup != AntiWindup::kNone) {
      s << "    rk4_substeps: " << law.rk4_substeps
        << "  # RK4 steps of dt/rk4_substeps per sample\n";
    }
  }
  s << "    sample_rate: " << YamlNum(law.sample_rate) << "  # Hz\n"
    << "    dt: " << YamlNum(law.dt) << "  # s\n"
    << "    gains:  # per joint\n";
  const std::vector<Field> fields = Fields(law);
  for (int i = 0; i < law.m(); ++i) {
    s << "      " << law.joints[i] << ":\n";
    for (const Field& f : fields) {
      s << "        " << f.name << ": " << YamlNum((*f.values)[i]) << "  # " << f.unit << ", "
        << f.meaning << "\n";
    }
  }
  const ExportProvenance& p = law.provenance;
  s << "    provenance:\n"
    << "      pbtune_version: " << Quoted(PBTUNE_VERSION) << "\n"
    << "      source: " << Quoted(CommentSafe(p.source)) << "\n"
    << "      source_sha256: " << Quoted(CommentSafe(p.source_sha256)) << "\n"
    << "      plant: " << Quoted(CommentSafe(p.plant)) << "\n"
    << "      plant_sha256: " << Quoted(CommentSafe(p.plant_sha256)) << "\n";
  return s.str();
}

}  // namespace pbtune
