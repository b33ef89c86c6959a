#include "worlds/mjcf.hpp"

#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace quadsim::worlds {
namespace {

const char* materialFor(const std::string& source) {
  if (source.rfind("cylinders", 0) == 0) return "obstacle_tree";
  if (source.rfind("rings", 0) == 0 || source.rfind("gates", 0) == 0) return "obstacle_gate";
  return "obstacle_block";
}

}  // namespace

std::string obstacleGeomName(size_t index) { return "obstacle_" + std::to_string(index); }

std::string worldAssetsXml() {
  return R"(    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.7 0.9" rgb2="0.9 0.93 0.97"
             width="16" height="256"/>
    <texture name="ground_grid" type="2d" builtin="checker" rgb1="0.42 0.46 0.40"
             rgb2="0.36 0.40 0.34" width="256" height="256" mark="edge" markrgb="0.5 0.5 0.5"/>
    <material name="ground" texture="ground_grid" texrepeat="1 1" texuniform="true"/>
    <material name="obstacle_tree" rgba="0.45 0.33 0.22 1"/>
    <material name="obstacle_gate" rgba="0.95 0.45 0.1 1"/>
    <material name="obstacle_block" rgba="0.55 0.57 0.62 1"/>
)";
}

std::string worldGeomsXml(const World& world) {
  std::ostringstream s;
  s << std::setprecision(10);
  if (world.ground) {
    s << "    <geom name=\"" << kGroundGeomName
      << "\" type=\"plane\" size=\"0 0 2\" material=\"ground\" contype=\"1\" "
         "conaffinity=\"1\"/>\n";
  }
  const std::vector<Primitive> prims = primitives(world);
  for (size_t i = 0; i < prims.size(); ++i) {
    const Primitive& p = prims[i];
    const char* type = "box";
    std::ostringstream size;
    size << std::setprecision(10);
    switch (p.type) {
      case Primitive::Type::kBox:
        size << p.size.x() << " " << p.size.y() << " " << p.size.z();
        break;
      case Primitive::Type::kCylinder:
        type = "cylinder";
        size << p.size.x() << " " << p.size.y();
        break;
      case Primitive::Type::kCapsule:
        type = "capsule";
        size << p.size.x() << " " << p.size.y();
        break;
      case Primitive::Type::kSphere:
        type = "sphere";
        size << p.size.x();
        break;
    }
    s << "    <geom name=\"" << obstacleGeomName(i) << "\" type=\"" << type << "\" size=\""
      << size.str() << "\" pos=\"" << p.position.x() << " " << p.position.y() << " "
      << p.position.z() << "\" quat=\"" << p.rotation.w() << " " << p.rotation.x() << " "
      << p.rotation.y() << " " << p.rotation.z() << "\" material=\"" << materialFor(p.source)
      << "\" contype=\"" << kObstacleContactBit << "\" conaffinity=\"" << kObstacleContactBit
      << "\"/>\n";
  }
  return s.str();
}

std::string composeModelXml(const std::string& vehicle_xml, const World& world) {
  const size_t asset_end = vehicle_xml.find("</asset>");
  const size_t body_end = vehicle_xml.rfind("</worldbody>");
  if (asset_end == std::string::npos || body_end == std::string::npos || body_end < asset_end)
    throw std::invalid_argument("vehicle model needs an <asset> and a <worldbody> element");
  std::string xml = vehicle_xml;
  xml.insert(body_end, worldGeomsXml(world));
  xml.insert(asset_end, worldAssetsXml());
  return xml;
}

}  // namespace quadsim::worlds
