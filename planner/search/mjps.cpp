#include "planner/search/mjps.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace quadsim::planner::search {
namespace {

// eq. (10)-(11): h(p, q) = (D(p, q) + D_cheb(p, q)) (1 + λ f_dens(p)) / λ_Heur, with the
// monotonicity check of Alg. 1 on every generated edge.
//
// The check: the heuristic may not drop along an edge by more than W times the edge's cost
// (W-consistency, h(x) <= W c(x, y) + h(y)), W = max(1, 2 / λ_Heur)(1 + λ0), λ0 the λ at the start
// of the search. The base (D + D_cheb) / λ_Heur is (2 / λ_Heur)-consistent (both distances change
// by at most an edge's length, and an edge costs its length); the density term breaks the
// inequality where f_dens falls sharply far from the goal. When an edge fails, λ is lowered to
// the largest value that satisfies it, and the search goes on with that λ. Bound: h / W is
// consistent, so without reopening closed nodes the path costs at most max(1, W) times the
// optimum. λ_Heur = 2, λ = 0 is JPS (W = 1, the optimum); the defaults λ_Heur = 1.5, λ = 1 give
// W = 8/3 (after feedback, λ_Heur = 2 and λ = 1.5: W = 2.5); λ_Heur = 1, λ = 1 gives W = 4 in the
// worst case. Paths are a few percent longer than the optimum in forests (README.md).
class DensityHeuristic final : public Jps::Heuristic {
 public:
  DensityHeuristic(const ObstacleTable& table, double lambda, double lambda_heur)
      : table_(table),
        lambda_(lambda),
        w_(std::max(1.0, 2.0 / lambda_heur) * (1.0 + lambda)),
        lambda_heur_(lambda_heur) {}

  double operator()(const Index& p, const Index& q) const override {
    const Terms& t = terms(p, q, last_to_);
    return t.base * (1.0 + lambda_ * t.density);
  }
  void onEdge(const Index& from, const Index& to, double cost, const Index& goal) override {
    if (lambda_ <= 0) return;
    const double w = w_;
    // the search generates several edges from one node, and asks for h(to) right after the
    // edge: each voxel's terms are computed once
    const Terms &x = terms(from, goal, last_from_), &y = terms(to, goal, last_to_);
    const double hx = x.base, hy = y.base, fx = x.density, fy = y.density;
    // h(x) - h(y) = (hx - hy) + λ (hx fx - hy fy) <= w c
    const double slope = hx * fx - hy * fy;
    if ((hx - hy) + lambda_ * slope <= w * cost + 1e-12) return;
    lambda_ = slope > 0 ? std::max(0.0, (w * cost - (hx - hy)) / slope) : 0.0;
    ++adjustments_;
  }
  double lambda() const { return lambda_; }
  int adjustments() const { return adjustments_; }

 private:
  // a voxel's two factors of h: the distance term and f_dens
  struct Terms {
    Index p{-1, -1, -1}, goal{-1, -1, -1};
    double base = 0, density = 0;
  };
  const Terms& terms(const Index& p, const Index& goal, Terms& cache) const {
    if (cache.p != p || cache.goal != goal) {
      const Eigen::Vector3d d = (goal - p).cast<double>().cwiseAbs();
      cache = {p, goal, (d.norm() + d.maxCoeff()) / lambda_heur_, table_.density(p)};
    }
    return cache;
  }

  const ObstacleTable& table_;
  double lambda_, w_, lambda_heur_;
  mutable Terms last_from_, last_to_;
  int adjustments_ = 0;
};

// the parameters checked before the members are built from them
const MJpsParams& checked(const MJpsParams& p) {
  validate(p);
  return p;
}

}  // namespace

void describeFields(MJpsParams& p, FieldList& f) {
  f.number("lambda", p.lambda, 0, 100, "initial density weight λ of eq. 10 (at most lambda_max)");
  f.number("lambda_heur", p.lambda_heur, 0.1, 100, "λ_Heur of eq. 10");
  f.integer("density_half_size", p.density_half_size, 1, 10,
            "voxels: region R of eq. 9 is a (2h+1)^3 cube");
  f.integer("lattice", p.lattice, 2, 64,
            "jump-point lattice period bounding JPS runs (a power of two)");
  f.number("lambda_max", p.lambda_max, 0, 100, "feedback never raises λ above this");
  f.number("lambda_step", p.lambda_step, 0.01, 100, "feedback raises λ by this");
  f.number("lambda_heur_feedback", p.lambda_heur_feedback, 0.1, 100,
           "λ_Heur after back-end feedback (at least lambda_heur)");
}

void validate(const MJpsParams& p) {
  checkFields(p, "M-JPS");
  if (!Jps::validLattice(p.lattice)) throw InputError("M-JPS: lattice must be a power of two");
  if (!(p.lambda <= p.lambda_max)) throw InputError("M-JPS: need lambda <= lambda_max");
}

MJps::MJps(const MJpsParams& p)
    : params_(checked(p)),
      jps_(p.lattice),
      table_(p.density_half_size),
      lambda_(p.lambda),
      lambda_heur_(p.lambda_heur) {}

SearchResult MJps::search(const Grid3& grid, const Index& start, const Index& goal,
                          const SearchParams& params) {
  const SearchClock clock;  // time_ms counts the table build as well as the search
  // the obstacle table follows the grid: built on a new grid, rebuilt on unreported changes
  if (table_grid_ != grid.id() || table_version_ != grid.version()) {
    table_.build(grid);
    table_grid_ = grid.id();
    table_version_ = grid.version();
  }
  DensityHeuristic h(table_, lambda_, lambda_heur_);
  SearchResult r = jps_.search(grid, start, goal, params, &h);
  last_lambda_ = h.lambda();
  last_adjustments_ = h.adjustments();
  r.time_ms = clock.elapsedMs();
  return r;
}

void MJps::mapChanged(const Grid3& grid, const Index& lo, const Index& hi) {
  if (table_grid_ == grid.id()) {
    table_.update(grid, lo, hi);
    table_version_ = grid.version();
  }
  jps_.invalidate(grid, lo, hi);
  jps_.adoptVersion(grid);
}

SearchResult MJps::replanWithHigherLambda(const Grid3& grid, const Index& from, const Index& to,
                                          const SearchParams& params) {
  raiseLambda();
  return search(grid, from, to, params);
}

void MJps::raiseLambda() {
  lambda_ = std::min(params_.lambda_max, lambda_ + params_.lambda_step);
  // feedback never makes the search greedier than configured
  lambda_heur_ = std::max(params_.lambda_heur, params_.lambda_heur_feedback);
}

}  // namespace quadsim::planner::search
