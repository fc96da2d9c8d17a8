#pragma once
// The object catalogue: categories as data (deploy/catalogue.yaml; the format is
// described at the top of that file), validated at load, and seeded instantiation
// of ObjectGeometry (visual shapes with per-instance size and colour, a coarse
// contact proxy, floored mass and inertia).
//
//   Catalogue cat = Catalogue::LoadFile(DefaultCataloguePath());
//   Rng rng(7);
//   ObjectGeometry pen = cat.Instantiate("pen", rng, /*id=*/1);
//
// Bad input throws std::invalid_argument naming the field, e.g.
// "catalogue: category 'pen': size_range: negative".

#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <vector>

#include "components/common/catalogue/contact_proxy.h"
#include "components/common/catalogue/object_geometry.h"
#include "components/common/random/random.h"

namespace mqa::sim {

struct ShapeSpec {
  enum class ColorRole { kBody, kAccent, kFixed };
  Shape shape;  // at scale 1; color used only when role is kFixed
  ColorRole role = ColorRole::kBody;
};

struct CategorySpec {
  std::string name;
  std::vector<ShapeSpec> shapes;  // re-centred: O is the centre of the collision bounding box
  double scale_min = 1.0, scale_max = 1.0;
  double mass_min_kg = 0.0, mass_max_kg = 0.0;
  std::vector<Rgb> palette;
  std::vector<Rgb> accent_palette;            // may be empty: accent = darkened body colour
  std::vector<Eigen::Vector3d> rest_rpy_deg;  // candidate resting orientations of O
  double tilt_deg = 10.0;
};

class Catalogue {
 public:
  // Throws std::runtime_error when the file cannot be read, std::invalid_argument when
  // its content is invalid.
  static Catalogue LoadFile(const std::string& path);
  static Catalogue FromYaml(const std::string& yaml_text);

  const std::vector<CategorySpec>& categories() const { return categories_; }
  // nullptr when absent.
  const CategorySpec* Find(std::string_view name) const;
  // Throws std::invalid_argument for an unknown category.
  const CategorySpec& Get(std::string_view name) const;

  // A seeded instance: scale, mass and colours drawn from rng. Proxy, bounding box and
  // floored mass properties are filled (CompleteGeometry).
  ObjectGeometry Instantiate(std::string_view category, Rng& rng, int id) const;

  // A random resting orientation R_WO for a category: one of rest_rpy_deg, a random
  // yaw about W's z, and up to tilt_deg of tilt.
  Eigen::Matrix3d SampleRestRotation(std::string_view category, Rng& rng) const;

  // 16 hex digits hashing every parsed field (names, shapes, sizes, colours, ranges; not the
  // file's comments): datasets record it, so frames rendered from two catalogues never mix.
  std::string Fingerprint() const;

  ProxyOptions proxy_options;
  MassFloor mass_floor;

 private:
  std::vector<CategorySpec> categories_;
};

// $MQA_CATALOGUE if set, else <source dir>/deploy/catalogue.yaml ($MQA_SOURCE_DIR or the
// source directory compiled in).
std::string DefaultCataloguePath();

}  // namespace mqa::sim
