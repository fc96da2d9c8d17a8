#include "components/common/config/config.h"

#include <gtest/gtest.h>

namespace mqa {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigTest, ReadsValuesAndDefaults) {
  auto r = ConfigReader::Parse("rate_hz: 30\nname: sim\ncamera:\n  width: 224\nflags: [a, b]\n",
                               "sim.yaml");
  EXPECT_DOUBLE_EQ(r.GetDouble("rate_hz"), 30.0);
  EXPECT_EQ(r.GetString("name"), "sim");
  EXPECT_EQ(r.GetInt("missing", 7), 7);
  auto cam = r.Child("camera");
  EXPECT_EQ(cam.GetInt("width", {}, 1), 224);
  cam.Finish();
  EXPECT_EQ(r.GetStringList("flags"), (std::vector<std::string>{"a", "b"}));
  EXPECT_NO_THROW(r.Finish());
}

TEST(ConfigTest, ErrorsNameFileLineAndKey) {
  auto r = ConfigReader::Parse("a: 1\ncamera:\n  width: wide\n", "sim.yaml");
  auto cam = r.Child("camera");
  const std::string e = ErrorOf([&] { cam.GetInt("width"); });
  EXPECT_NE(e.find("sim.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("camera.width"), std::string::npos) << e;
}

TEST(ConfigTest, UnknownKeyIsAnError) {
  auto r = ConfigReader::Parse("rate_hz: 30\nrat_hz: 3\n", "x.yaml");
  r.GetDouble("rate_hz");
  const std::string e = ErrorOf([&] { r.Finish(); });
  EXPECT_NE(e.find("x.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("'rat_hz': unknown key"), std::string::npos) << e;
}

TEST(ConfigTest, RangeChoiceMissingMalformed) {
  auto r = ConfigReader::Parse("n: -3\nmode: fast\n", "c.yaml");
  EXPECT_NE(ErrorOf([&] { r.GetInt("n", {}, 0); }).find("'n'"), std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              r.GetChoice("mode", {"easy", "hard"});
            }).find("easy|hard"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { r.GetString("absent"); }).find("required"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ConfigReader::Parse("a: [1, 2\nb: 3\n", "bad.yaml"); }).find("bad.yaml:"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ConfigReader::LoadFile("/nonexistent.yaml"); }).find("cannot open"),
            std::string::npos);
  auto list = ConfigReader::Parse("items:\n  - {x: 1}\n  - 5\n", "l.yaml");
  EXPECT_NE(ErrorOf([&] { list.ChildList("items"); }).find("items[1]"), std::string::npos);
}

}  // namespace
}  // namespace mqa
