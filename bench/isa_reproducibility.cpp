// Whether a simulated mission gives the same result on another CPU: the two libraries under
// the simulator's camera and the robots' vision pick their kernels by the CPU's instruction set.
//  - Embree (the ray caster) runs its widest kernels; --isa names a narrower one to compare
//    with ("sse2", "sse4.2", "avx", "avx2"; Embree refuses one the CPU lacks).
//  - OpenCV's SIFT dispatches to its AVX2 / AVX-512 code where it can;
//    cv::setUseOptimized(false) gives its baseline code to compare with.
// Rays and images are those of a robot's camera turning on the spot at each start of the
// office world; the rays are cast one by one (the simulator casts packets, whose kernels
// follow the instruction set too). Prints how many results differ in any bit and by how much.
//
//   build/release/bench/isa_reproducibility [--isa sse4.2] [--turns 8]

#include <embree3/rtcore.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core/utility.hpp>
#include <stdexcept>
#include <string>

#include "hobos/sim/color_camera.h"
#include "hobos/sim/pose2d.h"
#include "hobos/sim/ray_caster.h"
#include "hobos/sim/world_generators.h"
#include "hobos/vision/grey_image.h"
#include "hobos/vision/sift_features.h"

namespace {

using namespace hobos;

// The first hit of every ray, on an Embree device made with `device_config`.
std::vector<float> hitDistances(const sim::WorldMesh& mesh, const std::string& device_config,
                                const std::vector<std::pair<Vec3f, Vec3f>>& rays) {
  RTCDevice device = rtcNewDevice(device_config.c_str());
  if (device == nullptr) throw std::runtime_error("Embree refuses device \"" + device_config + "\"");
  RTCScene scene = rtcNewScene(device);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
  std::vector<Vec3f> vertices = mesh.vertices;
  vertices.reserve(vertices.size() + 1);  // Embree reads 16 bytes per vertex
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                             vertices.data(), 0, sizeof(Vec3f), vertices.size());
  rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                             mesh.triangles.data(), 0, sizeof(mesh.triangles[0]),
                             mesh.triangles.size());
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene);
  std::vector<float> t;
  t.reserve(rays.size());
  for (const auto& [origin, direction] : rays) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit hit{};
    hit.ray.org_x = origin.x(), hit.ray.org_y = origin.y(), hit.ray.org_z = origin.z();
    hit.ray.dir_x = direction.x(), hit.ray.dir_y = direction.y(), hit.ray.dir_z = direction.z();
    hit.ray.tfar = INFINITY;
    hit.ray.mask = 0xFFFFFFFFu;
    hit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, &context, &hit);
    t.push_back(hit.ray.tfar);
  }
  rtcReleaseScene(scene);
  rtcReleaseDevice(device);
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  std::string isa = "sse4.2";
  int turns = 8;
  CLI::App app{"Do the ray caster and SIFT give the same results on another instruction set?"};
  app.add_option("--isa", isa, "Embree's kernels to compare with its widest ones");
  app.add_option("--turns", turns, "Camera headings per robot start")->check(CLI::Range(1, 360));
  CLI11_PARSE(app, argc, argv);

  const sim::World world = sim::generateWorld("office", 1);
  const sim::RayCaster caster(world.mesh);
  const sim::ColorCamera camera{sim::ColorCameraConfig{}};
  // The camera on the robot, 0.5 m up, looking ahead (camera: x right, y down, z forward).
  Transform T_robot_camera = Transform::Identity();
  T_robot_camera.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T_robot_camera.translation() = Vec3d(0.0, 0.0, 0.5);
  std::vector<Transform> cameras;
  for (const sim::RobotStart& start : world.robot_starts)
    for (int k = 0; k < turns; ++k) {
      const double yaw = 2.0 * M_PI * k / turns;
      cameras.push_back(sim::toTransform({start.position_world.x(), start.position_world.y(), yaw},
                                         start.position_world.z()) *
                        T_robot_camera);
    }

  // The ray caster: the camera's pixel rays (one in four each way).
  std::vector<std::pair<Vec3f, Vec3f>> rays;
  const PinholeIntrinsics& K = camera.intrinsics();
  for (const Transform& T : cameras)
    for (int v = 0; v < K.height_px; v += 4)
      for (int u = 0; u < K.width_px; u += 4) {
        const Vec3d d = T.linear() * Vec3d((u - K.cx_px) / K.fx_px, (v - K.cy_px) / K.fy_px, 1.0);
        rays.emplace_back(T.translation().cast<float>(), d.normalized().cast<float>());
      }
  const std::vector<float> widest = hitDistances(world.mesh, "threads=1", rays);
  const std::vector<float> named = hitDistances(world.mesh, "threads=1,isa=" + isa, rays);
  std::size_t rays_differ = 0;
  double max_diff_m = 0.0;
  for (std::size_t i = 0; i < rays.size(); ++i)
    if (widest[i] != named[i] && !(std::isinf(widest[i]) && std::isinf(named[i]))) {
      ++rays_differ;
      max_diff_m = std::max(max_diff_m, double(std::abs(widest[i] - named[i])));
    }
  std::printf("Embree, widest kernels against isa=%s: %zu of %zu rays (%.1f%%) hit at another "
              "distance, by at most %.3g m\n",
              isa.c_str(), rays_differ, rays.size(), 100.0 * rays_differ / rays.size(),
              max_diff_m);

  // SIFT on the camera's images, OpenCV's dispatched code against its baseline.
  std::size_t keys = 0, keys_moved = 0, images_differ = 0, count_differs = 0;
  std::vector<double> shifts_px;  // of the keys that moved: to the other set's nearest
  for (const Transform& T : cameras) {
    const sim::ColorImage image = camera.render(caster, T);
    const vision::GreyImage grey = vision::greyFromRgb(image.width_px, image.height_px, image.rgb);
    cv::setUseOptimized(true);
    const vision::ImageFeatures fast = vision::extractSiftFeatures(grey);
    cv::setUseOptimized(false);
    const vision::ImageFeatures baseline = vision::extractSiftFeatures(grey);
    cv::setUseOptimized(true);
    keys += fast.size();
    count_differs += fast.size() != baseline.size();
    bool differs = fast.size() != baseline.size() || fast.descriptors != baseline.descriptors;
    // Each key against the nearest of the other set's (the sets need not be in one order).
    for (const vision::SiftKeypoint& a : fast.keypoints) {
      double nearest_px = INFINITY;
      bool same = false;
      for (const vision::SiftKeypoint& b : baseline.keypoints) {
        nearest_px = std::min(nearest_px, double(std::hypot(a.u_px - b.u_px, a.v_px - b.v_px)));
        same = same || (a.u_px == b.u_px && a.v_px == b.v_px && a.response == b.response);
      }
      if (same) continue;
      ++keys_moved;
      differs = true;
      shifts_px.push_back(nearest_px);
    }
    images_differ += differs;
  }
  std::sort(shifts_px.begin(), shifts_px.end());
  const double median_px = shifts_px.empty() ? 0.0 : shifts_px[shifts_px.size() / 2];
  const double max_px = shifts_px.empty() ? 0.0 : shifts_px.back();
  std::printf("SIFT, OpenCV's dispatched code against its baseline: %zu of %zu images differ "
              "(%zu in their key count); %zu of %zu keys (%.1f%%) have no identical key in the other "
              "set; the nearest is %.2g px away (median), at most %.3g px\n",
              images_differ, cameras.size(), count_differs, keys_moved, keys,
              100.0 * keys_moved / std::max<std::size_t>(1, keys), median_px, max_px);
  return 0;
}
