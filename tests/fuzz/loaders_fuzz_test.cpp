// The world and configuration loaders under 10,000 mutated worlds and 10,000 mutated
// configurations (deterministic: the same mutants on every run), and the inputs that once broke
// them. Every input is either accepted (and round-trips) or refused with an InputError.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "sim/config.hpp"
#include "tests/fuzz/loader_fuzz.hpp"
#include "tests/fuzz/mutator.hpp"
#include "worlds/yaml_util.hpp"

namespace quadsim::fuzz {
namespace {

namespace fs = std::filesystem;

constexpr int kMutants = 10000;

std::vector<std::string> files(const fs::path& dir, const std::string& prefix) {
  std::vector<fs::path> paths;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".yaml" && e.path().filename().string().rfind(prefix, 0) == 0)
      paths.push_back(e.path());
  std::sort(paths.begin(), paths.end());  // the same order, so the same mutants
  std::vector<std::string> out;
  for (const fs::path& p : paths) out.push_back(worlds::readFile(p.string()));
  return out;
}

struct Tally {
  int accepted = 0, refused = 0, failures = 0;
};

// runs `target` on `mutants` mutants of the seed texts; a failure reports its input
template <typename Target>
Tally fuzz(const std::vector<std::string>& seeds, Target target, std::uint64_t rng_seed) {
  std::mt19937_64 rng(rng_seed);
  Tally t;
  for (int k = 0; k < kMutants && t.failures < 5; ++k) {
    const std::string text = mutate(seeds[static_cast<size_t>(k) % seeds.size()], rng);
    try {
      (target(text, k) == FuzzOutcome::kAccepted ? t.accepted : t.refused)++;
    } catch (const std::exception& e) {
      ++t.failures;
      ADD_FAILURE() << "mutant " << k << ": " << e.what() << "\n--- input ---\n" << text;
    }
  }
  return t;
}

TEST(LoaderFuzz, MutatedWorldsAreReadOrRefusedCleanly) {
  const std::vector<std::string> seeds = files(fs::path(QUADSIM_SOURCE_DIR) / "worlds", "");
  ASSERT_FALSE(seeds.empty());
  // every 20th mutant compiled by MuJoCo as well (when accepted)
  const Tally t = fuzz(
      seeds, [](const std::string& s, int k) { return fuzzWorld(s, k % 20 == 0); }, 1);
  EXPECT_EQ(t.failures, 0);
  // the mutants reach past the parser: many still load (and round-trip), many are refused
  EXPECT_GT(t.accepted, kMutants / 10) << t.refused << " refused";
  EXPECT_GT(t.refused, kMutants / 10) << t.accepted << " accepted";
  std::printf("[fuzz] worlds: %d accepted, %d refused\n", t.accepted, t.refused);
}

TEST(LoaderFuzz, MutatedConfigurationsAreReadOrRefusedCleanly) {
  sim::Config defaults;
  const std::vector<std::string> seeds = {
      sim::configYaml(defaults),
      "planner:\n  name: ego\n  horizon_s: 3\nperception:\n  map:\n    resolution_m: 0.1\n"
      "    window_size_m: [20, 20, 6]\nloop:\n  extra_time_s: 30\n"};
  const Tally t = fuzz(
      seeds, [](const std::string& s, int) { return fuzzConfig(s); }, 2);
  EXPECT_EQ(t.failures, 0);
  // (a configuration has ~150 keys with ranges: most mutants are refused)
  EXPECT_GT(t.accepted, kMutants / 20) << t.refused << " refused";
  EXPECT_GT(t.refused, kMutants / 10) << t.accepted << " accepted";
  std::printf("[fuzz] configurations: %d accepted, %d refused\n", t.accepted, t.refused);
}

// each input that once crashed, hung or was misread: refused now
TEST(LoaderFuzz, RegressionInputsAreRefused) {
  const fs::path dir = fs::path(QUADSIM_SOURCE_DIR) / "tests" / "data" / "fuzz";
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".yaml") continue;
    const std::string text = worlds::readFile(e.path().string());
    const FuzzOutcome o = name.rfind("config_", 0) == 0 ? fuzzConfig(text) : fuzzWorld(text);
    EXPECT_EQ(o, FuzzOutcome::kRefused) << name;
    ++n;
  }
  EXPECT_GE(n, 10);
}

}  // namespace
}  // namespace quadsim::fuzz
