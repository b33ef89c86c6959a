#include "worlds/forest.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace quadsim::worlds {

void validate(const ForestParams& p) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("forest: ") + what);
  };
  require(std::isfinite(p.density) && p.density >= 0 && p.density <= 2,
          "density must be in [0, 2] pillars per m²");
  require(p.length >= 4 && p.length <= 500, "length must be in [4, 500] m");
  require(p.width >= 2 && p.width <= 500, "width must be in [2, 500] m");
  require(p.min_diameter > 0 && p.max_diameter >= p.min_diameter,
          "need 0 < min_diameter <= max_diameter");
  require(p.ring_fraction >= 0 && p.ring_fraction <= 1, "ring_fraction must be in [0, 1]");
  require(p.free_radius >= 0.5, "free_radius must be >= 0.5 m");
  require(p.flight_altitude > 0.5 && p.ceiling > p.flight_altitude + 0.5,
          "need flight_altitude > 0.5 m and ceiling > flight_altitude + 0.5 m");
}

World randomForest(const ForestParams& p) {
  validate(p);
  std::mt19937_64 rng(p.seed);
  std::uniform_real_distribution<double> ux(0.0, p.length);
  std::uniform_real_distribution<double> uy(-p.width / 2, p.width / 2);
  std::uniform_real_distribution<double> ud(p.min_diameter, p.max_diameter);

  World w;
  w.name = "forest_seed" + std::to_string(p.seed);
  w.ground = true;
  w.bounds_min = Eigen::Vector3d(-3.0, -p.width / 2 - 1.0, 0.0);
  w.bounds_max = Eigen::Vector3d(p.length + 3.0, p.width / 2 + 1.0, p.ceiling);
  w.start_position = Eigen::Vector3d(0, 0, 0);
  w.goal = Eigen::Vector3d(p.length, 0, p.flight_altitude);
  w.time_limit_s = 30.0 + 3.0 * p.length;
  const Eigen::Vector2d start_xy(0, 0), goal_xy(p.length, 0);

  // pillars: rejection-sample positions outside the free zones
  const int pillars = static_cast<int>(std::lround(p.density * p.length * p.width));
  for (int placed = 0, tries = 0; placed < pillars && tries < 100 * (pillars + 1); ++tries) {
    const Eigen::Vector2d c(ux(rng), uy(rng));
    const double r = ud(rng) / 2;
    if ((c - start_xy).norm() < r + p.free_radius || (c - goal_xy).norm() < r + p.free_radius)
      continue;
    w.cylinders.push_back(Cylinder{c, r, 0.0, p.pillar_height});
    ++placed;
  }

  // rings: vertical circles across the flight direction, outside the free zones
  std::uniform_real_distribution<double> ur(0.6, 1.0), uyaw(-30.0, 30.0);
  std::uniform_real_distribution<double> uz(p.flight_altitude - 0.2, p.flight_altitude + 0.3);
  const int rings = static_cast<int>(std::lround(p.ring_fraction * pillars));
  for (int placed = 0, tries = 0; placed < rings && tries < 100 * (rings + 1); ++tries) {
    Ring ring;
    ring.center = Eigen::Vector3d(ux(rng), uy(rng), 0);
    ring.radius = ur(rng);
    ring.center.z() = std::max(uz(rng), ring.radius + 0.2);
    ring.thickness = 0.06;
    ring.yaw_deg = uyaw(rng);
    const double reach = ring.radius + ring.thickness + p.free_radius;
    const Eigen::Vector3d start3(0, 0, p.flight_altitude);
    if ((ring.center - start3).norm() < reach || (ring.center - *w.goal).norm() < reach) continue;
    if (ring.center.z() + ring.radius + ring.thickness > p.ceiling) continue;
    w.rings.push_back(ring);
    ++placed;
  }
  return w;
}

}  // namespace quadsim::worlds
