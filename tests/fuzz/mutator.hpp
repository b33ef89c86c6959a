#pragma once
// Deterministic mutations of YAML text for the loaders' fuzz test: numbers replaced by extreme
// values, lines deleted, duplicated or swapped, YAML syntax inserted, bytes replaced, text cut
// short. The same seed gives the same mutant.

#include <random>
#include <string>

namespace quadsim::fuzz {

/// `text` with 1-4 random mutations drawn from `rng`.
std::string mutate(const std::string& text, std::mt19937_64& rng);

}  // namespace quadsim::fuzz
