#include "components/common/catalogue/catalogue.h"

#include "components/common/config/deploy_path.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>

namespace mqa::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument("catalogue: " + where + ": " + what);
}

void CheckKeys(const YAML::Node& node, const std::set<std::string>& allowed,
               const std::string& where) {
  if (!node.IsMap()) Fail(where, "must be a map");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (!allowed.count(key)) Fail(where, key + ": unknown key");
  }
}

double ReadDouble(const YAML::Node& node, const std::string& where) {
  double v = 0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    Fail(where, "not a number");
  }
  if (!std::isfinite(v)) Fail(where, "not finite");
  return v;
}

std::vector<double> ReadList(const YAML::Node& node, size_t n, const std::string& where) {
  if (!node.IsSequence() || node.size() != n) {
    Fail(where, "must be a list of " + std::to_string(n) + " numbers");
  }
  std::vector<double> out;
  for (size_t i = 0; i < n; ++i) out.push_back(ReadDouble(node[i], where));
  return out;
}

Eigen::Vector3d ReadVec3(const YAML::Node& node, const std::string& where) {
  const auto v = ReadList(node, 3, where);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

const YAML::Node Require(const YAML::Node& node, const std::string& key, const std::string& where) {
  const YAML::Node child = node[key];
  if (!child) Fail(where, key + ": missing");
  return child;
}

Rgb ReadRgb(const YAML::Node& node, const std::string& where) {
  const auto v = ReadList(node, 3, where);
  for (double c : v) {
    if (c < 0 || c > 1) Fail(where, "colour component outside [0, 1]");
  }
  return Rgb{static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
}

std::vector<Rgb> ReadPalette(const YAML::Node& node, const std::string& where) {
  if (!node.IsSequence() || node.size() == 0) Fail(where, "must be a non-empty list of colours");
  std::vector<Rgb> out;
  for (size_t i = 0; i < node.size(); ++i) out.push_back(ReadRgb(node[i], where));
  return out;
}

void ReadRange(const YAML::Node& node, const std::string& where, double* lo, double* hi) {
  const auto v = ReadList(node, 2, where);
  if (v[0] < 0 || v[1] < 0) Fail(where, "negative");
  if (v[0] > v[1]) Fail(where, "min > max");
  *lo = v[0];
  *hi = v[1];
}

double ReadPositive(const YAML::Node& node, const std::string& where) {
  const double v = ReadDouble(node, where);
  if (v < 0) Fail(where, "negative");
  if (v == 0) Fail(where, "zero");
  return v;
}

Eigen::Matrix3d RotationRpyDeg(const Eigen::Vector3d& rpy_deg) {
  return (Eigen::AngleAxisd(rpy_deg.z() * kDeg, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy_deg.y() * kDeg, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy_deg.x() * kDeg, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

void ParseShape(const YAML::Node& node, const std::string& where, std::vector<ShapeSpec>* out) {
  CheckKeys(node,
            {"kind", "half_extents", "radius", "half_length", "pos", "rpy_deg", "color",
             "visual_only", "repeat"},
            where);
  const std::string kind = Require(node, "kind", where).as<std::string>();
  ShapeSpec spec;
  auto forbid = [&](const char* key) {
    if (node[key]) Fail(where, std::string(key) + ": not allowed for kind '" + kind + "'");
  };
  if (kind == "box") {
    spec.shape.kind = ShapeKind::kBox;
    forbid("radius");
    forbid("half_length");
    spec.shape.size = ReadVec3(Require(node, "half_extents", where), where + ": half_extents");
    if (spec.shape.size.minCoeff() < 0) Fail(where + ": half_extents", "negative");
    if (spec.shape.size.minCoeff() == 0) Fail(where + ": half_extents", "zero");
  } else if (kind == "cylinder") {
    spec.shape.kind = ShapeKind::kCylinder;
    forbid("half_extents");
    spec.shape.size.x() = ReadPositive(Require(node, "radius", where), where + ": radius");
    spec.shape.size.z() =
        ReadPositive(Require(node, "half_length", where), where + ": half_length");
  } else if (kind == "sphere") {
    spec.shape.kind = ShapeKind::kSphere;
    forbid("half_extents");
    forbid("half_length");
    spec.shape.size.x() = ReadPositive(Require(node, "radius", where), where + ": radius");
  } else {
    Fail(where + ": kind", "unknown shape kind '" + kind + "' (box, cylinder, sphere)");
  }
  Eigen::Vector3d pos = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
  if (node["pos"]) pos = ReadVec3(node["pos"], where + ": pos");
  if (node["rpy_deg"]) rpy = ReadVec3(node["rpy_deg"], where + ": rpy_deg");
  spec.shape.X_OS.linear() = RotationRpyDeg(rpy);
  const YAML::Node color = Require(node, "color", where);
  if (color.IsScalar()) {
    const std::string role = color.as<std::string>();
    if (role == "body") {
      spec.role = ShapeSpec::ColorRole::kBody;
    } else if (role == "accent") {
      spec.role = ShapeSpec::ColorRole::kAccent;
    } else {
      Fail(where + ": color", "must be body, accent or [r, g, b]");
    }
  } else {
    spec.role = ShapeSpec::ColorRole::kFixed;
    spec.shape.color = ReadRgb(color, where + ": color");
  }
  if (node["visual_only"]) {
    try {
      spec.shape.visual_only = node["visual_only"].as<bool>();
    } catch (const YAML::Exception&) {
      Fail(where + ": visual_only", "not a bool");
    }
  }
  int nx = 1, ny = 1;
  double dx = 0, dy = 0;
  if (node["repeat"]) {
    const std::string rw = where + ": repeat";
    CheckKeys(node["repeat"], {"count", "step"}, rw);
    const auto count = ReadList(Require(node["repeat"], "count", rw), 2, rw + ": count");
    const auto step = ReadList(Require(node["repeat"], "step", rw), 2, rw + ": step");
    if (count[0] < 1 || count[1] < 1 || count[0] * count[1] > 400 ||
        count[0] != std::floor(count[0]) || count[1] != std::floor(count[1])) {
      Fail(rw + ": count", "must be whole numbers >= 1 (at most 400 copies)");
    }
    nx = static_cast<int>(count[0]);
    ny = static_cast<int>(count[1]);
    dx = step[0];
    dy = step[1];
  }
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      ShapeSpec copy = spec;
      copy.shape.X_OS.translation() =
          pos + Eigen::Vector3d((i - 0.5 * (nx - 1)) * dx, (j - 0.5 * (ny - 1)) * dy, 0);
      out->push_back(copy);
    }
  }
}

CategorySpec ParseCategory(const YAML::Node& node, size_t index) {
  std::string where = "category #" + std::to_string(index);
  if (!node.IsMap()) Fail(where, "must be a map");
  if (node["name"]) where = "category '" + node["name"].as<std::string>() + "'";
  CheckKeys(node,
            {"name", "size_range", "mass_kg", "palette", "accent_palette", "rest_rpy_deg",
             "tilt_deg", "shapes"},
            where);
  CategorySpec c;
  c.name = Require(node, "name", where).as<std::string>();
  if (c.name.empty()) Fail(where, "name: empty");
  ReadRange(Require(node, "size_range", where), where + ": size_range", &c.scale_min, &c.scale_max);
  if (c.scale_min == 0) Fail(where + ": size_range", "zero");
  ReadRange(Require(node, "mass_kg", where), where + ": mass_kg", &c.mass_min_kg, &c.mass_max_kg);
  c.palette = ReadPalette(Require(node, "palette", where), where + ": palette");
  if (node["accent_palette"]) {
    c.accent_palette = ReadPalette(node["accent_palette"], where + ": accent_palette");
  }
  if (node["rest_rpy_deg"]) {
    const YAML::Node rest = node["rest_rpy_deg"];
    if (!rest.IsSequence() || rest.size() == 0) Fail(where + ": rest_rpy_deg", "must be a list");
    for (size_t i = 0; i < rest.size(); ++i) {
      c.rest_rpy_deg.push_back(ReadVec3(rest[i], where + ": rest_rpy_deg"));
    }
  } else {
    c.rest_rpy_deg = {Eigen::Vector3d::Zero(), Eigen::Vector3d(180, 0, 0)};
  }
  if (node["tilt_deg"]) {
    c.tilt_deg = ReadDouble(node["tilt_deg"], where + ": tilt_deg");
    if (c.tilt_deg < 0 || c.tilt_deg > 90) Fail(where + ": tilt_deg", "outside [0, 90]");
  }
  const YAML::Node shapes = Require(node, "shapes", where);
  if (!shapes.IsSequence() || shapes.size() == 0) Fail(where + ": shapes", "must be a list");
  for (size_t i = 0; i < shapes.size(); ++i) {
    ParseShape(shapes[i], where + ": shapes[" + std::to_string(i) + "]", &c.shapes);
  }
  // Re-centre on the collision bounding box (O is the centre of mass).
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
  bool any = false;
  for (const ShapeSpec& s : c.shapes) {
    if (s.shape.visual_only) continue;
    Eigen::Vector3d centre, half;
    ShapeBoundsInO(s.shape, &centre, &half);
    lo = lo.cwiseMin(centre - half);
    hi = hi.cwiseMax(centre + half);
    any = true;
  }
  if (!any) Fail(where + ": shapes", "no collision shape (all visual_only)");
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  for (ShapeSpec& s : c.shapes) s.shape.X_OS.translation() -= centre;
  if (c.accent_palette.empty()) {
    for (const Rgb& rgb : c.palette) {
      c.accent_palette.push_back(Rgb{rgb[0] * 0.5f, rgb[1] * 0.5f, rgb[2] * 0.5f});
    }
  }
  return c;
}

Rgb Jitter(const Rgb& c, Rng& rng) {
  Rgb out;
  const double gain = rng.Uniform(0.9, 1.1);
  for (int i = 0; i < 3; ++i) {
    out[i] = static_cast<float>(std::clamp(c[i] * gain + rng.Uniform(-0.03, 0.03), 0.0, 1.0));
  }
  return out;
}

}  // namespace

Catalogue Catalogue::FromYaml(const std::string& yaml_text) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string("catalogue: YAML syntax: ") + e.what());
  }
  CheckKeys(root, {"categories", "version"}, "top level");
  const YAML::Node cats = Require(root, "categories", "top level");
  if (!cats.IsSequence() || cats.size() == 0) Fail("categories", "must be a non-empty list");
  Catalogue out;
  for (size_t i = 0; i < cats.size(); ++i) {
    CategorySpec c = ParseCategory(cats[i], i);
    if (out.Find(c.name)) Fail("category '" + c.name + "'", "name: duplicate");
    out.categories_.push_back(std::move(c));
  }
  return out;
}

Catalogue Catalogue::LoadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("catalogue: cannot read '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return FromYaml(ss.str());
}

const CategorySpec* Catalogue::Find(std::string_view name) const {
  for (const CategorySpec& c : categories_) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

const CategorySpec& Catalogue::Get(std::string_view name) const {
  const CategorySpec* c = Find(name);
  if (!c) throw std::invalid_argument("catalogue: unknown category '" + std::string(name) + "'");
  return *c;
}

std::string Catalogue::Fingerprint() const {
  // One line per category, numbers at full precision, then FNV-1a over the text.
  std::string dump;
  char buf[64];
  const auto num = [&](double v) {
    std::snprintf(buf, sizeof(buf), "%.17g,", v);
    dump += buf;
  };
  for (const CategorySpec& c : categories_) {
    dump += c.name + "|";
    for (double v : {c.scale_min, c.scale_max, c.mass_min_kg, c.mass_max_kg, c.tilt_deg}) num(v);
    for (const auto* palette : {&c.palette, &c.accent_palette}) {
      dump += "|";
      for (const Rgb& rgb : *palette) {
        for (float v : rgb) num(v);
      }
    }
    dump += "|";
    for (const Eigen::Vector3d& r : c.rest_rpy_deg) {
      for (int i = 0; i < 3; ++i) num(r[i]);
    }
    for (const ShapeSpec& s : c.shapes) {
      dump += "|" + std::to_string(static_cast<int>(s.shape.kind)) + "," +
              std::to_string(static_cast<int>(s.role)) + "," +
              std::to_string(static_cast<int>(s.shape.visual_only)) + ",";
      for (int i = 0; i < 3; ++i) num(s.shape.size[i]);
      for (int i = 0; i < 12; ++i) num(s.shape.X_OS.matrix().data()[i]);
      for (float v : s.shape.color) num(v);
    }
    dump += "\n";
  }
  uint64_t h = 0xcbf29ce484222325ULL;
  for (const char ch : dump) {
    h ^= static_cast<uint8_t>(ch);
    h *= 0x100000001b3ULL;
  }
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

ObjectGeometry Catalogue::Instantiate(std::string_view category, Rng& rng, int id) const {
  const CategorySpec& c = Get(category);
  ObjectGeometry g;
  g.id = id;
  g.category = c.name;
  const double scale = rng.Uniform(c.scale_min, c.scale_max + 1e-12);
  g.mass_kg = rng.Uniform(c.mass_min_kg, c.mass_max_kg + 1e-12) * scale * scale * scale;
  const Rgb body =
      Jitter(c.palette[rng.UniformInt(0, static_cast<int64_t>(c.palette.size()) - 1)], rng);
  const Rgb accent = Jitter(
      c.accent_palette[rng.UniformInt(0, static_cast<int64_t>(c.accent_palette.size()) - 1)], rng);
  for (const ShapeSpec& spec : c.shapes) {
    Shape s = spec.shape;
    s.size *= scale;
    s.X_OS.translation() *= scale;
    if (spec.role == ShapeSpec::ColorRole::kBody) s.color = body;
    if (spec.role == ShapeSpec::ColorRole::kAccent) s.color = accent;
    g.shapes.push_back(s);
  }
  CompleteGeometry(g, proxy_options, mass_floor);
  return g;
}

Eigen::Matrix3d Catalogue::SampleRestRotation(std::string_view category, Rng& rng) const {
  const CategorySpec& c = Get(category);
  const Eigen::Vector3d& rpy =
      c.rest_rpy_deg[rng.UniformInt(0, static_cast<int64_t>(c.rest_rpy_deg.size()) - 1)];
  const double yaw = rng.Uniform(-std::numbers::pi, std::numbers::pi);
  const double tilt = rng.Uniform(0, c.tilt_deg) * kDeg;
  const double tilt_dir = rng.Uniform(-std::numbers::pi, std::numbers::pi);
  const Eigen::Vector3d tilt_axis(std::cos(tilt_dir), std::sin(tilt_dir), 0);
  return (Eigen::AngleAxisd(tilt, tilt_axis) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()))
             .toRotationMatrix() *
         RotationRpyDeg(rpy);
}

std::string DefaultCataloguePath() {
  if (const char* p = std::getenv("MQA_CATALOGUE"); p && *p) return p;
  return DeployPath("catalogue.yaml");
}

}  // namespace mqa::sim
