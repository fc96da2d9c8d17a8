#include "components/common/catalogue/catalogue.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace mqa::sim {
namespace {

std::string ErrorOf(const std::string& yaml) {
  try {
    Catalogue::FromYaml(yaml);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

const char* kPen = R"(
categories:
  - name: pen
    size_range: [0.9, 1.1]
    mass_kg: [0.01, 0.02]
    palette: [[0.1, 0.2, 0.7]]
    shapes:
      - {kind: cylinder, radius: 0.005, half_length: 0.07, rpy_deg: [0, 90, 0], color: body}
)";

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(CatalogueTest, DeployedCatalogueLoadsAndInstantiatesEveryCategory) {
  const Catalogue cat = Catalogue::LoadFile(DefaultCataloguePath());
  ASSERT_GE(cat.categories().size(), 12u);
  Rng rng(1);
  int id = 1;
  for (const CategorySpec& c : cat.categories()) {
    const ObjectGeometry g = cat.Instantiate(c.name, rng, id);
    EXPECT_EQ(g.id, id);
    EXPECT_EQ(g.category, c.name);
    EXPECT_FALSE(g.proxy.empty()) << c.name;
    EXPECT_LE(g.proxy.size(), 80u) << c.name;
    EXPECT_GT(g.mass_kg, 0.0);
    // Everything fits the 0.5 m bin and is at least a key's size.
    EXPECT_LT(g.half_extents_m.head<2>().maxCoeff(), 0.2) << c.name;
    EXPECT_GT(g.half_extents_m.head<2>().maxCoeff(), 0.02) << c.name;
    ++id;
  }
  // Realistic sizes (half extents).
  Rng r2(2);
  EXPECT_NEAR(cat.Instantiate("book", r2, 1).half_extents_m.x(), 0.10, 0.02);
  EXPECT_NEAR(cat.Instantiate("key", r2, 1).half_extents_m.x(), 0.03, 0.008);
  // The keyboard shows key rows, the clock a face: visual-only details exist.
  for (const char* name : {"keyboard", "clock", "scissors", "phone"}) {
    int details = 0;
    for (const Shape& s : cat.Instantiate(name, r2, 1).shapes) details += s.visual_only;
    EXPECT_GE(details, 1) << name;
  }
}

TEST(CatalogueTest, InstancesAreSeededAndVary) {
  const Catalogue cat = Catalogue::LoadFile(DefaultCataloguePath());
  Rng a(5), b(5);
  const ObjectGeometry ga = cat.Instantiate("book", a, 1);
  const ObjectGeometry gb = cat.Instantiate("book", b, 1);
  EXPECT_EQ(ga.mass_kg, gb.mass_kg);
  EXPECT_EQ(ga.shapes[0].color, gb.shapes[0].color);
  const ObjectGeometry gc = cat.Instantiate("book", a, 2);
  EXPECT_NE(ga.half_extents_m.x(), gc.half_extents_m.x());
}

TEST(CatalogueTest, FlatObjectsThatLandFaceDownHaveAnUnderside) {
  // Issue 9: a category that rests face up or face down and whose real underside differs (feet,
  // labels, a camera, a battery cover, a back cover) has printed detail on its bottom face, so
  // a camera can still tell it face down. Bottom face: the body's lowest point along O's z.
  const Catalogue cat = Catalogue::LoadFile(DefaultCataloguePath());
  for (const char* name : {"book", "notebook", "keyboard", "calculator", "phone", "clock"}) {
    const CategorySpec& c = cat.Get(name);
    double bottom_z = 0.0;
    for (const ShapeSpec& s : c.shapes) {
      if (!s.shape.visual_only)
        bottom_z = std::min(bottom_z, s.shape.X_OS.translation().z() - s.shape.size.z());
    }
    int on_bottom = 0;
    for (const ShapeSpec& s : c.shapes) {
      if (!s.shape.visual_only) continue;
      const double low = s.shape.X_OS.translation().z() -
                         (s.shape.kind == ShapeKind::kSphere ? s.shape.size.x() : s.shape.size.z());
      on_bottom += low <= bottom_z;
    }
    EXPECT_GE(on_bottom, 2) << name << ": no underside detail below z = " << bottom_z;
  }
}

TEST(CatalogueTest, FingerprintFollowsEveryParsedFieldNotComments) {
  const Catalogue pen = Catalogue::FromYaml(kPen);
  EXPECT_EQ(pen.Fingerprint().size(), 16u);
  EXPECT_EQ(pen.Fingerprint(),
            Catalogue::FromYaml(std::string("# a comment\n") + kPen).Fingerprint());
  EXPECT_NE(pen.Fingerprint(),
            Catalogue::FromYaml(Replace(kPen, "radius: 0.005", "radius: 0.006")).Fingerprint());
  EXPECT_NE(pen.Fingerprint(),
            Catalogue::FromYaml(Replace(kPen, "[0.1, 0.2, 0.7]", "[0.1, 0.2, 0.8]")).Fingerprint());
  EXPECT_NE(pen.Fingerprint(),
            Catalogue::FromYaml(Replace(kPen, "color: body}",
                                        "color: body, visual_only: true}\n"
                                        "      - {kind: sphere, radius: 0.01, color: body}"))
                .Fingerprint());
}

TEST(CatalogueTest, MinimalCatalogueParses) {
  const Catalogue cat = Catalogue::FromYaml(kPen);
  ASSERT_EQ(cat.categories().size(), 1u);
  EXPECT_NE(cat.Find("pen"), nullptr);
  EXPECT_EQ(cat.Find("cup"), nullptr);
  EXPECT_THROW(cat.Get("cup"), std::invalid_argument);
}

TEST(CatalogueTest, ErrorsNameTheField) {
  EXPECT_EQ(ErrorOf(Replace(kPen, "[0.9, 1.1]", "[-0.9, 1.1]")),
            "catalogue: category 'pen': size_range: negative");
  EXPECT_NE(ErrorOf(Replace(kPen, "radius: 0.005", "radius: -0.005")).find("radius: negative"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(kPen, "kind: cylinder", "kind: torus")).find("unknown shape kind"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(kPen, "    mass_kg: [0.01, 0.02]\n", "")).find("mass_kg: missing"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf(Replace(kPen, "palette:", "colour_palette:")).find("colour_palette: unknown key"),
      std::string::npos);
  EXPECT_NE(ErrorOf(Replace(kPen, "color: body", "color: shiny")).find("color"), std::string::npos);
  EXPECT_NE(
      ErrorOf(Replace(kPen, "half_length: 0.07", "half_extents: [1, 1, 1]")).find("half_extents"),
      std::string::npos);
  EXPECT_NE(ErrorOf("categories: [").find("YAML"), std::string::npos);
  EXPECT_NE(ErrorOf("things: []").find("things: unknown key"), std::string::npos);
  EXPECT_THROW(Catalogue::LoadFile("/nonexistent/catalogue.yaml"), std::runtime_error);
}

}  // namespace
}  // namespace mqa::sim
