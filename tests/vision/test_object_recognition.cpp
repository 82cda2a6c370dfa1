// Object recognition (HOBOS paper, "Object Recognition": present when more than 10% of the
// keys of any view match): the box in OpenCV's box_in_scene against unrelated photographs, and
// a textured object rendered by the simulator's colour camera.

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "hobos/core/error.h"
#include "hobos/io/image_file.h"
#include "hobos/io/object_database_file.h"
#include "hobos/sim/analytic_scene.h"
#include "hobos/sim/color_camera.h"
#include "hobos/sim/mesh_shapes.h"
#include "hobos/sim/procedural_texture.h"
#include "hobos/sim/ray_caster.h"
#include "hobos/vision/object_recognition.h"
#include "vision_test_data.h"

namespace hobos::vision {
namespace {

using testing::featureImage;

// The image scaled by `scale` (area averaging): the object seen from farther away.
GreyImage scaled(const GreyImage& image, double scale) {
  const cv::Mat in(image.height_px, image.width_px, CV_8UC1,
                   const_cast<std::uint8_t*>(image.pixels.data()));
  cv::Mat out;
  cv::resize(in, out, cv::Size(), scale, scale, cv::INTER_AREA);
  GreyImage result(out.cols, out.rows);
  for (int v = 0; v < out.rows; ++v)
    for (int u = 0; u < out.cols; ++u) result.at(u, v) = out.at<std::uint8_t>(v, u);
  return result;
}

// The database holds the box at three distances (full size, 0.7 and 0.5 of it), as the paper
// images each object "from multiple viewpoints". Measured with the paper's 0.6 ratio: the
// full-size view alone matches 9.9% of its keys in box_in_scene (the box is smaller there), just
// under the 10% rule; the 0.7 view matches 19.6%. No unrelated image reaches 7% with any view.
TEST(ObjectRecognitionTest, FindsTheBoxInItsSceneAndNotInUnrelatedImages) {
  HOBOS_SKIP_WITHOUT(featureImage("box.png"), featureImage("box_in_scene.png"),
                     featureImage("graf1.png"), featureImage("graf3.png"),
                     featureImage("aero1.jpg"), featureImage("aero3.jpg"),
                     featureImage("leuvenA.jpg"), featureImage("leuvenB.jpg"));
  const GreyImage box = io::readGreyImageFile(featureImage("box.png"));
  ObjectDatabase database;
  for (const double scale : {1.0, 0.7, 0.5})
    database.addView("box", "box.png at " + std::to_string(scale),
                     extractSiftFeatures(scaled(box, scale)));
  const auto in_scene = recognizeObjects(
      database, extractSiftFeatures(io::readGreyImageFile(featureImage("box_in_scene.png"))));
  ASSERT_EQ(in_scene.size(), 1u);
  EXPECT_EQ(in_scene[0].object, "box");
  EXPECT_TRUE(in_scene[0].present);
  EXPECT_GT(in_scene[0].best_matched_fraction, 0.15);
  for (const char* unrelated :
       {"graf1.png", "graf3.png", "aero1.jpg", "aero3.jpg", "leuvenA.jpg", "leuvenB.jpg"}) {
    const auto result = recognizeObjects(
        database, extractSiftFeatures(io::readGreyImageFile(featureImage(unrelated))));
    EXPECT_FALSE(result[0].present) << unrelated;
    EXPECT_LT(result[0].best_matched_fraction, 0.07) << unrelated;
  }
}

// Unreadable view files: tests/io/test_image_files.cpp.
TEST(ObjectRecognitionTest, KeylessViewsAndScenesAreRefused) {
  ObjectDatabase database;
  try {
    database.addView("mug", "blank.png", extractSiftFeatures(GreyImage(200, 200, 90)));
    FAIL() << "a view without keys was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("blank.png"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mug"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)recognizeObjects(database, ImageFeatures{}), InputError);  // empty
}

TEST(ObjectRecognitionTest, LoadsADatabaseFromFiles) {
  HOBOS_SKIP_WITHOUT(featureImage("box.png"));
  const std::vector<io::ObjectViewFile> files{{"box", featureImage("box.png")}};
  const ObjectDatabase database = io::loadObjectDatabase(files);
  ASSERT_EQ(database.views().size(), 1u);
  EXPECT_GT(database.views()[0].features.size(), 300u);
  // The object's own image matches all its keys; a blank scene matches none.
  EXPECT_TRUE(recognizeObjects(database, database.views()[0].features)[0].present);
  EXPECT_FALSE(recognizeObjects(database, ImageFeatures{})[0].present);
}

// ---------------------------------------------------------------------------------------
// A simulated object: a 1 m x 0.75 m poster with its own texture, hung on a wall of a
// procedurally textured room. The database view is the poster alone, photographed straight on
// from 1.2 m; the scene views are taken from inside the room. Measured: the view's 115 keys
// match 28.7% in the room view that shows the poster, 0.9% in the one that does not.

sim::ColorImage posterImage() {
  const sim::ProceduralTexture texture(77);
  sim::ColorImage image(320, 240);
  for (int v = 0; v < image.height_px; ++v)
    for (int u = 0; u < image.width_px; ++u) {
      const Vec3f albedo = texture.albedo(Vec3f(u / 320.0f, v / 320.0f, 0.0f), 3, 1.0f / 320.0f);
      for (int c = 0; c < 3; ++c)
        image.at(u, v)[c] = std::uint8_t(std::clamp(albedo(c) * 255.0f, 0.0f, 255.0f));
    }
  return image;
}

// The poster on the wall x = 6 m, facing into the room (its columns along -y, rows down).
sim::TexturedQuad posterOnWall() {
  sim::TexturedQuad quad;
  quad.corner_world = Vec3d(5.99, 3.0, 1.8);
  quad.u_axis_world = Vec3d(0.0, -1.0, 0.0);
  quad.v_axis_world = Vec3d(0.0, 0.0, -0.75);
  quad.image = posterImage();
  return quad;
}

GreyImage render(const sim::WorldMesh& world, const sim::SurfaceImages& images,
                 const Transform& T_world_camera) {
  const sim::ColorCamera camera(sim::ColorCameraConfig{});
  const sim::ColorImage rgb = camera.render(sim::RayCaster(world), images, T_world_camera);
  return greyFromRgb(rgb.width_px, rgb.height_px, rgb.rgb);
}

TEST(ObjectRecognitionTest, RecognizesASimulatedObjectInTheRoomAndNotElsewhere) {
  const Vec3d poster_centre(5.99, 2.5, 1.425);
  // The database view: the poster alone in an empty world.
  sim::WorldMesh alone;
  sim::SurfaceImages alone_images;
  alone_images.place(posterOnWall(), "poster", &alone);
  ObjectDatabase database;
  database.addView(
      "poster", "straight on at 1.2 m",
      extractSiftFeatures(render(
          alone, alone_images, sim::lookAt(poster_centre - Vec3d(1.2, 0.0, 0.0), poster_centre))));
  ASSERT_GT(database.views()[0].features.size(), 100u);

  // The room with the poster.
  sim::WorldMesh room = sim::boxMesh(Vec3d(0, 0, 0), Vec3d(6, 5, 3), "room", /*inward=*/true);
  sim::SurfaceImages room_images;
  room_images.place(posterOnWall(), "poster", &room);
  const Vec3d eye(3.6, 1.6, 1.3);  // 2.6 m from the poster, 19 degrees off its axis
  const auto seen = recognizeObjects(
      database, extractSiftFeatures(render(room, room_images, sim::lookAt(eye, poster_centre))));
  const auto elsewhere = recognizeObjects(
      database,
      extractSiftFeatures(render(room, room_images, sim::lookAt(eye, Vec3d(0.0, 2.0, 1.2)))));
  EXPECT_TRUE(seen[0].present) << seen[0].best_matched_fraction;
  EXPECT_FALSE(elsewhere[0].present) << elsewhere[0].best_matched_fraction;
  EXPECT_LT(elsewhere[0].best_matched_fraction, 0.03);
}

}  // namespace
}  // namespace hobos::vision
