#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/io/world_file.h"
#include "hobos/io/world_loader.h"
#include "hobos/sim/world_generators.h"
#include "support/temp_folder.h"

namespace hobos::io {
namespace {

namespace fs = std::filesystem;

// A fresh folder per test (folder_), removed afterwards.
class WorldLoaderTest : public ::testing::Test {
 protected:
  fs::path write(const fs::path& relative, const std::string& text) const {
    const fs::path path = folder_ / relative;
    fs::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  // The message of the InputError `load` throws (fails the test if it throws none).
  template <typename Load>
  static std::string errorOf(Load load) {
    try {
      load();
    } catch (const InputError& error) {
      return error.what();
    }
    ADD_FAILURE() << "no InputError";
    return "";
  }

  test::TempFolder temp_{"hobos_worlds"};
  const fs::path& folder_ = temp_.path();
};

// One triangle with corners 100, 200 and 300 units along x, y and z.
std::string colladaTriangle(const std::string& meter, const std::string& up_axis) {
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="unit" meter=")" +
         meter + R"("/><up_axis>)" + up_axis + R"(</up_axis></asset>
  <library_geometries>
    <geometry id="g" name="g"><mesh>
      <source id="g-pos">
        <float_array id="g-pos-a" count="9">100 0 0  0 200 0  0 0 300</float_array>
        <technique_common><accessor source="#g-pos-a" count="3" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/>
          <param name="Z" type="float"/>
        </accessor></technique_common>
      </source>
      <vertices id="g-v"><input semantic="POSITION" source="#g-pos"/></vertices>
      <triangles count="1">
        <input semantic="VERTEX" source="#g-v" offset="0"/><p>0 1 2</p>
      </triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n" name="n">
    <instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
}

void expectVertices(const sim::WorldMesh& mesh, const std::vector<Vec3f>& expected) {
  ASSERT_EQ(mesh.vertices.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i)
    EXPECT_EQ(mesh.vertices[i], expected[i])
        << "vertex " << i << ": " << mesh.vertices[i].transpose();
}

// ---- mesh files ------------------------------------------------------------------------

TEST_F(WorldLoaderTest, ColladaUnitAndYUpAreAppliedOnce) {
  // Centimetres, y up: (1, 0, 0), (0, 2, 0), (0, 0, 3) m with y up are (x, -z, y) with z up.
  const sim::WorldMesh y_up = loadMeshFile(write("y.dae", colladaTriangle("0.01", "Y_UP")));
  expectVertices(y_up, {Vec3f(1, 0, 0), Vec3f(0, 0, 2), Vec3f(0, -3, 0)});
  ASSERT_EQ(y_up.triangles.size(), 1u);
  // Already z up: unchanged but for the unit.
  const sim::WorldMesh z_up = loadMeshFile(write("z.dae", colladaTriangle("0.01", "Z_UP")));
  expectVertices(z_up, {Vec3f(1, 0, 0), Vec3f(0, 2, 0), Vec3f(0, 0, 3)});
  // The scale argument multiplies on top of the file's unit; y_up does not apply to COLLADA.
  const sim::WorldMesh scaled =
      loadMeshFile(write("m.dae", colladaTriangle("1", "Z_UP")), 0.5, /*y_up=*/true);
  expectVertices(scaled, {Vec3f(50, 0, 0), Vec3f(0, 100, 0), Vec3f(0, 0, 150)});
}

// assimp 5.2 refuses numbers after white space ("<color> 0.3 ...", as in the AWS hospital
// meshes); the loader reads such files all the same.
TEST_F(WorldLoaderTest, ColladaWithSpaceBeforeNumbersLoads) {
  std::string text = colladaTriangle("0.01", "Z_UP");
  const std::string effect =
      "  <library_effects><effect id=\"e\"><profile_COMMON><technique sid=\"common\"><phong>"
      "<diffuse><color> 0.30000 0.30000 0.30000 1</color></diffuse>"
      "</phong></technique></profile_COMMON></effect></library_effects>\n";
  text.insert(text.find("  <library_geometries>"), effect);
  const sim::WorldMesh mesh = loadMeshFile(write("spaced.dae", text));
  expectVertices(mesh, {Vec3f(1, 0, 0), Vec3f(0, 2, 0), Vec3f(0, 0, 3)});
}

TEST_F(WorldLoaderTest, ObjIsTriangulatedScaledAndTurned) {
  const fs::path obj = write("quad.obj",
                             "# a unit square in the x-y plane\n"
                             "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                             "usemtl floor\nf 1 2 3 4\n");
  const sim::WorldMesh mesh = loadMeshFile(obj, 2.0);
  EXPECT_EQ(mesh.triangles.size(), 2u);
  EXPECT_EQ(mesh.vertices.size(), 4u);
  EXPECT_EQ(mesh.bounds().max, Vec3d(2, 2, 0));
  ASSERT_EQ(mesh.surface_names.size(), 1u);
  EXPECT_EQ(mesh.surface_names[0], "quad/floor");
  const sim::WorldMesh turned = loadMeshFile(obj, 1.0, /*y_up=*/true);  // y becomes z
  EXPECT_EQ(turned.bounds().min, Vec3d(0, 0, 0));
  EXPECT_EQ(turned.bounds().max, Vec3d(1, 0, 1));
}

TEST_F(WorldLoaderTest, PlyAndStlLoad) {
  const fs::path ply = write("t.ply",
                             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                             "property float y\nproperty float z\nelement face 1\n"
                             "property list uchar int vertex_indices\nend_header\n"
                             "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(loadMeshFile(ply).triangles.size(), 1u);
  const fs::path stl = write("t.stl",
                             "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                             "vertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n");
  EXPECT_EQ(loadMeshFile(stl).triangles.size(), 1u);
}

TEST_F(WorldLoaderTest, BrokenMissingAndEmptyFilesAreRefusedByName) {
  const fs::path broken = write("broken.stl", "this is not a mesh");
  std::string message = errorOf([&] { (void)loadMeshFile(broken); });
  EXPECT_NE(message.find(broken.string()), std::string::npos) << message;
  EXPECT_NE(message.find("cannot read"), std::string::npos) << message;

  const fs::path empty = write("empty.obj", "");
  message = errorOf([&] { (void)loadMeshFile(empty); });
  EXPECT_NE(message.find(empty.string()), std::string::npos) << message;

  const fs::path points = write("points.ply",
                                "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                                "property float y\nproperty float z\nend_header\n0 0 0\n1 1 1\n");
  message = errorOf([&] { (void)loadMeshFile(points); });
  EXPECT_NE(message.find(points.string()), std::string::npos) << message;

  message = errorOf([&] { (void)loadMeshFile(folder_ / "nowhere.obj"); });
  EXPECT_NE(message.find("nowhere.obj: mesh file not found"), std::string::npos) << message;
}

// ---- Gazebo ----------------------------------------------------------------------------

// A model folder "testmodel": a link at (1, 2, 3) with a visual of the y-up centimetre
// triangle scaled by (2, 3, 4), and a collision box.
class GazeboTest : public WorldLoaderTest {
 protected:
  void SetUp() override {
    WorldLoaderTest::SetUp();
    write("models/testmodel/meshes/tri.dae", colladaTriangle("0.01", "Y_UP"));
    write("models/testmodel/model.config",
          "<?xml version=\"1.0\"?>\n<model><name>testmodel</name>"
          "<sdf version=\"1.6\">model.sdf</sdf></model>\n");
    write("models/testmodel/model.sdf", R"(<?xml version="1.0" ?>
<sdf version="1.6">
  <model name="testmodel">
    <static>true</static>
    <link name="link">
      <pose>1 2 3 0 0 0</pose>
      <visual name="visual">
        <geometry>
          <mesh>
            <uri>model://testmodel/meshes/tri.dae</uri>
            <scale>2 3 4</scale>
          </mesh>
        </geometry>
      </visual>
      <collision name="collision">
        <pose>0.5 0 0 0 0 0</pose>
        <geometry><box><size>1 2 4</size></box></geometry>
      </collision>
    </link>
  </model>
</sdf>
)");
  }
};

TEST_F(GazeboTest, ModelAppliesUnitAxisScaleAndPoseOnce) {
  // As Gazebo does: the unit applies, the up axis does not. In metres (1, 0, 0), (0, 2, 0),
  // (0, 0, 3); scaled by (2, 3, 4); moved by (1, 2, 3).
  const sim::WorldMesh as_gazebo = loadGazeboModel(folder_ / "models/testmodel");
  expectVertices(as_gazebo, {Vec3f(3, 2, 3), Vec3f(1, 8, 3), Vec3f(1, 2, 15)});
  // With the up axis applied: z up (1, 0, 0), (0, 0, 2), (0, -3, 0); scaled; moved.
  GazeboOptions standard;
  standard.apply_collada_up_axis = true;
  const sim::WorldMesh mesh = loadGazeboModel(folder_ / "models/testmodel", standard);
  expectVertices(mesh, {Vec3f(3, 2, 3), Vec3f(1, 2, 11), Vec3f(1, -7, 3)});
  ASSERT_EQ(mesh.surface_names.size(), 1u);
  EXPECT_EQ(mesh.surface_names[0], "testmodel::link::visual/g");

  GazeboOptions collision;
  collision.geometry = GazeboGeometry::kCollision;
  const Aabb box = loadGazeboModel(folder_ / "models/testmodel", collision).bounds();
  EXPECT_TRUE(box.min.isApprox(Vec3d(1.0, 1.0, 1.0))) << box.min.transpose();
  EXPECT_TRUE(box.max.isApprox(Vec3d(2.0, 3.0, 5.0))) << box.max.transpose();
}

TEST_F(GazeboTest, RotatedPosesComposeLinkThenVisual) {
  write("models/turned/model.sdf", R"(<?xml version="1.0" ?>
<sdf version="1.6">
  <model name="turned">
    <pose>10 0 0 0 0 0</pose>
    <link name="link">
      <pose>0 0 1 0 0 1.5707963267948966</pose>
      <visual name="box">
        <pose>2 0 0 0 0 0</pose>
        <geometry><box><size>1 0.5 0.2</size></box></geometry>
      </visual>
    </link>
  </model>
</sdf>
)");
  // The box's centre: link yaw 90 degrees turns the visual's (2, 0, 0) to (0, 2, 0).
  const Aabb box = loadGazeboModel(folder_ / "models/turned").bounds();
  EXPECT_TRUE(box.min.isApprox(Vec3d(9.75, 1.5, 0.9), 1e-6)) << box.min.transpose();
  EXPECT_TRUE(box.max.isApprox(Vec3d(10.25, 2.5, 1.1), 1e-6)) << box.max.transpose();
}

TEST_F(GazeboTest, WorldIncludesModelsWithTheirPoses) {
  const fs::path world = write("worlds/test.world", R"(<?xml version="1.0" ?>
<sdf version="1.6">
  <world name="tiny">
    <include>
      <uri>model://testmodel</uri>
      <pose>10 0 0 0 0 0</pose>
    </include>
    <model name="wrapped">
      <include><uri>model://testmodel</uri></include>
      <pose frame="">0 20 0 0 0 0</pose>
    </model>
    <light name="sun" type="directional"><pose>0 0 10 0 0 0</pose></light>
  </world>
</sdf>
)");
  const sim::World loaded = loadGazeboWorld(world);
  EXPECT_EQ(loaded.name, "tiny");
  ASSERT_EQ(loaded.mesh.vertices.size(), 6u);
  EXPECT_EQ(loaded.mesh.vertices[0], Vec3f(13, 2, 3));
  EXPECT_EQ(loaded.mesh.vertices[3], Vec3f(3, 22, 3));
  EXPECT_EQ(loaded.mesh.surface_names[1], "wrapped::testmodel::link::visual/g");
  EXPECT_TRUE(loaded.robot_starts.empty());
  EXPECT_TRUE(loaded.explore_box.contains(Vec3d(13, 2, 3)));
}

TEST_F(GazeboTest, BadModelsAreRefusedWithFileAndLine) {
  write("models/lost/model.sdf", R"(<?xml version="1.0" ?>
<sdf version="1.6">
  <model name="lost">
    <link name="link">
      <visual name="v">
        <geometry><mesh><uri>model://lost/meshes/gone.dae</uri></mesh></geometry>
      </visual>
    </link>
  </model>
</sdf>
)");
  std::string message = errorOf([&] { (void)loadGazeboModel(folder_ / "models/lost"); });
  EXPECT_NE(message.find("model.sdf:6:"), std::string::npos) << message;
  EXPECT_NE(message.find("model://lost/meshes/gone.dae"), std::string::npos) << message;

  write("models/ball/model.sdf", R"(<?xml version="1.0" ?>
<sdf version="1.6">
  <model name="ball">
    <link name="link">
      <visual name="v"><geometry><sphere><radius>1</radius></sphere></geometry></visual>
      <visual name="w"><geometry><box><size>1 1 1</size></box></geometry></visual>
    </link>
  </model>
</sdf>
)");
  message = errorOf([&] { (void)loadGazeboModel(folder_ / "models/ball"); });
  EXPECT_NE(message.find("model.sdf:5: geometry <sphere> is not supported"), std::string::npos)
      << message;
  std::vector<std::string> skipped;
  GazeboOptions lenient;
  lenient.skipped = &skipped;
  EXPECT_EQ(loadGazeboModel(folder_ / "models/ball", lenient).triangles.size(), 12u);
  ASSERT_EQ(skipped.size(), 1u);
  EXPECT_NE(skipped[0].find("<sphere>"), std::string::npos);

  write("models/bad_xml/model.sdf",
        "<?xml version=\"1.0\" ?>\n<sdf>\n  <model name=\"x\">\n</sdf>\n");
  message = errorOf([&] { (void)loadGazeboModel(folder_ / "models/bad_xml"); });
  EXPECT_NE(message.find("malformed XML"), std::string::npos) << message;

  write("models/bad_pose/model.sdf", R"(<?xml version="1.0" ?>
<sdf version="1.6">
  <model name="bad_pose">
    <link name="link">
      <pose>1 2 three 0 0 0</pose>
    </link>
  </model>
</sdf>
)");
  message = errorOf([&] { (void)loadGazeboModel(folder_ / "models/bad_pose"); });
  EXPECT_NE(message.find("model.sdf:5: <pose> needs 6 numbers"), std::string::npos) << message;
}

// ---- world files -----------------------------------------------------------------------

TEST_F(WorldLoaderTest, GeneratorWorldFileWithRobotsAndObjects) {
  const fs::path file = write("carpark.yaml", R"(# the paper's car park
world: carpark
seed: 3
name: my_carpark
explore_box: {min: [0, 0, 0], max: [22, 15, 2.5]}
robots:
  - {name: r1, position: [2, 7.5], yaw_deg: 90}
  - {name: r2, position: [6, 7.5, 0], yaw_rad: 0.5}
objects: [{name: red_box, position: [5, 3, 0.5], size: [0.2, 0.3, 0.4]}]
)");
  const sim::World world = loadWorldFile(file);
  const sim::World generated = sim::generateWorld("carpark", 3);
  EXPECT_EQ(world.name, "my_carpark");
  EXPECT_EQ(world.mesh.vertices, generated.mesh.vertices);
  ASSERT_EQ(world.robot_starts.size(), 2u);
  EXPECT_EQ(world.robot_starts[0].name, "r1");
  EXPECT_EQ(world.robot_starts[0].position_world, Vec3d(2, 7.5, 0));
  EXPECT_DOUBLE_EQ(world.robot_starts[0].yaw_rad, M_PI / 2);
  EXPECT_DOUBLE_EQ(world.robot_starts[1].yaw_rad, 0.5);
  ASSERT_EQ(world.objects.size(), 1u);
  EXPECT_EQ(world.objects[0].size_m, Vec3d(0.2, 0.3, 0.4));
  EXPECT_EQ(world.explore_box.max, Vec3d(22, 15, 2.5));

  // Without robots, the generator's starts are kept.
  const sim::World defaults = loadWorldFile(write("plain.yaml", "world: maze\nseed: 1\n"));
  EXPECT_EQ(defaults.robot_starts.size(), sim::generateMaze(1).robot_starts.size());
}

TEST_F(WorldLoaderTest, RoutesFromTheFileAddToAndReplaceTheGenerators) {
  const fs::path file = write("routes.yaml", R"(world: carpark
routes:
  - {name: loop, waypoints: [[3, 7], [18, 7], [18, 8], [3, 8]]}
  - {name: dash, waypoints: [[3, 7.5], [18, 7.5]], closed: false}
)");
  const sim::World world = loadWorldFile(file);
  ASSERT_EQ(world.routes.size(), 2u);  // the generator's loop, replaced, and the new one
  EXPECT_EQ(world.routes[0].name, "loop");
  EXPECT_EQ(world.routes[0].waypoints_world.front(), Eigen::Vector2d(3, 7));
  EXPECT_TRUE(world.routes[0].closed);
  EXPECT_EQ(world.routes[1].name, "dash");
  EXPECT_FALSE(world.routes[1].closed);

  const fs::path short_route =
      write("short.yaml", "world: carpark\nroutes:\n  - {name: r, waypoints: [[1, 1]]}\n");
  const std::string message = errorOf([&] { (void)loadWorldFile(short_route); });
  EXPECT_NE(message.find("short.yaml:3"), std::string::npos) << message;
  EXPECT_NE(message.find("at least 2 waypoints"), std::string::npos) << message;
}

TEST_F(WorldLoaderTest, UnknownKeysAreRefusedWithLineAndColumn) {
  const fs::path file = write("typo.yaml", "world: carpark\nseed: 3\nrobot_raduis: 0.3\n");
  std::string message = errorOf([&] { (void)loadWorldFile(file); });
  EXPECT_NE(message.find("typo.yaml:3:1: unknown key 'robot_raduis'"), std::string::npos)
      << message;

  const fs::path nested = write("nested.yaml",
                                "world: carpark\nrobots:\n  - name: r1\n    position: [2, 7.5]\n"
                                "    heading: 3\n");
  message = errorOf([&] { (void)loadWorldFile(nested); });
  EXPECT_NE(message.find("nested.yaml:5:5: unknown key 'heading' in a robot"), std::string::npos)
      << message;

  const fs::path typed = write("typed.yaml", "world: maze\nseed: many\n");
  message = errorOf([&] { (void)loadWorldFile(typed); });
  EXPECT_NE(message.find("typed.yaml:2:7: seed"), std::string::npos) << message;

  const fs::path malformed = write("malformed.yaml", "world: maze\nrobots: [{name: r1\n");
  message = errorOf([&] { (void)loadWorldFile(malformed); });
  EXPECT_NE(message.find("malformed.yaml:"), std::string::npos) << message;
  EXPECT_NE(message.find("malformed YAML"), std::string::npos) << message;

  const fs::path generator = write("generator.yaml", "world: parking\n");
  message = errorOf([&] { (void)loadWorldFile(generator); });
  EXPECT_NE(message.find("generator.yaml:1:8: world: unknown world generator 'parking'"),
            std::string::npos)
      << message;
}

TEST_F(WorldLoaderTest, MissingMeshIsNamed) {
  const fs::path file =
      write("sub/hall.yaml", "mesh: meshes/hall.obj\nrobots: [{name: r1, position: [0, 0]}]\n");
  const std::string message = errorOf([&] { (void)loadWorldFile(file); });
  EXPECT_NE(message.find((folder_ / "sub/meshes/hall.obj").string()), std::string::npos) << message;
  EXPECT_NE(message.find("hall.yaml:1:7"), std::string::npos) << message;
}

TEST_F(WorldLoaderTest, MeshWorldResolvesRelativePathsAndChecksRobots) {
  // A closed 4 m x 4 m block (outward faces) from 0.05 m to 2 m over a large floor quad.
  write("meshes/block.obj",
        "v -10 -10 0\nv 10 -10 0\nv 10 10 0\nv -10 10 0\n"
        "v 0 0 0.05\nv 4 0 0.05\nv 4 4 0.05\nv 0 4 0.05\nv 0 0 2\nv 4 0 2\nv 4 4 2\nv 0 4 2\n"
        "f 1 2 3 4\n"
        "f 5 8 7 6\nf 9 10 11 12\nf 5 6 10 9\nf 6 7 11 10\nf 7 8 12 11\nf 8 5 9 12\n");
  const fs::path good =
      write("good.yaml", "mesh: meshes/block.obj\nrobots: [{name: r1, position: [-2, -2]}]\n");
  const sim::World world = loadWorldFile(good);
  EXPECT_EQ(world.name, "block");
  EXPECT_EQ(world.mesh.triangles.size(), 14u);
  EXPECT_EQ(world.explore_box.max, Vec3d(10, 10, 2));

  const fs::path inside = write("inside.yaml",
                                "mesh: meshes/block.obj\n"
                                "robots:\n  - {name: r1, position: [-2, -2]}\n"
                                "  - {name: buried, position: [2, 2]}\n");
  std::string message = errorOf([&] { (void)loadWorldFile(inside); });
  EXPECT_NE(message.find("inside.yaml:4:5: robot 'buried'"), std::string::npos) << message;
  EXPECT_NE(message.find("inside the closed solid"), std::string::npos) << message;

  const fs::path touching = write("touching.yaml",
                                  "mesh: meshes/block.obj\nrobot_radius: 0.3\n"
                                  "robots: [{name: edge, position: [-0.2, 2]}]\n");
  message = errorOf([&] { (void)loadWorldFile(touching); });
  EXPECT_NE(message.find("robot 'edge'"), std::string::npos) << message;
  EXPECT_NE(message.find("footprint"), std::string::npos) << message;

  const fs::path no_robots = write("no_robots.yaml", "mesh: meshes/block.obj\n");
  message = errorOf([&] { (void)loadWorldFile(no_robots); });
  EXPECT_NE(message.find("'robots' is required"), std::string::npos) << message;
}

TEST_F(WorldLoaderTest, RobotInsideAPillarIsNamed) {
  // The car park's south pillar at x = 3.5 covers y in [4.9, 5.3].
  const fs::path file = write("pillar.yaml",
                              "world: carpark\nrobots:\n"
                              "  - {name: r1, position: [2, 7.5]}\n"
                              "  - {name: r2, position: [3.5, 5.1]}\n");
  const std::string message = errorOf([&] { (void)loadWorldFile(file); });
  EXPECT_NE(message.find("pillar.yaml:4:5: robot 'r2' at (3.5, 5.1)"), std::string::npos)
      << message;
  EXPECT_NE(message.find("pillar_s01"), std::string::npos) << message;
}

TEST_F(WorldLoaderTest, OptionsOfAnotherSourceAreRefused) {
  const fs::path file = write("mixed.yaml", "world: maze\nscale: 2\n");
  const std::string message = errorOf([&] { (void)loadWorldFile(file); });
  EXPECT_NE(message.find("mixed.yaml:2:8: 'scale' applies to mesh only"), std::string::npos)
      << message;
  const fs::path two = write("two.yaml", "world: maze\nmesh: a.obj\n");
  EXPECT_NE(errorOf([&] { (void)loadWorldFile(two); }).find("only one of"), std::string::npos);
}

TEST_F(GazeboTest, WorldFileLoadsAGazeboModel) {
  const fs::path file = write("office.yaml",
                              "gazebo_model: models/testmodel\ngazebo_geometry: collision\n"
                              "robots: [{name: r1, position: [-3, 0]}]\n");
  const sim::World world = loadWorldFile(file);
  EXPECT_EQ(world.name, "testmodel");
  EXPECT_EQ(world.mesh.triangles.size(), 12u);
}

}  // namespace
}  // namespace hobos::io
