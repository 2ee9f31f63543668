#pragma once
// Editor operations on a scene spec: the pure functions behind the scene editor's commands
// (move, rotate, add, delete, duplicate, clipboard). They return a new scene; the document
// pushes it as one undo command. No Qt here, so every operation is testable on its own.

#include <string>
#include <vector>

#include "core/scene/scene.h"

namespace ink::widgets {

/// What an editor selection can point at.
enum class ItemKind { Object, Zone, Electrode, Waste, Stroke };

/// One selectable item of a scene: its kind and index (index 0 for the waste zone).
struct ItemRef {
  ItemKind kind = ItemKind::Object;
  int index = 0;
  bool operator==(const ItemRef& o) const { return kind == o.kind && index == o.index; }
  bool operator!=(const ItemRef& o) const { return !(*this == o); }
  bool operator<(const ItemRef& o) const {
    return kind != o.kind ? kind < o.kind : index < o.index;
  }
};

/// The item a validation field path names ("objects[2].size.x" -> object 2); false if none.
bool item_for_field(const std::string& field, ItemRef* item);
/// The object an oracle step's field names ("task.oracle[1].object" -> the object step 1 moves);
/// false if none.
bool oracle_item_for_field(const Scene& scene, const std::string& field, ItemRef* item);
/// The field path prefix of an item ("objects[2]", "electrodes.bars[1]", "waste_zone").
std::string field_of_item(const ItemRef& item);
/// True when the item exists in the scene.
bool item_exists(const Scene& scene, const ItemRef& item);
/// Every item of the scene (objects, zones, electrodes, waste zone).
std::vector<ItemRef> all_items(const Scene& scene);
/// Reference point of an item (pose position, zone centroid, waste centre).
Vec2 item_position(const Scene& scene, const ItemRef& item);
/// Yaw of an item (0 for polygons and the waste zone).
double item_yaw(const Scene& scene, const ItemRef& item);
/// Footprint polygon of an item in the world frame.
std::vector<Vec2> item_outline(const Scene& scene, const ItemRef& item);
/// Short human name ("cuboid box1", "robot + electrode", "waste zone").
std::string item_name(const Scene& scene, const ItemRef& item);

/// Moves the items by (dx, dy) meters.
Scene move_items(const Scene& scene, const std::vector<ItemRef>& items, double dx, double dy);
/// Rotates each item about its own reference point by `dyaw` radians (waste zone: unchanged).
Scene rotate_items(const Scene& scene, const std::vector<ItemRef>& items, double dyaw);
/// Removes objects, zones, strokes and the waste zone among the items (electrodes stay: a scene
/// always has four). Oracle actions of removed objects are dropped too.
Scene delete_items(const Scene& scene, const std::vector<ItemRef>& items);
/// Whether `items` contains anything delete_items would remove.
bool deletable(const std::vector<ItemRef>& items);

/// A fresh object id not used in the scene ("box1", "box2", ...).
std::string unique_object_id(const Scene& scene, const std::string& stem);
/// A fresh zone id.
std::string unique_zone_id(const Scene& scene, const std::string& stem);
/// A default object of `kind` centred at `at` (cuboid 50 mm, prism, ramp 120 x 60 x 20 mm).
Object default_object(const Scene& scene, ObjectKind kind, Vec2 at);
/// A default rectangular forbidden zone centred at `at`.
ForbiddenZone default_zone(const Scene& scene, Vec2 at);
/// A default waste zone (120 x 120 mm) centred at `at`.
WasteZone default_waste(Vec2 at);

/// Scene text holding only the objects and zones among `items` (a clipboard fragment: the
/// default workspace and electrodes around them, so core's scene I/O reads it back).
std::string items_to_fragment(const Scene& scene, const std::vector<ItemRef>& items);
/// Adds the objects and zones of a fragment (parsed with core's scene I/O, so a bad fragment
/// throws ink::Error / SceneError) to `scene`, offset by (dx, dy), with fresh ids. The added
/// items are returned through `added`.
Scene paste_fragment(const Scene& scene, const std::string& fragment, double dx, double dy,
                     std::vector<ItemRef>* added);
/// Copies of the items (objects and zones) offset by (dx, dy), with fresh ids.
Scene duplicate_items(const Scene& scene, const std::vector<ItemRef>& items, double dx, double dy,
                      std::vector<ItemRef>* added);

}  // namespace ink::widgets
