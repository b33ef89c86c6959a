#include "planner/search/movingai.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace quadsim::planner::search {
namespace {

[[noreturn]] void fail(const std::string& path, long line, const std::string& what) {
  throw MovingAiError(path + ":" + std::to_string(line) + ": " + what);
}

}  // namespace

Grid3 loadMovingAiMap(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw MovingAiError(path + ": cannot open file");
  std::string word;
  Index size;
  if (!(in >> word >> size.x() >> size.y() >> size.z()) || word != "voxel" ||
      (size.array() <= 0).any())
    fail(path, 1, "expected 'voxel X Y Z' with positive sizes");
  if ((size.array() > 4096).any() ||
      static_cast<long>(size.x()) * size.y() * size.z() > kMaxMovingAiVoxels)
    fail(path, 1, "map too large (each side at most 4096, at most 2^30 voxels)");
  Grid3 grid(size);
  long line = 1;
  Index v;
  while (in >> v.x() >> v.y() >> v.z()) {
    ++line;
    if (!grid.inside(v)) fail(path, line, "voxel outside the map");
    grid.setBlocked(v, true);
  }
  if (!in.eof()) fail(path, line + 1, "expected 'x y z'");
  return grid;
}

std::vector<MovingAiProblem> loadMovingAiScenarios(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw MovingAiError(path + ": cannot open file");
  std::string text;
  std::getline(in, text);
  if (text.rfind("version", 0) != 0) fail(path, 1, "expected 'version 1'");
  std::getline(in, text);  // the map's file name
  std::vector<MovingAiProblem> out;
  long line = 2;
  while (std::getline(in, text)) {
    ++line;
    if (text.empty()) continue;
    std::istringstream ss(text);
    MovingAiProblem p;
    double ratio = 0;
    if (!(ss >> p.start.x() >> p.start.y() >> p.start.z() >> p.goal.x() >> p.goal.y() >>
          p.goal.z() >> p.optimal_length >> ratio))
      fail(path, line, "expected 'sx sy sz gx gy gz optimal_length ratio'");
    if ((p.start.array() < 0).any() || (p.goal.array() < 0).any())
      fail(path, line, "negative voxel coordinates");
    out.push_back(p);
  }
  return out;
}

}  // namespace quadsim::planner::search
