// The simulator's sensors against ground truth: analytic depth, the configured noise model,
// dropouts and range limits, determinism, texture richness, proximity and laser ranges.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <thread>
#include <vector>

#include "hobos/sim/analytic_scene.h"
#include "hobos/sim/color_camera.h"
#include "hobos/sim/depth_camera.h"
#include "hobos/sim/mesh_shapes.h"
#include "hobos/sim/procedural_texture.h"
#include "hobos/sim/proximity_sensors.h"
#include "hobos/sim/ray_caster.h"

namespace hobos::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Moments {
  double mean = 0.0, stddev = 0.0;
  std::size_t count = 0;
};

Moments moments(const std::vector<double>& values) {
  Moments m;
  m.count = values.size();
  if (values.empty()) return m;
  m.mean = std::accumulate(values.begin(), values.end(), 0.0) / double(values.size());
  double sum_sq = 0.0;
  for (const double v : values) sum_sq += (v - m.mean) * (v - m.mean);
  m.stddev = std::sqrt(sum_sq / double(values.size() - 1));
  return m;
}

// A camera at the origin looking along world +x (camera x = world -y, y = world -z).
Transform cameraAlongX() { return lookAt(Vec3d::Zero(), Vec3d::UnitX()); }

// A 40 m x 40 m wall through (distance, 0, 0), its normal at `angle_rad` from the x axis
// about the vertical.
WorldMesh wallMesh(double distance_m, double angle_rad = 0.0) {
  const Vec3d tangent(-std::sin(angle_rad), std::cos(angle_rad), 0.0);
  const Vec3d corner = Vec3d(distance_m, 0.0, 0.0) - 20.0 * tangent - 20.0 * Vec3d::UnitZ();
  return quadMesh(corner, 40.0 * tangent, 40.0 * Vec3d::UnitZ(), "wall");
}

DepthCameraConfig exactDepthConfig() {
  DepthCameraConfig config;
  config.disparity_sigma_px = 0.0;
  return config;
}

std::vector<double> validDepths(const DepthImage& image) {
  std::vector<double> depths;
  for (const float d : image.depth_m)
    if (d > 0.0f) depths.push_back(d);
  return depths;
}

double validFraction(const DepthImage& image) {
  return double(validDepths(image).size()) / double(image.depth_m.size());
}

// The analytic and the meshed version of a room with a box in it.
struct RoomWithBox {
  AnalyticScene analytic;
  WorldMesh mesh;
  RoomWithBox() {
    const Vec3d room_min(0.0, 0.0, 0.0), room_max(6.0, 5.0, 3.0);
    const Vec3d box_min(3.2, 1.6, 0.0), box_max(4.3, 2.7, 1.2);
    analytic.add(Room{room_min, room_max});
    analytic.add(Box{box_min, box_max});
    mesh = boxMesh(room_min, room_max, "room", /*inward=*/true);
    mesh.append(boxMesh(box_min, box_max, "box"));
  }
};

// ---------------------------------------------------------------------------------------
// Mesh shapes

TEST(MeshShapes, BoxTrianglesFaceOutwardOrInward) {
  const Vec3d lo(1.0, 2.0, 3.0), hi(2.0, 4.0, 3.5);
  const Vec3d center = 0.5 * (lo + hi);
  for (const bool inward : {false, true}) {
    const WorldMesh mesh = boxMesh(lo, hi, "b", inward);
    ASSERT_EQ(mesh.triangles.size(), 12u);
    ASSERT_EQ(mesh.surface_ids.size(), 12u);
    ASSERT_EQ(mesh.surface_names, std::vector<std::string>{"b"});
    for (const auto& t : mesh.triangles) {
      const Vec3d a = mesh.vertices[t[0]].cast<double>(), b = mesh.vertices[t[1]].cast<double>(),
                  c = mesh.vertices[t[2]].cast<double>();
      const Vec3d normal = (b - a).cross(c - a);
      const double outward = normal.dot((a + b + c) / 3.0 - center);
      EXPECT_GT(inward ? -outward : outward, 0.0);
    }
    EXPECT_TRUE(mesh.bounds().min.isApprox(lo));
    EXPECT_TRUE(mesh.bounds().max.isApprox(hi));
  }
}

TEST(MeshShapes, CylinderIsClosedAndOutward) {
  const Vec3d base(1.0, -1.0, 0.0);
  const WorldMesh mesh = cylinderMesh(base, 0.3, 2.0, "pillar", 24);
  EXPECT_EQ(mesh.triangles.size(), 4u * 24u);
  // Closed: every edge is shared by exactly two triangles, in opposite directions.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
  for (const auto& [edge, count] : edges) {
    EXPECT_EQ(count, 1);
    EXPECT_EQ(edges.count({edge.second, edge.first}), 1u);
  }
  const Vec3d center = base + Vec3d(0.0, 0.0, 1.0);
  for (const auto& t : mesh.triangles) {
    const Vec3d a = mesh.vertices[t[0]].cast<double>(), b = mesh.vertices[t[1]].cast<double>(),
                c = mesh.vertices[t[2]].cast<double>();
    EXPECT_GT((b - a).cross(c - a).dot((a + b + c) / 3.0 - center), 0.0);
  }
  // A ray from outside stops at the inscribed polygon: between its apothem and the radius.
  const RayCaster caster(mesh);
  const auto hit = caster.castRay(Vec3d(3.0, -1.0, 1.0), -Vec3d::UnitX());
  ASSERT_TRUE(hit.has_value());
  EXPECT_GE(hit->distance_m, 2.0 - 0.3 - 1e-6);
  EXPECT_LE(hit->distance_m, 2.0 - 0.3 * std::cos(M_PI / 24) + 1e-6);
}

TEST(MeshShapes, TransformedMovesVertices) {
  Transform T = Transform::Identity();
  T.linear() = Eigen::AngleAxisd(0.5 * M_PI, Vec3d::UnitZ()).toRotationMatrix();
  T.translation() = Vec3d(10.0, 0.0, 0.0);
  const WorldMesh mesh = transformed(boxMesh(Vec3d(0, 0, 0), Vec3d(2, 1, 1), "car"), T);
  EXPECT_TRUE(mesh.bounds().min.isApprox(Vec3d(9.0, 0.0, 0.0), 1e-6));
  EXPECT_TRUE(mesh.bounds().max.isApprox(Vec3d(10.0, 2.0, 1.0), 1e-6));
}

// ---------------------------------------------------------------------------------------
// Ray caster batches

TEST(RayCasterBatch, MatchesSingleRays) {
  const RoomWithBox scene;
  const RayCaster caster(scene.mesh);
  std::vector<BatchRay> rays;
  for (int i = 0; i < 37; ++i) {  // not a multiple of the packet size
    BatchRay ray;
    ray.origin_world = Vec3f(1.0f, 2.0f + 0.05f * i, 1.0f);
    ray.direction_world = Vec3f(1.0f, std::sin(0.3f * i), 0.2f * std::cos(0.7f * i)).normalized();
    ray.max_m = i == 5 ? 0.5f : 100.0f;  // one ray stops before any surface
    rays.push_back(ray);
  }
  std::vector<BatchHit> hits(rays.size());
  caster.castRays(rays, hits);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const auto single = caster.castRay(rays[i].origin_world.cast<double>(),
                                       rays[i].direction_world.cast<double>(), rays[i].max_m);
    ASSERT_EQ(hits[i].hit(), single.has_value()) << i;
    if (!single) continue;
    EXPECT_FLOAT_EQ(hits[i].distance_m, float(single->distance_m));
    EXPECT_EQ(hits[i].triangle, single->triangle);
    EXPECT_EQ(hits[i].surface_id, caster.surfaceOf(single->triangle));
    EXPECT_LT((hits[i].normal_world.cast<double>() - single->normal_world).norm(), 1e-6);
  }
  EXPECT_FALSE(hits[5].hit());
}

// ---------------------------------------------------------------------------------------
// Depth camera

TEST(DepthCamera, DefaultsMatchThePaperRig) {
  const DepthCameraConfig config;
  std::string error;
  EXPECT_TRUE(config.isValid(&error)) << error;
  const PinholeIntrinsics K = config.intrinsics();
  EXPECT_EQ(K.width_px, 640);
  EXPECT_EQ(K.height_px, 512);
  EXPECT_NEAR(K.fx_px, 457.0, 0.5);
  EXPECT_NEAR(config.depthSigmaM(2.0), 0.0084, 0.0002);  // 0.25 px * 4 / (457 * 0.26)
}

TEST(DepthCamera, InvalidConfigsAreNamed) {
  std::string error;
  DepthCameraConfig config;
  config.max_range_m = 0.2;
  EXPECT_FALSE(config.isValid(&error));
  EXPECT_NE(error.find("max_range_m"), std::string::npos) << error;
  config = DepthCameraConfig{};
  config.disparity_sigma_px = -1.0;
  EXPECT_FALSE(config.isValid(&error));
  EXPECT_NE(error.find("disparity_sigma_px"), std::string::npos) << error;
  config = DepthCameraConfig{};
  config.dropout_probability = 1.5;
  EXPECT_FALSE(config.isValid(&error));
  EXPECT_NE(error.find("dropout_probability"), std::string::npos) << error;
}

TEST(DepthCamera, ExactDepthMatchesTheAnalyticScene) {
  const RoomWithBox scene;
  const RayCaster caster(scene.mesh);
  DepthCameraConfig config = exactDepthConfig();
  config.min_range_m = 0.0;
  config.max_range_m = 20.0;
  config.max_incidence_rad = 0.5 * M_PI;
  const DepthCamera camera(config);
  for (const Transform& T_world_camera : {lookAt(Vec3d(0.8, 4.2, 2.0), Vec3d(4.0, 2.0, 0.6)),
                                          lookAt(Vec3d(5.5, 0.4, 0.5), Vec3d(3.5, 2.2, 0.9)),
                                          lookAt(Vec3d(1.0, 1.0, 2.7), Vec3d(5.0, 4.0, 0.0))}) {
    const DepthImage mesh_depth = camera.render(caster, T_world_camera, 0);
    const DepthImage truth = scene.analytic.renderDepth(camera.intrinsics(), T_world_camera);
    ASSERT_EQ(mesh_depth.depth_m.size(), truth.depth_m.size());
    // Pixels next to a depth discontinuity may see either side of the silhouette.
    auto near_silhouette = [&](int u, int v) {
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          const int uu = std::clamp(u + du, 0, truth.width_px - 1);
          const int vv = std::clamp(v + dv, 0, truth.height_px - 1);
          if (std::abs(truth.at(uu, vv) - truth.at(u, v)) > 0.02f) return true;
        }
      return false;
    };
    int mismatches = 0, silhouette_mismatches = 0;
    double max_error = 0.0;
    for (int v = 0; v < truth.height_px; ++v)
      for (int u = 0; u < truth.width_px; ++u) {
        ASSERT_GT(truth.at(u, v), 0.0f);  // a closed room: every ray hits
        const double error = std::abs(double(mesh_depth.at(u, v)) - truth.at(u, v));
        if (error <= 1e-4) {
          max_error = std::max(max_error, error);
          continue;
        }
        if (near_silhouette(u, v))
          ++silhouette_mismatches;
        else
          ++mismatches;
      }
    EXPECT_EQ(mismatches, 0);
    EXPECT_LT(silhouette_mismatches, 20);
    EXPECT_LT(max_error, 1e-4);
  }
}

TEST(DepthCamera, NoiseGrowsWithTheSquareOfDepthAndIsUnbiased) {
  DepthCameraConfig config;
  config.width_px = 96;
  config.height_px = 80;
  config.seed = 7;
  const DepthCamera camera(config);
  for (const double wall_m : {1.5, 4.0}) {
    const RayCaster caster(wallMesh(wall_m));
    std::vector<double> depths;
    for (std::uint64_t frame = 0; frame < 20; ++frame) {
      const auto frame_depths = validDepths(camera.render(caster, cameraAlongX(), frame));
      depths.insert(depths.end(), frame_depths.begin(), frame_depths.end());
    }
    ASSERT_GT(depths.size(), 150000u);  // 20 x 96 x 80, a handful clipped by the range
    const Moments m = moments(depths);
    const double sigma = config.depthSigmaM(wall_m);
    EXPECT_NEAR(m.stddev / sigma, 1.0, 0.05) << "wall at " << wall_m;
    EXPECT_NEAR(m.mean, wall_m, 4.0 * sigma / std::sqrt(double(m.count))) << wall_m;
  }
}

TEST(DepthCamera, NoDepthAtGrazingIncidence) {
  DepthCameraConfig config = exactDepthConfig();  // max_incidence_rad: 75 deg
  config.width_px = config.height_px = 32;
  config.horizontal_fov_rad = 6.0 * kDeg;  // incidence within +-3 deg of the wall's angle
  const DepthCamera camera(config);
  const auto fraction_at = [&](double angle_deg) {
    return validFraction(
        camera.render(RayCaster(wallMesh(2.0, angle_deg * kDeg)), cameraAlongX(), 0));
  };
  EXPECT_EQ(fraction_at(80.0), 0.0);
  EXPECT_EQ(fraction_at(30.0), 1.0);
  EXPECT_EQ(fraction_at(70.0), 1.0);
  config.max_incidence_rad = 85.0 * kDeg;
  const DepthCamera tolerant(config);
  EXPECT_EQ(
      validFraction(tolerant.render(RayCaster(wallMesh(2.0, 80.0 * kDeg)), cameraAlongX(), 0)),
      1.0);
}

TEST(DepthCamera, RangeLimits) {
  DepthCameraConfig config = exactDepthConfig();  // 0.5 - 5 m
  config.width_px = 64;
  config.height_px = 48;
  const DepthCamera camera(config);
  const auto render_wall = [&](double wall_m) {
    return camera.render(RayCaster(wallMesh(wall_m)), cameraAlongX(), 0);
  };
  EXPECT_EQ(validFraction(render_wall(0.45)), 0.0);
  EXPECT_EQ(validFraction(render_wall(5.2)), 0.0);
  for (const double wall_m : {0.55, 4.9}) {
    const DepthImage image = render_wall(wall_m);
    EXPECT_EQ(validFraction(image), 1.0);
    for (const float d : image.depth_m) EXPECT_NEAR(d, wall_m, 1e-5);  // depth, not distance
  }
  // A wall beyond the range behind a near one in part of the view: only the near one shows.
  WorldMesh mesh = wallMesh(8.0);
  mesh.append(quadMesh(Vec3d(2.0, 0.0, -5.0), Vec3d(0.0, 5.0, 0.0), Vec3d(0.0, 0.0, 10.0), "half"));
  const DepthImage image = camera.render(RayCaster(mesh), cameraAlongX(), 0);
  for (int v = 0; v < image.height_px; ++v)
    for (int u = 0; u < image.width_px; ++u) {
      // Camera x is world -y: the left half of the image sees the near wall at +y.
      if (u < image.width_px / 2) {
        EXPECT_NEAR(image.at(u, v), 2.0, 1e-5);
      } else {
        EXPECT_EQ(image.at(u, v), 0.0f);
      }
    }
}

TEST(DepthCamera, RandomDropoutsAtTheConfiguredRate) {
  DepthCameraConfig config;
  config.width_px = 200;
  config.height_px = 150;
  config.dropout_probability = 0.2;
  const DepthCamera camera(config);
  const DepthImage image = camera.render(RayCaster(wallMesh(2.0)), cameraAlongX(), 3);
  // 30000 pixels: the standard error of the fraction is 0.0023.
  EXPECT_NEAR(1.0 - validFraction(image), 0.2, 0.01);
}

TEST(DepthCamera, DeterministicAndSeeded) {
  const RoomWithBox scene;
  const RayCaster caster(scene.mesh);
  DepthCameraConfig config;
  config.dropout_probability = 0.05;
  const DepthCamera camera(config);
  const Transform T = lookAt(Vec3d(0.8, 4.2, 1.0), Vec3d(4.0, 2.0, 0.6));
  const DepthImage a = camera.render(caster, T, 42);
  const DepthImage b = camera.render(caster, T, 42);
  const DepthImage c = camera.render(caster, T, 43);
  ASSERT_EQ(a.depth_m.size(), b.depth_m.size());
  EXPECT_EQ(std::memcmp(a.depth_m.data(), b.depth_m.data(), a.depth_m.size() * sizeof(float)), 0);
  // Another frame seed changes (almost) every valid pixel's noise.
  int changed = 0, valid = 0;
  for (std::size_t i = 0; i < a.depth_m.size(); ++i) {
    if (a.depth_m[i] <= 0.0f || c.depth_m[i] <= 0.0f) continue;
    ++valid;
    changed += a.depth_m[i] != c.depth_m[i];
  }
  EXPECT_GT(valid, 200000);
  EXPECT_GT(changed, 0.95 * valid);
  // So does another camera seed; a fresh camera with the same config repeats the first.
  config.seed = 1;
  EXPECT_NE(DepthCamera(config).render(caster, T, 42).depth_m, a.depth_m);
  config.seed = 0;
  EXPECT_EQ(DepthCamera(config).render(caster, T, 42).depth_m, a.depth_m);
}

TEST(DepthCamera, SameImageFromConcurrentThreads) {
  const RoomWithBox scene;
  const RayCaster caster(scene.mesh);
  DepthCameraConfig config;
  config.dropout_probability = 0.05;
  const DepthCamera camera(config);
  const Transform T = lookAt(Vec3d(5.0, 0.8, 1.2), Vec3d(0.0, 3.0, 1.0));
  const DepthImage sequential = camera.render(caster, T, 11);
  std::vector<DepthImage> images(2);
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] { images[t] = camera.render(caster, T, 11); });
  for (std::thread& thread : threads) thread.join();
  for (const DepthImage& image : images) EXPECT_EQ(image.depth_m, sequential.depth_m);
}

// ---------------------------------------------------------------------------------------
// Colour camera

// Grey levels of an RGB image.
cv::Mat greyOf(const ColorImage& image) {
  cv::Mat grey(image.height_px, image.width_px, CV_8UC1);
  for (int v = 0; v < image.height_px; ++v)
    for (int u = 0; u < image.width_px; ++u) {
      const std::uint8_t* p = image.at(u, v);
      grey.at<std::uint8_t>(v, u) = std::uint8_t((299 * p[0] + 587 * p[1] + 114 * p[2]) / 1000);
    }
  return grey;
}

TEST(ColorCamera, DeterministicAndTextureSeeded) {
  const RoomWithBox scene;
  const RayCaster caster(scene.mesh);
  ColorCameraConfig config;
  config.pixel_noise_sigma = 2.0;
  const ColorCamera camera(config);
  const Transform T = lookAt(Vec3d(0.8, 4.2, 1.0), Vec3d(4.0, 2.0, 0.6));
  const ColorImage a = camera.render(caster, T, 5);
  EXPECT_EQ(a.rgb, camera.render(caster, T, 5).rgb);
  EXPECT_NE(a.rgb, camera.render(caster, T, 6).rgb);  // pixel noise follows the frame seed
  config.texture_seed = 1;
  EXPECT_NE(a.rgb, ColorCamera(config).render(caster, T, 5).rgb);
}

TEST(ColorCamera, TexturesAreRichEnoughForSift) {
  const RoomWithBox scene;
  const RayCaster caster(scene.mesh);
  const ColorCamera camera(ColorCameraConfig{});  // 640 x 480
  for (const Transform& T : {lookAt(Vec3d(0.8, 4.2, 1.0), Vec3d(4.0, 2.0, 0.6)),
                             lookAt(Vec3d(5.0, 0.8, 1.2), Vec3d(0.0, 3.0, 1.0))}) {
    const cv::Mat grey = greyOf(camera.render(caster, T));
    cv::Scalar mean, stddev;
    cv::meanStdDev(grey, mean, stddev);
    EXPECT_GT(stddev[0], 25.0);
    // Local contrast: mean gradient magnitude in grey levels per pixel.
    double gradient = 0.0;
    for (int v = 0; v + 1 < grey.rows; ++v)
      for (int u = 0; u + 1 < grey.cols; ++u)
        gradient += std::hypot(grey.at<std::uint8_t>(v, u + 1) - grey.at<std::uint8_t>(v, u),
                               grey.at<std::uint8_t>(v + 1, u) - grey.at<std::uint8_t>(v, u));
    EXPECT_GT(gradient / double(grey.total()), 4.0);
    std::vector<cv::KeyPoint> keypoints;
    cv::SIFT::create()->detect(grey, keypoints);
    EXPECT_GT(keypoints.size(), 300u);
  }
}

TEST(ColorCamera, ProceduralTextureIsAFunctionOfPointAndSurface) {
  const ProceduralTexture texture(3);
  const Vec3f p(1.25f, -0.5f, 0.75f);
  EXPECT_EQ(texture.albedo(p, 2, 0.001f), texture.albedo(p, 2, 0.001f));
  EXPECT_NE(texture.albedo(p, 2, 0.001f), texture.albedo(p, 3, 0.001f));
  // Far away (large footprint) the texture fades towards its mean instead of aliasing.
  // Summed differences between neighbours 1.3 cm apart along a line, at two footprints.
  auto roughness = [&](float footprint_m) {
    double sum = 0.0;
    for (int i = 0; i < 400; ++i) {
      const Vec3f q(0.013f * float(i), 0.1f, 0.2f);
      sum += std::abs(texture.albedo(q + Vec3f(0.013f, 0.0f, 0.0f), 0, footprint_m).sum() -
                      texture.albedo(q, 0, footprint_m).sum());
    }
    return sum;
  };
  const double near_spread = roughness(0.0f), far_spread = roughness(0.2f);
  EXPECT_LT(far_spread, 0.5 * near_spread);
}

TEST(ColorCamera, TexturedQuadShowsItsImage) {
  // A 2x2 image (red, green / blue, white) on a 1 m x 1 m poster 2 m ahead, facing the camera.
  TexturedQuad poster;
  poster.image = ColorImage(2, 2);
  const std::uint8_t colors[4][3] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 255}};
  for (int i = 0; i < 4; ++i) std::copy(colors[i], colors[i] + 3, poster.image.at(i % 2, i / 2));
  // Seen along +x, image columns run along world -y (camera right), rows along -z (down).
  poster.corner_world = Vec3d(2.0, 0.5, 0.5);
  poster.u_axis_world = Vec3d(0.0, -1.0, 0.0);
  poster.v_axis_world = Vec3d(0.0, 0.0, -1.0);
  WorldMesh world = wallMesh(2.5);
  SurfaceImages images;
  const std::uint32_t surface = images.place(poster, "poster", &world);
  EXPECT_EQ(surface, 1u);
  EXPECT_EQ(world.surface_names[surface], "poster");
  ColorCameraConfig config;
  config.width_px = 200;
  config.height_px = 200;
  config.horizontal_fov_rad = 2.0 * std::atan(0.5);  // 2 m wide at 2 m
  config.ambient = 1.0;                              // unshaded: the image's own colours
  const ColorCamera camera(config);
  const ColorImage image = camera.render(RayCaster(world), images, cameraAlongX());
  // The poster spans the middle half of the image; bilinear sampling leaves the outer quarter
  // of it on each side flat, with the colour of the nearest image pixel.
  for (int i = 0; i < 4; ++i) {
    const int u = 50 + 25 + 50 * (i % 2) + (i % 2 ? 10 : -10);
    const int v = 50 + 25 + 50 * (i / 2) + (i / 2 ? 10 : -10);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(image.at(u, v)[c], colors[i][c], 1) << i << " " << c;
  }
  // Bilinear between the centres: halfway between red and green at the poster's middle row.
  const std::uint8_t* middle = image.at(100, 60);
  EXPECT_GT(middle[0], 60);
  EXPECT_GT(middle[1], 60);
  // Outside the poster, the wall's procedural texture; without the images, the poster too.
  const ColorImage plain = camera.render(RayCaster(world), cameraAlongX());
  EXPECT_NE(std::vector<std::uint8_t>(plain.at(60, 60), plain.at(60, 60) + 3),
            std::vector<std::uint8_t>(colors[0], colors[0] + 3));
}

// ---------------------------------------------------------------------------------------
// Proximity sensors and laser scans

TEST(ProximitySensor, ReadsAWallWithinItsNoise) {
  ProximitySensorConfig config;  // 0.1 - 0.8 m
  config.T_robot_sensor.translation() = Vec3d(0.1, 0.0, 0.1);
  const ProximitySensor sensor(config);
  const RayCaster caster(wallMesh(0.6));  // 0.5 m from the sensor
  std::vector<double> readings;
  for (std::uint64_t seed = 0; seed < 2000; ++seed) {
    const auto reading = sensor.read(caster, Transform::Identity(), seed);
    ASSERT_TRUE(reading.has_value());
    readings.push_back(*reading);
  }
  const double sigma = config.noise_sigma_m + config.noise_sigma_per_m * 0.5;
  const Moments m = moments(readings);
  EXPECT_NEAR(m.mean, 0.5, 4.0 * sigma / std::sqrt(2000.0));
  EXPECT_NEAR(m.stddev / sigma, 1.0, 0.1);
  EXPECT_EQ(sensor.read(caster, Transform::Identity(), 9),
            sensor.read(caster, Transform::Identity(), 9));
  // Turned away from the wall, or with the wall beyond its range: nothing.
  Transform turned = Transform::Identity();
  turned.linear() = Eigen::AngleAxisd(M_PI, Vec3d::UnitZ()).toRotationMatrix();
  EXPECT_FALSE(sensor.read(caster, turned, 0).has_value());
  const RayCaster far_caster(wallMesh(1.2));
  for (std::uint64_t seed = 0; seed < 200; ++seed)
    EXPECT_FALSE(sensor.read(far_caster, Transform::Identity(), seed).has_value());
}

TEST(ProximitySensor, TheConeSeesAThinPoleOffTheAxis) {
  ProximitySensorConfig config;
  config.noise_sigma_m = config.noise_sigma_per_m = 0.0;
  config.cone_half_angle_rad = 5.0 * kDeg;
  // A 12 mm pole 0.4 m ahead and 3.2 cm to the side: off the axis, inside the 3.5 cm cone.
  const RayCaster caster(cylinderMesh(Vec3d(0.4, 0.032, -1.0), 0.006, 2.0, "pole", 16));
  const auto reading = ProximitySensor(config).read(caster, Transform::Identity(), 0);
  ASSERT_TRUE(reading.has_value());
  EXPECT_NEAR(*reading, 0.395, 0.004);
  config.cone_rays = 0;  // the axis ray alone misses it
  EXPECT_FALSE(ProximitySensor(config).read(caster, Transform::Identity(), 0).has_value());
}

TEST(ProximitySensor, HobosPairLooksLeftAndRight) {
  auto pair = hobosInfraredPair();
  for (auto& config : pair) {
    EXPECT_TRUE(config.isValid(nullptr));
    config.noise_sigma_m = config.noise_sigma_per_m = 0.0;
  }
  // A wall on the robot's left, 0.3 m from its centre line: only the left sensor sees it,
  // first with the rim ray of its cone nearest to the wall (20 + 3 deg from the robot's x).
  const RayCaster caster(
      quadMesh(Vec3d(-5.0, 0.3, -1.0), Vec3d(10.0, 0.0, 0.0), Vec3d(0.0, 0.0, 3.0), "left wall"));
  const auto left = ProximitySensor(pair[0]).read(caster, Transform::Identity(), 0);
  ASSERT_TRUE(left.has_value());
  EXPECT_NEAR(*left, (0.3 - 0.08) / std::sin(23.0 * kDeg) * std::cos(3.0 * kDeg), 1e-5);
  EXPECT_FALSE(ProximitySensor(pair[1]).read(caster, Transform::Identity(), 0).has_value());
}

TEST(ShortRangeSensors, InvalidConfigsAreNamed) {
  std::string error;
  ProximitySensorConfig proximity;
  proximity.min_range_m = 1.0;  // above max_range_m
  EXPECT_FALSE(proximity.isValid(&error));
  EXPECT_NE(error.find("min_range_m"), std::string::npos) << error;
  LaserScanConfig laser;
  laser.num_beams = 0;
  EXPECT_FALSE(laser.isValid(&error));
  EXPECT_NE(error.find("num_beams"), std::string::npos) << error;
  ColorCameraConfig color;
  color.ambient = 2.0;
  EXPECT_FALSE(color.isValid(&error));
  EXPECT_NE(error.find("ambient"), std::string::npos) << error;
  EXPECT_TRUE(ProximitySensorConfig{}.isValid(&error));
  EXPECT_TRUE(LaserScanConfig{}.isValid(&error));
  EXPECT_TRUE(ColorCameraConfig{}.isValid(&error));
}

// Distance from a point inside an axis-aligned rectangle to its boundary along a direction.
double rectangleRange(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const Eigen::Vector2d& lo,
                      const Eigen::Vector2d& hi) {
  double t = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 2; ++axis) {
    if (d[axis] > 1e-12) t = std::min(t, (hi[axis] - o[axis]) / d[axis]);
    if (d[axis] < -1e-12) t = std::min(t, (lo[axis] - o[axis]) / d[axis]);
  }
  return t;
}

TEST(LaserScanner, ScanOfABoxRoomMatchesAnalyticRanges) {
  const WorldMesh room = boxMesh(Vec3d(0.0, 0.0, 0.0), Vec3d(6.0, 4.0, 2.5), "room", true);
  const RayCaster caster(room);
  Transform T_world_robot = Transform::Identity();
  T_world_robot.translation() = Vec3d(2.0, 1.5, 0.0);
  T_world_robot.linear() = Eigen::AngleAxisd(0.3, Vec3d::UnitZ()).toRotationMatrix();
  LaserScanConfig config;  // 360 beams at 0.2 m height, up to 10 m
  config.noise_sigma_m = 0.0;
  const LaserScan exact = LaserScanner(config).scan(caster, T_world_robot, 0);
  config.noise_sigma_m = 0.02;
  const LaserScan noisy = LaserScanner(config).scan(caster, T_world_robot, 0);
  ASSERT_EQ(exact.ranges_m.size(), 360u);
  std::vector<double> residuals;
  for (std::size_t i = 0; i < exact.ranges_m.size(); ++i) {
    const double angle = 0.3 + exact.angle_min_rad + double(i) * exact.angle_increment_rad;
    const double truth =
        rectangleRange(Eigen::Vector2d(2.0, 1.5), Eigen::Vector2d(std::cos(angle), std::sin(angle)),
                       Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(6.0, 4.0));
    EXPECT_NEAR(exact.ranges_m[i], truth, 1e-4) << i;
    residuals.push_back(noisy.ranges_m[i] - truth);
  }
  const Moments m = moments(residuals);
  EXPECT_NEAR(m.mean, 0.0, 4.0 * 0.02 / std::sqrt(360.0));
  EXPECT_NEAR(m.stddev, 0.02, 0.003);
  // Beyond its range there is no return.
  config.max_range_m = 2.0;
  const LaserScan short_scan = LaserScanner(config).scan(caster, T_world_robot, 0);
  for (std::size_t i = 0; i < short_scan.ranges_m.size(); ++i) {
    if (exact.ranges_m[i] > 2.1f) {
      EXPECT_EQ(short_scan.ranges_m[i], 0.0f) << i;
    }
  }
}

}  // namespace
}  // namespace hobos::sim
