#include "simulation/dataset/dataset_format.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "components/common/demand.h"
#include "components/common/random/random.h"

namespace mqa::dataset {

using nlohmann::json;

std::string_view SplitName(Split s) {
  switch (s) {
    case Split::kTrain:
      return "train";
    case Split::kVal:
      return "val";
    case Split::kTest:
      return "test";
  }
  return "train";
}

Split ParseSplit(std::string_view name) {
  for (const Split s : {Split::kTrain, Split::kVal, Split::kTest}) {
    if (SplitName(s) == name) return s;
  }
  throw std::invalid_argument("--split: unknown value '" + std::string(name) +
                              "' (expected train, val or test)");
}

uint64_t SceneSeed(Split split, uint64_t base_seed, uint64_t index) {
  MQA_DEMAND(base_seed <= kMaxBaseSeed);
  MQA_DEMAND(index < (1ULL << 38));
  return SplitMix64((base_seed << 40) | (index << 2) | static_cast<uint64_t>(split));
}

std::string SceneId(int scene_index) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "s%06d", scene_index);
  return buf;
}

std::string EpisodeId(int scene_index, int question_index) {
  return SceneId(scene_index) + "_q" + std::to_string(question_index);
}

json ToJson(const Manifest& m) {
  const GenerateConfig& c = m.config;
  return json{{"format", "mqa-dataset"},
              {"version", kFormatVersion},
              {"split", SplitName(c.split)},
              {"difficulty", DifficultyName(c.difficulty)},
              {"scenes", c.scenes},
              {"questions_per_scene", c.questions_per_scene},
              {"seed", c.seed},
              {"max_steps", c.max_steps},
              {"oracle_trials", c.oracle_trials},
              {"seen_threshold", c.seen_threshold},
              {"max_layers_above", c.max_layers_above},
              {"backend", c.backend},
              {"templates_fingerprint", c.templates_fingerprint},
              {"catalogue_fingerprint", c.catalogue_fingerprint},
              {"block_scenes", c.block_scenes},
              {"complete", m.complete},
              {"episodes", m.episodes}};
}

namespace {
template <typename T>
T Field(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key)) {
    throw std::runtime_error(std::string("manifest: missing field '") + key + "'");
  }
  try {
    return j.at(key).get<T>();
  } catch (const json::exception&) {
    throw std::runtime_error(std::string("manifest: field '") + key + "' has the wrong type");
  }
}
}  // namespace

Manifest ManifestFromJson(const json& j) {
  if (Field<std::string>(j, "format") != "mqa-dataset") {
    throw std::runtime_error("manifest: field 'format' is not 'mqa-dataset'");
  }
  const int version = Field<int>(j, "version");
  if (version < kOldestReadableVersion || version > kFormatVersion) {
    throw std::runtime_error("manifest: field 'version' is " + std::to_string(version) +
                             ", this build reads " + std::to_string(kOldestReadableVersion) + ".." +
                             std::to_string(kFormatVersion));
  }
  Manifest m;
  m.version = version;
  GenerateConfig& c = m.config;
  try {
    c.split = ParseSplit(Field<std::string>(j, "split"));
    c.difficulty = ParseDifficulty(Field<std::string>(j, "difficulty"));
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("manifest: ") + e.what());
  }
  c.scenes = Field<int>(j, "scenes");
  c.questions_per_scene = Field<int>(j, "questions_per_scene");
  c.seed = Field<uint64_t>(j, "seed");
  c.max_steps = Field<int>(j, "max_steps");
  if (version >= 4) c.oracle_trials = Field<int>(j, "oracle_trials");
  c.seen_threshold = Field<double>(j, "seen_threshold");
  c.max_layers_above = version >= 5 ? Field<int>(j, "max_layers_above") : -1;
  c.backend = Field<std::string>(j, "backend");
  c.templates_fingerprint = Field<std::string>(j, "templates_fingerprint");
  if (version >= 4) c.catalogue_fingerprint = Field<std::string>(j, "catalogue_fingerprint");
  c.block_scenes = Field<int>(j, "block_scenes");
  m.complete = Field<bool>(j, "complete");
  m.episodes = Field<std::vector<std::string>>(j, "episodes");
  if (c.scenes < 0 || c.questions_per_scene < 0 || c.block_scenes < 1 || c.oracle_trials < 0) {
    throw std::runtime_error(
        "manifest: field 'scenes', 'questions_per_scene' or 'block_scenes' out of range");
  }
  return m;
}

json ReadJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error("corrupt JSON in '" + path + "': " + e.what());
  }
}

Manifest ReadManifest(const std::string& dir) {
  const std::string path = dir + "/manifest.json";
  try {
    return ManifestFromJson(ReadJsonFile(path));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

std::string ConfigDifference(const GenerateConfig& a, const GenerateConfig& b) {
  if (a.split != b.split) return "split";
  if (a.difficulty != b.difficulty) return "difficulty";
  if (a.scenes != b.scenes) return "scenes";
  if (a.questions_per_scene != b.questions_per_scene) return "questions_per_scene";
  if (a.seed != b.seed) return "seed";
  if (a.max_steps != b.max_steps) return "max_steps";
  if (a.oracle_trials != b.oracle_trials) return "oracle_trials";
  if (a.seen_threshold != b.seen_threshold) return "seen_threshold";
  if (a.max_layers_above != b.max_layers_above) return "max_layers_above";
  if (a.backend != b.backend) return "backend";
  if (a.templates_fingerprint != b.templates_fingerprint) return "templates_fingerprint";
  if (a.catalogue_fingerprint != b.catalogue_fingerprint) return "catalogue_fingerprint";
  if (a.block_scenes != b.block_scenes) return "block_scenes";
  return "";
}

json ToJson(const sim::FrameTruth& t) { return sim::FrameTruthToJson(t); }

json ToJson(const questions::Question& q) {
  json args = json::array({q.program.a});
  if (!q.program.b.empty()) args.push_back(q.program.b);
  json j = {{"type", questions::TypeName(q.program.type)},
            {"args", args},
            {"program", q.program.Key()},
            {"template_id", q.template_id},
            {"phrasing", q.phrasing},
            {"text", q.text},
            {"answer", q.answer}};
  if (!q.reference_at_frame0.empty()) j["reference_at_frame0"] = q.reference_at_frame0;    // v2
  if (q.evidence_layers_above >= 0) j["evidence_layers_above"] = q.evidence_layers_above;  // v5
  return j;
}

json ToJson(const questions::FrameObservations& f) {
  json relations = json::array(), undersides = json::array(), tops = json::array();
  for (const questions::ObservedRelation& r : f.relations) {
    relations.push_back({r.lower, r.upper, questions::ObservedHowName(r.how)});
  }
  for (const questions::ObservedContent& c : f.undersides) {
    undersides.push_back({c.object, c.ids, questions::ObservedHowName(c.how)});
  }
  for (const questions::ObservedContent& c : f.tops) tops.push_back({c.object, c.ids});
  return {{"relations", relations}, {"undersides", undersides}, {"tops", tops}};
}

questions::Question QuestionFromJson(const json& j) {
  questions::Question q;
  q.program.type = questions::ParseTypeName(j.at("type").get<std::string>());
  const auto args = j.at("args").get<std::vector<std::string>>();
  if (args.empty() || args.size() > 2) throw std::runtime_error("question: bad 'args'");
  q.program.a = args[0];
  if (args.size() == 2) q.program.b = args[1];
  q.template_id = j.at("template_id").get<std::string>();
  q.phrasing = j.at("phrasing").get<int>();
  q.text = j.at("text").get<std::string>();
  q.answer = j.at("answer").get<std::string>();
  q.reference_at_frame0 = j.value("reference_at_frame0", std::string());
  q.evidence_layers_above = j.value("evidence_layers_above", -1);
  return q;
}

void WriteJsonFileAtomic(const std::string& path, const json& j) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write '" + tmp + "'");
    out << j.dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot write '" + tmp + "'");
  }
  std::filesystem::rename(tmp, path);
}

cv::Mat DepthToMillimetres(const cv::Mat& depth_m) {
  cv::Mat mm(depth_m.size(), CV_16UC1);
  for (int v = 0; v < depth_m.rows; ++v) {
    for (int u = 0; u < depth_m.cols; ++u) {
      const double d = depth_m.at<float>(v, u) * 1000.0 + 0.5;
      mm.at<uint16_t>(v, u) = static_cast<uint16_t>(d <= 0.5 ? 0 : (d > 65535 ? 65535 : d));
    }
  }
  return mm;
}

cv::Mat DepthFromMillimetres(const cv::Mat& depth_mm) {
  cv::Mat m;
  depth_mm.convertTo(m, CV_32FC1, 1e-3);
  return m;
}

}  // namespace mqa::dataset
