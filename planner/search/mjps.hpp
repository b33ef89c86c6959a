#pragma once
// M-JPS (Alg. 1 of the paper): JPS with the obstacle table, the density-weighted heuristic of
// eq. (10)-(11) with a λ adjusted online, the jump point table kept across searches, and the
// back end's feedback. See planner/search/README.md.

#include "planner/search/jps.hpp"
#include "planner/search/obstacle_table.hpp"

namespace quadsim::planner::search {

/// M-JPS parameters.
struct MJpsParams {
  double lambda = 1.0;  ///< initial density weight λ of eq. (10), [0, lambda_max]
  /// λ_Heur of eq. (10), > 0: the scale of the heuristic. At 2 the λ = 0 heuristic (Euclidean
  /// + Chebyshev) / 2 is admissible and consistent and M-JPS is JPS; below 2 the search is
  /// greedier: paths within max(1, 2 / λ_Heur)(1 + λ) of the optimum, found with fewer
  /// expansions. 1.5 flies as well as 2 when feedback returns to 2 (lambda_heur_feedback) and
  /// plans faster: 1.1-2.5x on quadsim bench optimizer, the most at low density (README.md)
  double lambda_heur = 1.5;
  int density_half_size = 2;  ///< voxels: the region R of eq. (9) is a (2h+1)³ cube (0.5 m
                              ///< at 0.1 m voxels: about the vehicle's size)
  int lattice = 16;           ///< period of the jump-point lattice that bounds runs (a power
                              ///< of two in [2, 64], jps.hpp): M-JPS expands many more nodes
                              ///< than JPS with the octile heuristic, so fewer jump points pay
                              ///< for longer runs (README.md); JPS alone uses 8
  double lambda_max = 4.0;    ///< feedback never raises λ above this
  double lambda_step = 0.5;   ///< feedback raises λ by this much per request
  /// λ_Heur of the searches after back-end feedback, > 0 (lambda_heur if that is larger): when
  /// the back end fails on a greedy path, the next one is planned closer to the optimum as well
  /// as farther from obstacles
  double lambda_heur_feedback = 2.0;
};
/// Declares MJpsParams' fields (common/fields.hpp).
void describeFields(MJpsParams& p, FieldList& f);
/// Checks the declared ranges, lambda <= lambda_max and a lattice that is a power of two (as the
/// MJps constructor does); throws InputError naming the first bad field.
void validate(const MJpsParams& p);

/// M-JPS. Not thread-safe; one instance per planner.
class MJps final : public FrontEnd {
 public:
  /// Throws std::invalid_argument for out-of-range parameters.
  explicit MJps(const MJpsParams& params = {});

  const char* name() const override { return "mjps"; }
  /// With λ = 0 and λ_Heur >= 2 the heuristic is admissible and the paths cheapest ones.
  bool optimal() const override { return lambda_ == 0 && lambda_heur_ >= 2; }

  /// Plans from `start` to `goal` with the current λ. The first call on a grid builds the
  /// obstacle table; after that, tell the planner what changed with mapChanged().
  SearchResult search(const Grid3& grid, const Index& start, const Index& goal,
                      const SearchParams& params = {}) override;

  /// The voxels in [lo, hi] changed: the obstacle table and the jump point table are updated
  /// there only, so the next search reuses the rest.
  void mapChanged(const Grid3& grid, const Index& lo, const Index& hi) override;

  /// Back-end feedback (Alg. 1 line 11, the paper's local re-partitioning): the optimizer
  /// could not make the path from `from` to `to` feasible, so λ rises by lambda_step (up to
  /// lambda_max), λ_Heur becomes max(lambda_heur, lambda_heur_feedback), and that sub-segment
  /// is planned again.
  /// Both stay so for later searches until resetLambda(); the local planner resets them at the
  /// start of every problem.
  SearchResult replanWithHigherLambda(const Grid3& grid, const Index& from, const Index& to,
                                      const SearchParams& params = {});
  /// The feedback of replanWithHigherLambda() without the search: λ and λ_Heur raised as it
  /// raises them, for a caller that knows the path already.
  void raiseLambda();
  /// Back to the configured initial λ and λ_Heur.
  void resetLambda() {
    lambda_ = params_.lambda;
    lambda_heur_ = params_.lambda_heur;
  }

  double lambda() const { return lambda_; }               ///< λ at the start of the next search
  double lambdaHeur() const { return lambda_heur_; }      ///< λ_Heur of the next search
  double lastLambdaUsed() const { return last_lambda_; }  ///< λ at the end of the last search
  int lastMonotonicityAdjustments() const { return last_adjustments_; }
  const ObstacleTable& obstacleTable() const { return table_; }
  const Jps& jps() const { return jps_; }

 private:
  MJpsParams params_;
  Jps jps_;
  ObstacleTable table_;
  std::uint64_t table_grid_ = 0;  // id and version of the grid the table was built on
  std::uint64_t table_version_ = 0;
  double lambda_;
  double lambda_heur_;
  double last_lambda_ = 0;
  int last_adjustments_ = 0;
};

}  // namespace quadsim::planner::search
