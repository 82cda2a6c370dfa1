// Image files for the vision layer (io/image_file.h, io/object_database_file.h): colour images
// read as grey, an object database loaded from view images, and the files refused with their
// names: missing, a folder, not an image, empty, cut short, and images without SIFT keys.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/io/image_file.h"
#include "hobos/io/object_database_file.h"
#include "hobos/sim/procedural_texture.h"
#include "support/temp_folder.h"

namespace hobos::io {
namespace {

namespace fs = std::filesystem;

// 256 x 256 pixels of the simulator's procedural texture (many SIFT keys), or of one colour.
sim::ColorImage texturedImage(std::uint64_t seed) {
  const sim::ProceduralTexture texture(seed);
  sim::ColorImage image(256, 256);
  const float scale = 2.5f / 256.0f;
  for (int v = 0; v < image.height_px; ++v)
    for (int u = 0; u < image.width_px; ++u) {
      const Vec3f albedo = texture.albedo(Vec3f(u * scale, v * scale, 0.0f), 3, scale);
      for (int c = 0; c < 3; ++c)
        image.at(u, v)[c] = std::uint8_t(std::clamp(albedo(c) * 255.0f, 0.0f, 255.0f));
    }
  return image;
}

sim::ColorImage plainImage(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  sim::ColorImage image(64, 48);
  for (int v = 0; v < image.height_px; ++v)
    for (int u = 0; u < image.width_px; ++u) {
      image.at(u, v)[0] = r;
      image.at(u, v)[1] = g;
      image.at(u, v)[2] = b;
    }
  return image;
}

std::vector<char> bytesOf(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const fs::path& file, const std::vector<char>& bytes) {
  std::ofstream out(file, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

// The message of the InputError that loading `file` as a view of "mug" throws ("" if none).
std::string refusal(const fs::path& file) {
  try {
    const std::vector<ObjectViewFile> files{{"mug", file}};
    (void)loadObjectDatabase(files);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(ObjectDatabaseFile, ReadsColourImagesAsGrey) {
  const test::TempFolder dir("hobos_image_file");
  writeColorPng(dir.path() / "red.png", plainImage(255, 0, 0));
  const vision::GreyImage grey = readGreyImageFile(dir.path() / "red.png");
  EXPECT_EQ(grey.width_px, 64);
  EXPECT_EQ(grey.height_px, 48);
  // OpenCV's grey: 0.299 R + 0.587 G + 0.114 B, rounded.
  EXPECT_TRUE(
      std::all_of(grey.pixels.begin(), grey.pixels.end(), [](std::uint8_t p) { return p == 76; }));
}

TEST(ObjectDatabaseFile, LoadsViewsThatRecognizeThemselves) {
  const test::TempFolder dir("hobos_object_database");
  writeColorPng(dir.path() / "mug_front.png", texturedImage(11));
  writeColorPng(dir.path() / "box_front.png", texturedImage(12));
  const std::vector<ObjectViewFile> files{{"mug", dir.path() / "mug_front.png"},
                                          {"box", dir.path() / "box_front.png"}};
  const vision::ObjectDatabase database = loadObjectDatabase(files);
  ASSERT_EQ(database.views().size(), 2u);
  EXPECT_EQ(database.objects(), (std::vector<std::string>{"mug", "box"}));
  EXPECT_EQ(database.views()[0].view, (dir.path() / "mug_front.png").string());
  EXPECT_GT(database.views()[0].features.size(), 50u);
  // The mug's own image shows the mug and not the box.
  const auto seen = vision::recognizeObjects(
      database, vision::extractSiftFeatures(readGreyImageFile(dir.path() / "mug_front.png")));
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].object, "mug");
  EXPECT_TRUE(seen[0].present);
  EXPECT_EQ(seen[1].object, "box");
  EXPECT_FALSE(seen[1].present);
}

TEST(ObjectDatabaseFile, UnreadableFilesAreRefusedByName) {
  const test::TempFolder dir("hobos_object_database_bad");
  EXPECT_TRUE(contains(refusal(dir.path() / "missing.png"), "missing.png: not found"));
  fs::create_directories(dir.path() / "folder.png");
  EXPECT_TRUE(contains(refusal(dir.path() / "folder.png"), "folder.png: not found or not a"));
  writeBytes(dir.path() / "text.png", {'n', 'o', 't', ' ', 'a', 'n', ' ', 'i', 'm', 'a', 'g', 'e'});
  EXPECT_TRUE(contains(refusal(dir.path() / "text.png"), "text.png"));
  writeBytes(dir.path() / "empty.png", {});
  EXPECT_TRUE(contains(refusal(dir.path() / "empty.png"), "empty.png"));
  // A real PNG cut to half its bytes.
  writeColorPng(dir.path() / "whole.png", texturedImage(13));
  std::vector<char> half = bytesOf(dir.path() / "whole.png");
  half.resize(half.size() / 2);
  writeBytes(dir.path() / "cut.png", half);
  EXPECT_TRUE(contains(refusal(dir.path() / "cut.png"), "cut.png"));
  EXPECT_THROW((void)loadObjectDatabase({}), InputError);
  // The reader alone, as the vision tests and benchmarks use it.
  for (const char* name : {"missing.png", "folder.png", "text.png", "empty.png", "cut.png"})
    EXPECT_THROW((void)readGreyImageFile(dir.path() / name), InputError) << name;
}

TEST(ObjectDatabaseFile, ImagesWithoutFeaturesAreRefusedByName) {
  const test::TempFolder dir("hobos_object_database_blank");
  writeColorPng(dir.path() / "blank.png", plainImage(90, 90, 90));
  const std::string blank = refusal(dir.path() / "blank.png");
  EXPECT_TRUE(contains(blank, "blank.png")) << blank;
  EXPECT_TRUE(contains(blank, "no SIFT keys")) << blank;
  EXPECT_TRUE(contains(blank, "mug")) << blank;
  // One blank view among good ones refuses the whole database.
  writeColorPng(dir.path() / "good.png", texturedImage(14));
  const std::vector<ObjectViewFile> files{{"mug", dir.path() / "good.png"},
                                          {"mug", dir.path() / "blank.png"}};
  EXPECT_THROW((void)loadObjectDatabase(files), InputError);
}

}  // namespace
}  // namespace hobos::io
