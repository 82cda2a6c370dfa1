#pragma once
// World meshes from files: plain meshes (OBJ, PLY, STL, COLLADA and the other formats assimp
// reads) and Gazebo model folders and world files (SDF).
//
// Axes and units. The world is z up, in metres. COLLADA files declare their unit
// (<asset><unit meter=...>) and up axis (<up_axis>): assimp applies both itself (it scales the
// root node and turns a Z_UP file to y up), and this loader then turns y up to z up, so each is
// applied exactly once and `y_up` is not used for them. Other formats have no unit or axis:
// `scale` multiplies their coordinates and `y_up` turns a y-up file to z up, (x, y, z) ->
// (x, -z, y).
//
// Gazebo. COLLADA meshes of Gazebo models get their unit but, as in Gazebo, not their up axis
// (see GazeboOptions::apply_collada_up_axis). A model folder holds model.sdf (or the newest
// SDF file its model.config names); each <link> (with its <pose>) holds <visual> or
// <collision> elements (with their <pose>) whose <geometry> is a <mesh> (<uri>, <scale>), a
// <box> (<size>), a <cylinder> (<radius>, <length>) or a <plane> (<normal>, <size>). Nested
// <model>s and <include>s are followed. Poses are "x y z roll pitch yaw" relative to the
// parent element (R = Rz(yaw) Ry(pitch) Rx(roll)); poses relative to another named frame are
// refused. URIs: model://NAME/rest looks for the folder NAME as the model folder itself (if so
// named), beside it, then in the model paths; file:// and plain paths are taken relative to
// the .sdf or .world file's folder or, failing that, to one of its ancestors (Gazebo resolves
// them against its working folder: "file://models/NAME/meshes/x.dae").

#include <filesystem>
#include <string>
#include <vector>

#include "hobos/sim/world.h"
#include "hobos/sim/world_mesh.h"

namespace hobos::io {

// Loads every triangle of the file (node transforms applied, polygons triangulated, identical
// vertices joined; points and lines dropped). One surface per material, named
// "<file stem>/<material>" (the mesh's name for meshes without a material). Throws InputError
// naming the file (and assimp's message) if it is missing, unreadable, or has no triangles.
[[nodiscard]] sim::WorldMesh loadMeshFile(const std::filesystem::path& path, double scale = 1.0,
                                          bool y_up = false);

enum class GazeboGeometry { kVisual, kCollision };

struct GazeboOptions {
  GazeboGeometry geometry = GazeboGeometry::kVisual;  // which elements of each link to load
  // Folders holding model folders, searched for model://NAME after the defaults.
  std::vector<std::filesystem::path> model_paths;
  // Gazebo ignores COLLADA's <up_axis> (gazebo-classic issue 1305): meshes made for it are z
  // up whatever they declare (the AWS hospital's declare Y_UP and are z up), so by default it
  // is ignored here too. Set to turn Y_UP meshes to z up as the COLLADA standard says.
  bool apply_collada_up_axis = false;
  // When set, geometry types that are not supported (sphere, capsule, heightmap, ...) and
  // includes that cannot be resolved are skipped and described here instead of thrown.
  std::vector<std::string>* skipped = nullptr;
};

// Loads model.sdf of a Gazebo model folder. Surfaces are named
// "<model>::<link>::<visual>" (a mesh's own surfaces get "/<material>" after that). Throws
// InputError naming the file and line on malformed SDF, an unresolved URI or a bad mesh.
[[nodiscard]] sim::WorldMesh loadGazeboModel(const std::filesystem::path& folder,
                                             const GazeboOptions& options = {});

// Loads a Gazebo world file: its <include>s (<uri>model://NAME</uri>, <pose>, <name>) and
// inline <model>s. model://NAME is looked up in the world file's folder, its models/ folder,
// ../models beside it, then options.model_paths; model://sun and model://ground_plane, when not
// found, are Gazebo's built-ins (nothing, and a 100 m x 100 m quad at z = 0). The world's name
// is its <world name>; the explore box is the mesh's bounds without a built-in ground plane;
// there are no robot starts or objects.
[[nodiscard]] sim::World loadGazeboWorld(const std::filesystem::path& world_file,
                                         const GazeboOptions& options = {});

}  // namespace hobos::io
