#include "sim/gnuplot.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "worlds/loader.hpp"

namespace quadsim::sim {

void requireGnuplot(const std::string& command) {
  if (std::system("gnuplot --version > /dev/null 2>&1") != 0)
    throw InputError(command +
                             ": gnuplot not found (the figures need it; "
                             "scripts/setup-deps.sh installs gnuplot-nox)");
}

std::string gnuplotQuoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

namespace {
std::string shellQuoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
}  // namespace

void drawFigure(const std::string& dir, const std::string& name, int width, int height,
                const std::string& body, const std::string& data_dir) {
  namespace fs = std::filesystem;
  const fs::path data = data_dir.empty() ? fs::path(dir) / "data" : fs::path(data_dir);
  fs::create_directories(data);
  const fs::path script = data / (name + ".gp"), log = data / (name + ".log");
  {
    std::ofstream gp(script);
    const std::string size = std::to_string(width) + "," + std::to_string(height);
    gp << "set terminal pngcairo size " << size << " font 'Sans,11'\n"
       << "set output " << gnuplotQuoted((fs::path(dir) / (name + ".png")).string()) << "\n"
       << body << "\nunset output\nreset\n"
       << "set terminal svg size " << size << " font 'Sans,11' background rgb 'white'\n"
       << "set output " << gnuplotQuoted((fs::path(dir) / (name + ".svg")).string()) << "\n"
       << body << "\nunset output\n";
    if (!gp) throw std::runtime_error(script.string() + ": cannot write");
  }
  const std::string command =
      "gnuplot " + shellQuoted(script.string()) + " > " + shellQuoted(log.string()) + " 2>&1";
  if (std::system(command.c_str()) != 0)
    throw std::runtime_error("gnuplot failed on " + script.string() + ": see " + log.string());
}

}  // namespace quadsim::sim
