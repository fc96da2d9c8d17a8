#include "components/common/config/config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// Issue 8: each of these used to start the component on its defaults.
TEST(ConfigTest, EmptyFileDirectoryAndDuplicateKeyAreRefused) {
  const std::string empty = WriteTemp("empty.yaml", "");
  EXPECT_EQ(ErrorOf([&] { ConfigReader::LoadFile(empty); }),
            empty + ":1: configuration file is empty (expected a mapping of keys)");
  const std::string comments = WriteTemp("comments.yaml", "# sim:\n#   noise_seed: 3\n");
  EXPECT_EQ(ErrorOf([&] { ConfigReader::LoadFile(comments); }),
            comments + ":1: configuration file is empty (expected a mapping of keys)");
  const std::string dir = ::testing::TempDir() + "/config_dir.yaml";
  std::filesystem::create_directories(dir);
  EXPECT_EQ(ErrorOf([&] { ConfigReader::LoadFile(dir); }),
            dir + ": is a directory, not a configuration file");
  const std::string dup =
      WriteTemp("dup.yaml", "sim:\n  noise_seed: 1\n  rgb_noise_stddev: 2\n  noise_seed: 3\n");
  EXPECT_EQ(ErrorOf([&] { ConfigReader::LoadFile(dup); }),
            dup + ":4: key 'sim.noise_seed': duplicate key (first at line 2)");
  EXPECT_EQ(ErrorOf([] { ConfigReader::Parse("a: 1\nb: 2\na: 3\n", "top.yaml"); }),
            "top.yaml:3: key 'a': duplicate key (first at line 1)");
  EXPECT_EQ(ErrorOf([] { ConfigReader::Parse("items:\n  - {x: 1, x: 2}\n", "list.yaml"); }),
            "list.yaml:2: key 'items[0].x': duplicate key (first at line 2)");
  // The same keys in different mappings are fine, and a good file still loads.
  const std::string good = WriteTemp("good.yaml", "a:\n  x: 1\nb:\n  x: 2\n");
  auto r = ConfigReader::LoadFile(good);
  EXPECT_EQ(r.Child("a").GetInt("x"), 1);
  EXPECT_EQ(r.Child("b").GetInt("x"), 2);
  // Parse of empty text (the in-memory defaults) still reads as an empty mapping.
  EXPECT_NO_THROW(ConfigReader::Parse("", "(defaults)").Finish());
}

}  // namespace
}  // namespace mqa
