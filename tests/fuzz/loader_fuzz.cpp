#include "tests/fuzz/loader_fuzz.hpp"

#include <stdexcept>

#include "sim/config.hpp"
#include "sim/mujoco_world.hpp"
#include "worlds/clearance.hpp"
#include "worlds/loader.hpp"

namespace quadsim::fuzz {

FuzzOutcome fuzzWorld(const std::string& text, bool compile_model) {
  worlds::World w;
  try {
    w = worlds::parseWorld(text, "fuzz.yaml");
    if (!worlds::startGoalProblem(w).empty()) return FuzzOutcome::kRefused;
  } catch (const InputError&) {
    return FuzzOutcome::kRefused;
  }
  // the loader reads back what it writes
  const std::string yaml = worlds::toYaml(w);
  worlds::World again;
  try {
    again = worlds::parseWorld(yaml, "fuzz-roundtrip.yaml");
  } catch (const InputError& e) {
    throw std::logic_error(std::string("toYaml() wrote what the loader refuses: ") + e.what());
  }
  if (worlds::toYaml(again) != yaml)
    throw std::logic_error("toYaml() -> parseWorld() changed the world:\n" + yaml);
  if (compile_model) const sim::MujocoWorld model(w, sim::defaultModelPath(), 1000.0);
  return FuzzOutcome::kAccepted;
}

FuzzOutcome fuzzConfig(const std::string& text) {
  sim::Config config;
  try {
    sim::applyConfigText(config, text, "fuzz.yaml");
  } catch (const InputError&) {
    return FuzzOutcome::kRefused;
  }
  const std::string yaml = sim::configYaml(config);
  sim::Config again;
  try {
    sim::applyConfigText(again, yaml, "fuzz-roundtrip.yaml");
  } catch (const InputError& e) {
    throw std::logic_error(std::string("config --yaml wrote what --config refuses: ") + e.what());
  }
  if (sim::configYaml(again) != yaml)
    throw std::logic_error("config --yaml -> --config changed the configuration:\n" + yaml);
  return FuzzOutcome::kAccepted;
}

}  // namespace quadsim::fuzz
