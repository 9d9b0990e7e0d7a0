#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dockpilot/model/VehicleParams.hpp"
#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot {

/// Docking station: a row of slots against the dock wall (the top edge of the workspace, y_max),
/// trucks and trailers parked in some of them, cars, bicycles, pedestrians and clutter in the
/// yard. Lengths [m].
struct DockingLayoutParams {
  double length = 100.0;     ///< yard along the dock (x)
  double depth = 60.0;       ///< yard from the dock out (y)
  int slots = 14;            ///< slots in the row
  double slot_width = 4.0;   ///< w_park = row pitch
  double slot_depth = 18.0;  ///< h_park
  double p_parked = 0.65;    ///< chance a non-target slot holds a parked trailer
  double p_tractor = 0.5;    ///< chance a parked trailer still has its tractor
  int obstacles_min = 3;     ///< yard obstacles (cars, bicycles, pedestrians, clutter)
  int obstacles_max = 8;
};

/// Construction site: a road along the bottom, a lane off it into the site (everything else
/// occupied), and a row of bays off the lane's east side.
struct ConstructionLayoutParams {
  double length = 100.0;
  double depth = 70.0;
  double road_width = 14.0;
  double lane_width_min = 26.0;  ///< room for the multi-maneuver reverse into a bay
  double lane_width_max = 32.0;
  double bay_width = 4.5;
  double bay_depth = 18.0;
  int bays = 3;
  int obstacles_min = 0;
  int obstacles_max = 4;
};

/// Maze: baffle walls across the yard, alternately from the bottom and the top, each leaving a
/// gap wide enough to turn the truck-trailer around its end; slots at the far end.
struct MazeLayoutParams {
  double length = 120.0;
  double depth = 80.0;
  int walls_min = 2;
  int walls_max = 3;
  double gap_min = 28.0;
  double gap_max = 34.0;
  double wall_thickness = 1.0;
  double slot_width = 4.5;
  double slot_depth = 18.0;
  int obstacles_min = 0;
  int obstacles_max = 4;
};

/// Parameters of the case generation tool (thesis 6.1.3). Every length [m].
struct ScenarioGeneratorParams {
  VehicleParams vehicle;    ///< written into every scene; footprints drive the placement
  SafetyZones safety;       ///< written into every scene
  double resolution = 0.2;  ///< [m] occupancy grid cell
  int poses = 5;            ///< truck-trailer initial poses per family
  int envs_min = 8;         ///< environment configurations per pose, drawn in [min, max]
  int envs_max = 12;
  int slot_choices = 3;          ///< target slots per environment (one case each)
  double start_clearance = 0.8;  ///< free margin around the initial footprints (beyond zones)
  double goal_clearance = 0.3;   ///< free margin around the footprints parked in a target slot
  double back_offset = 3.6;      ///< slot pose to closed edge (trailer rear overhang + 0.5)
  DockingLayoutParams docking;
  ConstructionLayoutParams construction;
  MazeLayoutParams maze;
};

/// Moving objects of the dynamic scenes (thesis 6.1.2.4, Figs. 6.9 / 6.10): passenger cars, then
/// trucks, and pedestrians crossing the yard on straight lanes along x between the truck's
/// initial pose and the slot row, so that the truck's way to its slot crosses them. Speeds [m/s],
/// times [s], lengths [m].
struct MovingObjectParams {
  int cars_min = 1, cars_max = 2;
  int trucks_min = 0, trucks_max = 1;
  int pedestrians_min = 0, pedestrians_max = 2;
  double car_speed_min = 3.0, car_speed_max = 7.0;
  double truck_speed_min = 2.0, truck_speed_max = 4.0;
  double pedestrian_speed_min = 0.8, pedestrian_speed_max = 1.5;
  /// When a car reaches the slot's x; trucks come `truck_after_min..max` later than the first
  /// car (the order of Fig. 6.10), pedestrians anywhere in [arrival_min, arrival_max].
  double arrival_min = 3.0, arrival_max = 30.0;
  double truck_after_min = 8.0, truck_after_max = 30.0;
  /// The actual motion is not constant-velocity: at a random instant each object's speed
  /// changes by a factor in [1 - speed_change, 1 + speed_change].
  double speed_change = 0.3;
  double pose_step = 0.5;  ///< spacing of the timed poses of the actual motion
  /// Lanes keep this far (beyond the object's half width and safety zone) from the truck's
  /// initial footprints and from the slot row.
  double lane_clearance = 2.0;
};

/// One generated case with a stable file stem, e.g. "docking_s7_p2_e05_c1".
struct GeneratedCase {
  std::string name;
  Scenario scenario;
};

/// The parking test-case generator (thesis 6.1.3): for a layout and a seed it builds a family of
/// cases as the thesis did: `poses` truck-trailer initial poses x `envs` environment
/// configurations per pose (obstacles of random number and type) x `slot_choices` target slots.
///
/// Deterministic and portable: every draw comes from PortableRandom (mt19937_64 raw words), each
/// pose and environment from its own sub-seed, so case k is the same whatever count is asked
/// for. No scene is trivially blocked: obstacles keep out of the initial footprints, of a
/// funnel in front of every candidate slot and of a driving corridor; every case's initial pose
/// and the final pose in its target slot are checked free (footprint_clear, exact geometry, and
/// the planners' TwoLevelCollisionChecker).
class ScenarioGenerator {
 public:
  explicit ScenarioGenerator(ScenarioGeneratorParams p = {});

  /// The first `count` cases of the family (count <= 0: poses x envs x slot_choices; a larger
  /// count adds further poses). Layout::Custom is not a generated layout: throws
  /// std::invalid_argument.
  std::vector<GeneratedCase> generate(Layout layout, std::uint64_t seed, int count = 0) const;

  /// The standard benchmark set: docking 5 poses x 8 environments x 3 slots (120), construction
  /// site 2 x 2 x 3 (12), maze 3 x 1 x 3 (9): 141 cases, like the thesis's 141.
  static std::vector<GeneratedCase> standard_set(std::uint64_t seed,
                                                 const ScenarioGeneratorParams& base = {});

  /// The dynamic test set: the first `count` docking cases of `seed`, each with moving objects
  /// (add_moving_objects with a per-case seed); names "dynamic_s<seed>_<k>".
  static std::vector<GeneratedCase> dynamic_set(std::uint64_t seed, int count,
                                                const MovingObjectParams& moving = {},
                                                const ScenarioGeneratorParams& base = {});

  /// The hard set (tests/data/scenarios/hard): hand-shaped scene families with random detail,
  /// each case carrying Scenario::expected (feasible or not, why, kind; `certified` is left for
  /// the edge's certification to fill). Names "hard_s<seed>_<kind>_<k>". The standard set's
  /// draws are untouched: every hard case has its own sub-seed. Kinds: funnel (obstacles in the
  /// approach funnel and the corridor), narrow_slot (3.2-3.5 m between parked trailers),
  /// far_start (facing away, far across the yard, 0.4 rad hitch angle), hitch_behind (H < 0),
  /// long_trailer (16 m), parallel (a gap along a kerb), kinked_corridor, bug_trap, and the
  /// infeasible walled_slot, too_narrow, enclosed_start, slot_taken.
  static std::vector<GeneratedCase> hard_set(std::uint64_t seed,
                                             const ScenarioGeneratorParams& base = {});

  const ScenarioGeneratorParams& params() const { return p_; }

 private:
  ScenarioGeneratorParams p_;
};

/// Adds moving objects (MovingObjectParams) to a docking scene, deterministically for `seed`.
/// Each object's DynamicObstacle::prediction is its actual motion (timed poses from t = 0 until
/// it has left the workspace, held there after); simulations hand the planner their own
/// perception of it. Objects whose lane cannot be placed are left out. Throws
/// std::invalid_argument for a scene without its target slot.
void add_moving_objects(Scenario& s, std::uint64_t seed, const MovingObjectParams& p = {});

/// Conservative free-space test used by the generator: both footprints at P lie inside the
/// workspace shrunk by `clearance`, farther than zone + clearance from every static obstacle
/// (moving objects at their current pose, with the unpredicted extra when they have no
/// prediction), and farther than `clearance` from every occupied cell. Exact polygon geometry.
bool footprint_clear(const Scenario& s, const TrailerAxleState& P, double clearance);

}  // namespace dockpilot
