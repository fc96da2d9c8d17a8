#pragma once
// Offscreen OpenGL renderer of the bin scene (OSMesa on Mesa's llvmpipe,
// GL 3.3 core profile). One pass writes lit colour, depth and instance ids;
// a second, id-only pass draws every object alone into its own tile for
// visibility ground truth.
//
// Threads: an OSMesa context is current in one thread at a time. A Renderer
// makes its own context current at the start of every call, so several
// Renderers may live in one thread; never call one Renderer from two threads
// at once. Use one Renderer per thread (or process).
//
// Hot path: SetObjects() tessellates each object once (boxes, finite
// cylinders, spheres; visual_only details are drawn with a polygon offset so
// they win over the surface they are printed on) and uploads one vertex
// buffer. Render() then uploads only one pose per object and reads back into
// the caller's images, which keep their allocation between frames.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "components/common/camera/camera_model.h"
#include "components/common/camera/image.h"
#include "components/common/catalogue/object_geometry.h"
#include "components/common/setup/setup.h"

namespace mqa::sim {

// The bin drawn around the objects (CONTRIBUTING.md): inner floor 0.50 x 0.50 m
// at z = 0, walls 0.12 m high, standing on a table. Instance id 0.
struct BinAppearance {
  bool draw = true;
  double inner_half_m = setup::kBinInnerHalfM;
  double wall_height_m = setup::kBinWallHeightM;
  double wall_thickness_m = 0.012;
  Rgb floor_color{0.30f, 0.33f, 0.38f};
  Rgb wall_color{0.42f, 0.46f, 0.52f};
  Rgb table_color{0.50f, 0.40f, 0.30f};
};

struct RendererOptions {
  double near_m = 0.05;  // clip planes along the optical axis
  double far_m = 3.0;
  BinAppearance bin;
  // Lighting in linear RGB: ambient + diffuse * max(0, n . l); output is sRGB.
  Eigen::Vector3d light_direction_W{0.25, 0.4, 1.0};  // towards the light
  float ambient = 0.38f;
  float diffuse = 0.72f;
  // Seeded sensor noise (0 = off). RGB: Gaussian, stddev in 8-bit levels.
  // Depth: Kinect-like axial noise, stddev = depth_noise_m * z^2 (z in m).
  double rgb_noise_stddev = 0.0;
  double depth_noise_m = 0.0;
  uint64_t noise_seed = 0;
};

struct RenderOutputs {
  bool rgb = true;
  bool depth = true;
  bool ids = true;
};

struct RenderedFrame {
  ColorImage rgb;      // sRGB8
  DepthImage depth_m;  // metres along the optical axis, NaN = no return
  InstanceImage ids;   // 0 = bin/table, else ObjectGeometry::id
};

// Every object drawn alone from the same view: tile k is object k's mask
// (1 where it covers the pixel centre, else 0), width * height bytes.
struct Silhouettes {
  int width = 0;
  int height = 0;
  int count = 0;
  std::vector<uint8_t> data;  // count tiles, each row-major like Image

  const uint8_t* mask(int k) const { return data.data() + std::size_t(k) * width * height; }
};

class Renderer {
 public:
  static constexpr int kMaxObjects = 1000;

  // Throws std::runtime_error when no OSMesa GL 3.3 core context can be made.
  explicit Renderer(const CameraModel& camera, const RendererOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Replaces the scene's objects and tessellates them (once per scene, not per
  // frame). Throws std::invalid_argument for an id outside [1, 65535], a repeated
  // id, a non-positive/non-finite shape size, or more than kMaxObjects objects.
  void SetObjects(const std::vector<ObjectGeometry>& objects);
  int num_objects() const;

  // Renders the objects at X_WO (one pose per object, in SetObjects order) and
  // the bin. Sizes the images of `frame` that `outputs` asks for. Throws
  // std::invalid_argument if X_WO.size() != num_objects() or a pose is not finite.
  void Render(const std::vector<Eigen::Isometry3d>& X_WO, RenderedFrame* frame,
              const RenderOutputs& outputs = {});

  // Draws each object alone (no bin, no other objects) into its own mask.
  void RenderSilhouettes(const std::vector<Eigen::Isometry3d>& X_WO, Silhouettes* out);

  const CameraModel& camera() const;
  const RendererOptions& options() const;
  // GL_VERSION and GL_RENDERER of the context, e.g. "4.5 (Core Profile) Mesa 22.3.6 / llvmpipe".
  std::string gl_description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mqa::sim
