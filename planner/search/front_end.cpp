#include "planner/search/front_end.hpp"

#include <stdexcept>

#include "planner/search/astar.hpp"
#include "planner/search/jps.hpp"
#include "planner/search/mjps.hpp"

namespace quadsim::planner::search {

void describeFields(SearchParams& p, FieldList& f) {
  f.integer("max_expansions", p.max_expansions, 1, 2'000'000'000,
            "nodes a search takes from the open list at most");
  f.number("max_time_ms", p.max_time_ms, 0, 1e5,
           "ms, wall-clock budget of a search (0: none; checked every 1024 expansions)");
}

std::vector<std::string> frontEndNames() { return {"astar", "jps", "mjps"}; }

std::unique_ptr<FrontEnd> makeFrontEnd(const std::string& name) {
  if (name == "astar") return std::make_unique<AStar>();
  if (name == "jps") return std::make_unique<Jps>();
  if (name == "mjps") return std::make_unique<MJps>();
  throw std::invalid_argument("front end '" + name + "': must be astar, jps or mjps");
}

}  // namespace quadsim::planner::search
