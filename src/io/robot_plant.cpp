#include "pbtune/io/robot_plant.hpp"

#include <filesystem>

#include "pbtune/io/files.hpp"
#include "yaml_reader.hpp"

namespace pbtune {

Plant PlantFromUrdf(const UrdfPlant& urdf) {
  Plant plant;
  plant.name = urdf.name;
  plant.coordinates = urdf.coordinates;
  PlantParams<double>& p = plant.params;
  p.family = PlantFamily::kChain;
  p.chain = urdf.params;
  p.friction = urdf.params.friction;
  p.chain.friction.clear();
  const int n = urdf.params.n();
  p.damping = Mat::Zero(n, n);
  for (int j = 0; j < p.chain.joints(); ++j) {
    ChainJointDrive<double>& d = p.chain.drives[j];
    const int li = p.chain.LinkIndex(j);
    p.damping(li, li) += d.link_viscous;
    if (d.flexible) {
      const int mi = p.chain.ActuatedIndex(j);
      p.damping(li, li) += d.spring_damping;
      p.damping(mi, mi) += d.motor_viscous + d.spring_damping;
      p.damping(li, mi) -= d.spring_damping;
      p.damping(mi, li) -= d.spring_damping;
    }
    d.link_viscous = d.motor_viscous = d.spring_damping = 0.0;
  }
  plant.actuator.limit = urdf.actuator_limit;
  plant.actuator.force_per_amp = urdf.force_per_amp;
  plant.actuator.force_per_amp_given = urdf.force_per_amp_given;
  plant.encoder.resolution = urdf.encoder_resolution;
  return plant;
}

Plant LoadRobotPlant(const std::string& overlay_path) {
  const UrdfPlant urdf = LoadUrdfPlant(overlay_path);
  NoteInputFile(urdf.urdf_path);
  Plant plant = PlantFromUrdf(urdf);
  WithLocation(YamlNode::LoadFile(overlay_path), [&] { plant.Validate(); });
  return plant;
}

std::vector<std::string> PlantFiles(const std::string& plant_path) {
  const YamlNode root = YamlNode::LoadFile(plant_path);
  if (!root.IsMap() || !root.Has("urdf")) return {plant_path};
  namespace fs = std::filesystem;
  fs::path urdf(root.Child("urdf").String());
  if (!urdf.is_absolute()) urdf = fs::path(plant_path).parent_path() / urdf;
  return {plant_path, urdf.lexically_normal().string()};
}

std::string PlantSha256(const std::string& plant_path) {
  return Sha256OfFiles(PlantFiles(plant_path));
}

}  // namespace pbtune
