#pragma once
// The fuzz targets of the world and configuration loaders: one input text each, checked the way
// the program uses it. Bad input must end as InputError; any other exception, a crash
// or a hang is a bug. Shared by the deterministic mutation test (CI) and the libFuzzer target
// (scripts/fuzz.sh).

#include <string>

namespace quadsim::fuzz {

/// What became of one input.
enum class FuzzOutcome { kAccepted, kRefused };

/// A world file's text: parsed; when accepted, its start, goal and waypoints checked against its
/// obstacles (FCL and exact distances, as `world check`; an overlap refuses it), and its YAML
/// (toYaml()) parsed again to the same world; with `compile_model`, also composed with the
/// vehicle model and compiled by MuJoCo, as a flight does. Throws std::logic_error when the
/// round trip fails, and lets through whatever else is not an InputError.
FuzzOutcome fuzzWorld(const std::string& text, bool compile_model = false);

/// A configuration file's text: applied to the default configuration and validated, as
/// `--config` does; when accepted, its `config --yaml` text applied again to the same values.
FuzzOutcome fuzzConfig(const std::string& text);

}  // namespace quadsim::fuzz
