#include "tests/fuzz/mutator.hpp"

#include <array>
#include <cctype>
#include <vector>

namespace quadsim::fuzz {
namespace {

// values that have broken readers and geometry libraries: limits of double, NaN and infinity,
// subnormals, integer overflow, empty and non-numeric text
constexpr std::array<const char*, 22> kValues = {"1e308",
                                                 "-1e308",
                                                 "1e16",
                                                 "-1e9",
                                                 ".nan",
                                                 ".inf",
                                                 "-.inf",
                                                 "0",
                                                 "-0",
                                                 "1e-320",
                                                 "9223372036854775808",
                                                 "-1",
                                                 "4294967296",
                                                 "''",
                                                 "x",
                                                 "~",
                                                 "[]",
                                                 "{}",
                                                 "[1, 2]",
                                                 "0x10",
                                                 "1e4",
                                                 "true"};

// YAML syntax that the readers must refuse or read correctly
constexpr std::array<const char*, 16> kSyntax = {"&a ",  "*a",   "!max ", "!!str ", "? ", "---\n",
                                                 "{",    "}",    "[",     "]",      ": ", "- ",
                                                 "\n  ", "<<: ", "#",     "\t"};

size_t pick(std::mt19937_64& rng, size_t n) {
  return n == 0 ? 0 : std::uniform_int_distribution<size_t>(0, n - 1)(rng);
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start < text.size()) {
    const size_t end = text.find('\n', start);
    out.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

std::string join(const std::vector<std::string>& ls) {
  std::string out;
  for (const std::string& l : ls) out += l + "\n";
  return out;
}

// the [begin, end) ranges of the number tokens in `text`
std::vector<std::pair<size_t, size_t>> numbers(const std::string& text) {
  std::vector<std::pair<size_t, size_t>> out;
  for (size_t i = 0; i < text.size();) {
    const bool starts = std::isdigit(static_cast<unsigned char>(text[i])) ||
                        (text[i] == '-' && i + 1 < text.size() &&
                         std::isdigit(static_cast<unsigned char>(text[i + 1])));
    if (!starts) {
      ++i;
      continue;
    }
    size_t j = i + 1;
    while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) ||
                               text[j] == '.' || text[j] == '-' || text[j] == '+'))
      ++j;
    out.emplace_back(i, j);
    i = j;
  }
  return out;
}

std::string mutateOnce(std::string text, std::mt19937_64& rng) {
  switch (pick(rng, 7)) {
    case 0: {  // a number replaced by an extreme value
      const auto nums = numbers(text);
      if (nums.empty()) break;
      const auto [b, e] = nums[pick(rng, nums.size())];
      text.replace(b, e - b, kValues[pick(rng, kValues.size())]);
      break;
    }
    case 1: {  // a line deleted
      auto ls = lines(text);
      if (ls.empty()) break;
      ls.erase(ls.begin() + static_cast<long>(pick(rng, ls.size())));
      text = join(ls);
      break;
    }
    case 2: {  // a line duplicated (duplicate keys, more items)
      auto ls = lines(text);
      if (ls.empty()) break;
      const size_t i = pick(rng, ls.size());
      ls.insert(ls.begin() + static_cast<long>(i), ls[i]);
      text = join(ls);
      break;
    }
    case 3: {  // two lines swapped
      auto ls = lines(text);
      if (ls.size() < 2) break;
      std::swap(ls[pick(rng, ls.size())], ls[pick(rng, ls.size())]);
      text = join(ls);
      break;
    }
    case 4:  // YAML syntax inserted
      text.insert(pick(rng, text.size() + 1), kSyntax[pick(rng, kSyntax.size())]);
      break;
    case 5:  // a byte replaced
      if (!text.empty()) text[pick(rng, text.size())] = static_cast<char>(pick(rng, 256));
      break;
    default:  // cut short
      text.resize(pick(rng, text.size() + 1));
      break;
  }
  return text;
}

}  // namespace

std::string mutate(const std::string& text, std::mt19937_64& rng) {
  std::string out = text;
  const size_t n = 1 + pick(rng, 4);
  for (size_t k = 0; k < n; ++k) out = mutateOnce(std::move(out), rng);
  return out;
}

}  // namespace quadsim::fuzz
