#pragma once
// A simulated colour camera (pinhole, like DepthCamera): every surface shows a procedural
// texture (procedural_texture.h) under Lambertian shading from one directional light plus
// ambient light, and surfaces registered in SurfaceImages show an image instead (posters,
// objects to find). Deterministic: the image is a pure function of the world, the pose,
// the config and the frame seed.
//
// Textured objects: a TexturedQuad is a rectangle in the world carrying an RGB image. Its
// geometry is a surface of the world mesh like any other (so depth cameras, collisions and
// radios see it too); SurfaceImages maps that surface id to the quad, and the camera samples
// the image bilinearly at the hit point. SurfaceImages::place does both steps.

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "hobos/core/camera.h"
#include "hobos/core/types.h"
#include "hobos/sim/procedural_texture.h"
#include "hobos/sim/ray_caster.h"
#include "hobos/sim/world_mesh.h"

namespace hobos::sim {

struct ColorImage {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint8_t> rgb;  // row-major, 3 bytes (R, G, B) per pixel

  ColorImage() = default;
  ColorImage(int width, int height)
      : width_px(width), height_px(height), rgb(std::size_t(width) * height * 3, 0) {}
  [[nodiscard]] const std::uint8_t* at(int u_px, int v_px) const {
    return &rgb[(std::size_t(v_px) * width_px + u_px) * 3];
  }
  std::uint8_t* at(int u_px, int v_px) { return &rgb[(std::size_t(v_px) * width_px + u_px) * 3]; }
};

// An image on a rectangle in the world: its top-left corner at corner_world, its columns
// along u_axis_world (the full image width, metres) and its rows along v_axis_world.
struct TexturedQuad {
  Vec3d corner_world = Vec3d::Zero();
  Vec3d u_axis_world = Vec3d::UnitX();
  Vec3d v_axis_world = -Vec3d::UnitZ();
  ColorImage image;
};

// The surfaces of a world that show an image instead of their procedural texture.
class SurfaceImages {
 public:
  // Shows quad.image on world surface `surface_id`, whose triangles must lie in the quad.
  void add(std::uint32_t surface_id, TexturedQuad quad);
  // Adds the quad's rectangle to `world` as a new surface named `name` and shows the image on
  // it; returns the surface id. Keep the quad a few millimetres off walls, or they fight.
  std::uint32_t place(TexturedQuad quad, const std::string& name, WorldMesh* world);
  [[nodiscard]] const TexturedQuad* find(std::uint32_t surface_id) const;
  [[nodiscard]] bool empty() const { return quads_.empty(); }

 private:
  std::unordered_map<std::uint32_t, TexturedQuad> quads_;
};

struct ColorCameraConfig {
  int width_px = 640;
  int height_px = 480;
  double horizontal_fov_rad = 60.0 * M_PI / 180.0;  // a webcam-like lens; square pixels
  double max_range_m = 100.0;                       // nothing hit within it: black
  // Towards the light; normalised when used.
  Vec3d light_direction_world = Vec3d(0.5, 0.3, 1.0);
  double ambient = 0.45;  // fraction of the light that does not depend on the normal
  // Gaussian pixel noise in 8-bit levels, drawn per frame seed; 0 gives noise-free images.
  double pixel_noise_sigma = 0.0;
  std::uint64_t texture_seed = 0;  // selects every surface's procedural texture
  std::uint64_t seed = 0;          // pixel noise

  [[nodiscard]] bool isValid(std::string* error) const;
  [[nodiscard]] PinholeIntrinsics intrinsics() const;
};

class ColorCamera {
 public:
  // The config must be valid (asserted; check isValid first for outside input).
  explicit ColorCamera(const ColorCameraConfig& config);

  [[nodiscard]] const ColorCameraConfig& config() const { return config_; }
  [[nodiscard]] const PinholeIntrinsics& intrinsics() const { return intrinsics_; }
  [[nodiscard]] const ProceduralTexture& texture() const { return texture_; }

  // Thread-safe; one core, Embree ray packets.
  [[nodiscard]] ColorImage render(const RayCaster& caster, const Transform& T_world_camera,
                                  std::uint64_t frame_seed = 0) const;
  [[nodiscard]] ColorImage render(const RayCaster& caster, const SurfaceImages& images,
                                  const Transform& T_world_camera,
                                  std::uint64_t frame_seed = 0) const;

 private:
  ColorCameraConfig config_;
  PinholeIntrinsics intrinsics_;
  ProceduralTexture texture_;
};

}  // namespace hobos::sim
