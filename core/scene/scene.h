#pragma once
// The editable scene spec: workspace, electrodes, objects, zones, ink, task and parameters.
// Everything else (terrain, Bullet world, observations) is compiled from it and never edits it.
// Units: SI (meters, radians). Frame: DESIGN.md (origin at the table corner, z up).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ink {

struct Vec2 {
  double x = 0, y = 0;
};
struct Vec3 {
  double x = 0, y = 0, z = 0;
};
/// Planar pose on the table: position and rotation about z.
struct Pose2 {
  double x = 0, y = 0, yaw = 0;
};
struct Color {
  std::uint8_t r = 128, g = 128, b = 128;
};

/// Workspace rectangle [0, size_x] x [0, size_y] and the raster resolution of its terrain.
struct Workspace {
  double size_x = 0.80;
  double size_y = 0.60;
  double resolution = 0.0025;  ///< meters per pixel of terrain/heightmap
  std::string extra;           ///< unknown JSON fields, kept verbatim for round trips
};

enum class Side { Robot, Power };
enum class Polarity { Positive, Negative };

/// A metal bar. Its long axis is local x (rotated by yaw); the inner tip is the end nearest the
/// workspace centre, where the ink starts or ends.
struct Electrode {
  Side side = Side::Robot;
  Polarity polarity = Polarity::Positive;
  Vec2 center;
  double yaw = 0;
  double length = 0.06;
  double width = 0.012;
  double thickness = 0.0005;
  Color color{190, 190, 200};
  std::string extra;
};

/// Circuit A joins robot+ to power+, circuit B joins robot- to power-.
enum class CircuitId { A = 0, B = 1 };

struct Electrodes {
  bool inverted = false;        ///< power pair swapped so circuits A and B must cross
  std::vector<Electrode> bars;  ///< exactly four: one per (side, polarity)
  std::string extra;
};

enum class ObjectKind { Cuboid, Prism, Ramp };

/// A rigid object resting on the table (or at base height z).
/// cuboid: size = (x, y, z) extents. prism: size = (length along the ridge, base width, height),
/// ridge along local x. ramp: travel axis local x: entry slope, flat deck, exit slope; size.y =
/// width, size.z = deck height, size.x = deck_length + 2 slope_length (derived).
struct Object {
  std::string id;
  ObjectKind kind = ObjectKind::Cuboid;
  Pose2 pose;
  std::string pose_extra;  ///< unknown JSON fields of the pose
  double z = 0;            ///< base height above the table (0 = on the table)
  Vec3 size{0.05, 0.05, 0.05};
  double deck_length = 0;   ///< ramp only
  double slope_length = 0;  ///< ramp only
  bool movable = true;
  Color color{200, 60, 60};
  std::string extra;
};

enum class ZoneShape { Rect, Polygon };

/// A region ink must not be drawn on (liquid, sand...), unless an object covers it.
struct ForbiddenZone {
  std::string id;
  ZoneShape shape = ZoneShape::Rect;
  Pose2 center;              ///< rect: centre and rotation
  Vec2 size;                 ///< rect: full extents along local x, y
  std::vector<Vec2> points;  ///< polygon: vertices in order (>= 3)
  Color color{140, 90, 50};
  std::string extra;

  /// The zone as a polygon (rect corners or the polygon itself).
  std::vector<Vec2> polygon() const;
};

/// Axis-aligned area where removed obstacles are put.
struct WasteZone {
  Vec2 min, max;
  Color color{70, 110, 220};
  std::string extra;
};

/// Ink already on the surface: a 3D polyline (z = surface it lies on) of a given width.
struct InkStroke {
  CircuitId circuit = CircuitId::A;
  double width = 0.004;
  std::vector<Vec3> points;
  std::string extra;
};

/// One expert pick-and-place: move object `object` to `place`.
struct OracleAction {
  std::string object;
  Pose2 place;
  std::string extra;        ///< unknown JSON fields of the action
  std::string place_extra;  ///< unknown JSON fields of its place pose
};

struct TaskInfo {
  std::string name;  ///< one of the seven paper tasks, or empty for a hand-made scene
  std::uint64_t seed = 0;
  int steps = -1;  ///< pick-and-place steps per episode; -1 = number of movable objects
  std::vector<OracleAction> oracle;  ///< expert solution, if known
  std::string extra;
};

/// Paper reward: r = exp(mu * (mincost - cost) / cost), total = wA rA + wB rB.
struct RewardParams {
  double mu = 1.0;
  double weight_a = 0.5;
  double weight_b = 0.5;
  std::string extra;
};

/// The ink: trace width, sheet resistance and wet film thickness (for the volume estimate).
struct InkParams {
  double width = 0.004;
  double sheet_resistance = 2.0;  ///< ohm per square
  double wet_thickness = 0.0001;  ///< meters of wet film, for ink volume
  std::string extra;
};

/// Where the arm stands: base frame origin (world frame) and its rotation about z.
/// Default: centred on the long side y = 0, 0.10 m off the table edge, facing +y.
struct RobotPlacement {
  Vec3 base{0.40, -0.10, 0.0};
  double yaw = 1.5707963267948966;
  double reach = 0.9;  ///< meters from the base axis the gripper can reach (Jaco2: about 0.9)
  /// Distances from the base axis (meters) between which the gripper points straight down at
  /// every height from the table to the primitives' safe height (the Jaco2: 0.1875 .. 0.7025,
  /// docs/simulation.md). Outside it the grasp IK tilts the gripper, which lowers one open
  /// fingertip by 15 mm or more: a low object held across the radial direction (a parked ramp)
  /// cannot be picked there. The task generators keep every pick and place within it.
  double grasp_reach_min = 0.19;
  double grasp_reach_max = 0.70;
  std::string extra;
};

/// True when (x, y) lies within the robot's straight-down grasp reach (see RobotPlacement).
bool within_grasp_reach(const RobotPlacement& robot, Vec2 p);

/// Planner parameters (slopes are rise over run, dimensionless).
struct PlannerParams {
  double min_slope = 0.15;           ///< gradient below this is level
  double max_slope = 0.5;            ///< steeper than this is a wall
  double clearance_margin = 0.003;   ///< added to the ink half-width
  double insulation_height = 0.008;  ///< surface must be this far above ink/zone to cross it
  double groove_spacing = 0.025;     ///< paper planner: spacing of layer-1 nodes on a groove
  std::string extra;
};

struct Scene {
  static constexpr const char* kFormat = "inkstudio-scene";
  static constexpr int kVersion = 1;

  std::string name;
  std::string description;
  Workspace workspace;
  Electrodes electrodes;
  std::vector<Object> objects;
  std::vector<ForbiddenZone> zones;
  std::optional<WasteZone> waste;
  std::vector<InkStroke> strokes;
  TaskInfo task;
  RewardParams reward;
  InkParams ink;
  PlannerParams planner;
  RobotPlacement robot;
  std::string extra;  ///< unknown top-level fields

  /// The electrode bar for (side, polarity); throws std::out_of_range if missing.
  const Electrode& electrode(Side side, Polarity polarity) const;
  /// Pick-and-place steps of an episode (task.steps, or the number of movable objects).
  int episode_steps() const;
  /// Index of the object with this id, or -1.
  int find_object(const std::string& id) const;
};

/// Polarity of a circuit's electrodes.
inline Polarity circuit_polarity(CircuitId c) {
  return c == CircuitId::A ? Polarity::Positive : Polarity::Negative;
}
const char* to_string(ObjectKind k);
/// One object kind as the Add palette and the Scene menu show it.
struct ObjectKindInfo {
  ObjectKind kind;
  const char* label;        ///< "Cuboid", "Prism", "Ramp"
  const char* description;  ///< one line
};
/// Every object kind, in the order the app offers them.
const std::vector<ObjectKindInfo>& all_object_kinds();
const char* to_string(CircuitId c);

/// Inner tip of a bar: the end of its long axis nearer the workspace centre.
Vec2 electrode_tip(const Electrode& e, const Workspace& ws);
/// Corners of the bar's footprint (counter-clockwise).
std::array<Vec2, 4> electrode_corners(const Electrode& e);
/// Corners of an object's footprint (counter-clockwise) in the world frame.
std::array<Vec2, 4> object_corners(const Object& o);
/// Full ramp length along its travel axis (deck + 2 slopes), or size.x for other kinds.
double object_length(const Object& o);
/// How many yaw turns in [0, 2 pi) map the object onto itself (its shape, colour and
/// footprint; the identity counts): a square cuboid 4, any other cuboid, a prism (ridge
/// centred) or a ramp (equal entry and exit slopes) 2. Rotation labels of such objects are
/// taken modulo 2 pi / symmetry (learning: one canonical rotation bin).
int rotational_symmetry(const Object& o);
/// Height of an object's top surface above its base at world point p, or a negative value
/// when p is outside its footprint.
double object_height_at(const Object& o, Vec2 p);

/// How the 2-finger gripper takes an object (meters): the one rule the simulation's picks and
/// the rig's program share.
struct GraspRule {
  double grasp_depth = 0.02;        ///< fingertips this far below the top of a tall object
  double finger_clearance = 0.003;  ///< fingertips at least this far above the surface beside it
  double min_engagement = 0.005;    ///< at least this much finger pad on the object
  double finger_reach = 0.05;       ///< open fingertips +/- this far from the centre across yaw
};

/// Fingertip height above the surface an object of `height` stands on: height - grasp_depth for
/// tall objects; for low ones the middle of the window [finger_clearance, height -
/// min_engagement], which tolerates the same z error up and down; never below
/// finger_clearance.
double grasp_tip_height(double height, const GraspRule& rule);

/// The oracle's pick of `o`: at its centre, the fingers closing across its narrower horizontal
/// extent (yaw along the wider one).
Pose2 oracle_pick(const Object& o);

/// The object an open fingertip of a pick of object `i` of `s` at `pick` (+/- finger_reach
/// across pick.yaw) lands on when that object stands taller than object i's top less
/// min_engagement + finger_clearance, or -1 when both tips have room. On such a neighbour the
/// gripper closes above object i and the simulation's pick grasps nothing (all-in-one seed 23:
/// a 31 mm prism 22 mm beside a 46 mm cuboid).
int pick_finger_blocker(const Scene& s, int i, Pose2 pick, const GraspRule& rule = {});

/// An oracle step whose pick has no room for the open fingers (indices into Scene::objects).
struct BlockedPick {
  int step = -1;     ///< index into the oracle
  int object = -1;   ///< the object the step picks
  int blocker = -1;  ///< the neighbour an open fingertip lands on
};
/// The steps of `oracle` whose oracle_pick has a fingertip on a taller neighbour
/// (pick_finger_blocker), each judged after the steps before it moved their objects to their
/// places; the walk stops at a step naming no object of `s`.
std::vector<BlockedPick> blocked_oracle_picks(const Scene& s,
                                              const std::vector<OracleAction>& oracle,
                                              const GraspRule& rule = {});

/// A ramp object (its footprint length is deck_length + 2 slope_length).
Object make_ramp(const std::string& id, Pose2 pose, double width, double height, double deck_length,
                 double slope_length);

/// The default four bars (normal or inverted layout) for a workspace.
std::vector<Electrode> default_electrodes(const Workspace& ws, bool inverted);
/// A scene with the default workspace, electrodes and parameters and no objects.
Scene make_empty_scene(bool inverted);

}  // namespace ink
