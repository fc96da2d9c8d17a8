#include "simulation/dataset/dataset_stats.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "components/common/stats/percentile.h"
#include "simulation/dataset/dataset_format.h"
#include "simulation/oracle/footprint.h"
#include "simulation/questions/answerability.h"
#include "simulation/questions/question_generator.h"

namespace mqa::dataset {
using nlohmann::json;

namespace {

double Quantile(const std::vector<int>& v, double q) {
  return stats::Percentile(std::vector<double>(v.begin(), v.end()), q);
}

json Steps(const std::vector<int>& v) {
  return {{"n", v.size()},
          {"q1", Quantile(v, 0.25)},
          {"median", Quantile(v, 0.5)},
          {"q3", Quantile(v, 0.75)}};
}

struct Loaded {
  Manifest manifest;
  std::vector<json> episodes;
  std::vector<json> scenes;
};

Loaded Load(const std::string& dir) {
  Loaded l;
  l.manifest = ReadManifest(dir);
  if (!l.manifest.complete) {
    throw std::runtime_error(dir + ": the dataset is incomplete (rerun generate to resume)");
  }
  for (const std::string& id : l.manifest.episodes) {
    l.episodes.push_back(ReadJsonFile(dir + "/episodes/" + id + "/episode.json"));
  }
  for (int s = 0; s < l.manifest.config.scenes; ++s) {
    l.scenes.push_back(ReadJsonFile(dir + "/scenes/" + SceneId(s) + ".json"));
  }
  return l;
}

template <typename K, typename V>
std::pair<K, V> Top(const std::map<K, V>& m) {
  std::pair<K, V> best{};
  for (const auto& kv : m) {
    if (kv.second > best.second) best = kv;
  }
  return best;
}

// Frame-0 visibility of the question's reference object: B for SPATIAL_YESNO, A for
// SPATIAL_WHAT ("seen" / "hidden"); "-" for EXIST and COUNT (no reference object).
std::string ReferenceVisibility(const questions::Program& p, const sim::FrameTruth& t0,
                                double threshold) {
  if (p.type != questions::QuestionType::kSpatialYesNo &&
      p.type != questions::QuestionType::kSpatialWhat) {
    return "-";
  }
  const std::string& ref = p.type == questions::QuestionType::kSpatialYesNo ? p.b : p.a;
  const std::vector<int> seen = questions::SeenInFrame(t0, threshold);
  for (const int id : questions::InstancesOf(t0, ref)) {
    if (std::binary_search(seen.begin(), seen.end(), id)) return "seen";
  }
  return "hidden";
}

// Accuracy of always answering the most frequent answer of each group (in-sample: an upper
// bound on what a blind guesser learns from this split).
double MajorityAccuracy(const std::map<std::string, std::map<std::string, int>>& groups) {
  int correct = 0, total = 0;
  for (const auto& [g, m] : groups) {
    correct += Top(m).second;
    for (const auto& kv : m) total += kv.second;
  }
  return total > 0 ? static_cast<double>(correct) / total : 0.0;
}

}  // namespace

json ComputeStats(const std::string& dir, const std::string& train_dir) {
  const Loaded l = Load(dir);
  json s;
  s["split"] = SplitName(l.manifest.config.split);
  s["difficulty"] = DifficultyName(l.manifest.config.difficulty);
  s["scenes"] = l.scenes.size();
  s["episodes"] = l.episodes.size();
  std::map<std::string, int> types;
  std::map<std::string, std::map<std::string, int>> answers;
  std::map<std::string, std::vector<int>> steps;
  std::vector<int> all_steps;
  int answerable = 0;
  int pushes_total = 0, pushes_moved = 0, pushes_refused = 0;
  std::map<std::string, int> needing_push;  // episodes with >= 1 push, per type
  for (const json& e : l.episodes) {
    for (const json& a : e.at("actions")) {
      if (a.value("stop", false)) continue;
      ++pushes_total;
      pushes_moved += a.value("occluder_moved", false);
      pushes_refused += !a.value("accepted", true);
    }
    const std::string type = e.at("question").at("type").get<std::string>();
    ++types[type];
    ++answers[type][e.at("question").at("answer").get<std::string>()];
    const int pushes = e.at("oracle").at("pushes").get<int>();
    steps[type].push_back(pushes);
    if (pushes > 0) ++needing_push[type];
    all_steps.push_back(pushes);
    answerable += e.at("oracle").at("answerable").get<bool>();
  }
  // The answerability rule of this build (answerability.h), recomputed from the recorded frames'
  // truth, so a version-1 dataset is scored under the version-2 rule too; the frame-0 blind
  // baselines.
  {
    struct PerType {
      int n = 0, answerable = 0, at0 = 0, answerable_v1 = 0;
      std::map<std::string, std::map<std::string, int>> majority, by_visibility;
    };
    std::map<std::string, PerType> per;
    std::map<std::string, int> negative_kinds;  // SPATIAL_YESNO "no": absent, apart, ...
    // Evidence depth at frame 0 (EvidenceLayersAbove, recomputed) -> (episodes, answerable).
    std::map<int, std::pair<int, int>> by_layers;
    const double threshold = l.manifest.config.seen_threshold;
    for (const json& e : l.episodes) {
      const questions::Question q = QuestionFromJson(e.at("question"));
      const std::string type(questions::TypeName(q.program.type));
      PerType& pt = per[type];
      questions::SeenHistory seen(threshold);
      sim::FrameTruth t0;
      bool at0 = false;
      const json& frames = e.at("frames");
      for (size_t k = 0; k < frames.size(); ++k) {
        const sim::FrameTruth t = FrameTruthFromJson(frames[k].at("truth"));
        if (k == 0) t0 = t;
        seen.Add(t);
        if (k == 0) at0 = questions::IsAnswerable(q.program, t0, seen);
      }
      ++pt.n;
      pt.at0 += at0;
      const bool answerable_end = questions::IsAnswerable(q.program, t0, seen);
      pt.answerable += answerable_end;
      auto& layer = by_layers[questions::EvidenceLayersAbove(q.program, t0, threshold)];
      ++layer.first;
      layer.second += answerable_end;
      pt.answerable_v1 += questions::IsAnswerableSeenOnly(q.program, t0, seen);
      ++pt.majority[type][q.answer];
      const std::string kind = questions::SpatialNegativeKind(q.program, t0);
      if (!kind.empty()) ++negative_kinds[kind];
      ++pt.by_visibility[ReferenceVisibility(q.program, t0, threshold)][q.answer];
    }
    json strict = json::object(), blind = json::object();
    int n = 0, answerable_all = 0, at0_all = 0, v1_all = 0;
    std::map<std::string, std::map<std::string, int>> all_major, all_vis;
    for (const auto& [type, pt] : per) {
      strict[type] = {{"n", pt.n},
                      {"answerable", static_cast<double>(pt.answerable) / pt.n},
                      {"answerable_v1_rule", static_cast<double>(pt.answerable_v1) / pt.n},
                      {"answerable_at_frame0", static_cast<double>(pt.at0) / pt.n},
                      {"needs_manipulation", 1.0 - static_cast<double>(pt.at0) / pt.n}};
      json vis = json::object();
      for (const auto& [v, m] : pt.by_visibility) {
        int tot = 0;
        for (const auto& kv : m) tot += kv.second;
        vis[v] = {{"n", tot},
                  {"majority", Top(m).first},
                  {"share", static_cast<double>(Top(m).second) / tot}};
        for (const auto& kv : m) all_vis[type + "|" + v][kv.first] += kv.second;
      }
      blind[type] = {{"answers", pt.majority.begin()->second.size()},
                     {"type_majority", MajorityAccuracy(pt.majority)},
                     {"majority_given_frame0_visibility", MajorityAccuracy(pt.by_visibility)},
                     {"by_reference_visibility", vis}};
      for (const auto& kv : pt.majority.begin()->second) all_major[type][kv.first] += kv.second;
      n += pt.n;
      answerable_all += pt.answerable;
      at0_all += pt.at0;
      v1_all += pt.answerable_v1;
    }
    if (n > 0) {
      strict["all"] = {{"n", n},
                       {"answerable", static_cast<double>(answerable_all) / n},
                       {"answerable_v1_rule", static_cast<double>(v1_all) / n},
                       {"answerable_at_frame0", static_cast<double>(at0_all) / n},
                       {"needs_manipulation", 1.0 - static_cast<double>(at0_all) / n}};
      blind["all"] = {{"type_majority", MajorityAccuracy(all_major)},
                      {"majority_given_frame0_visibility", MajorityAccuracy(all_vis)}};
    }
    s["format_version"] = l.manifest.version;
    s["answerability"] = strict;
    s["blind_frame0"] = blind;
    s["spatial_yesno_negative_kinds"] = negative_kinds;
    json layers = json::object();
    for (const auto& [k, v] : by_layers) {
      layers[std::to_string(k)] = {{"n", v.first},
                                   {"answerable", static_cast<double>(v.second) / v.first}};
    }
    s["answerable_by_evidence_layers_above"] = layers;
  }
  s["question_types"] = types;
  s["answers"] = answers;
  s["oracle_answerable_fraction"] =
      l.episodes.empty() ? 0.0 : static_cast<double>(answerable) / l.episodes.size();
  json st = {{"all", Steps(all_steps)}};
  for (const auto& [t, v] : steps) st[t] = Steps(v);
  s["oracle_pushes"] = st;
  s["oracle_push_outcomes"] = {
      {"pushes", pushes_total}, {"occluder_moved", pushes_moved}, {"refused", pushes_refused}};
  s["episodes_with_pushes"] = needing_push;
  std::map<int, int> objects;
  std::vector<int> bins(10, 0);
  for (const json& sc : l.scenes) {
    ++objects[sc.at("objects").get<int>()];
    for (const double f : sc.at("visible_fractions").get<std::vector<double>>()) {
      ++bins[static_cast<size_t>(std::clamp(static_cast<int>(f * 10), 0, 9))];
    }
  }
  json obj = json::object();
  for (const auto& [n, c] : objects) obj[std::to_string(n)] = c;
  s["objects_per_scene"] = obj;
  s["visible_fraction_hist_10bins"] = bins;
  // Normalized answer entropy per type (1 = uniform over the answers seen).
  json entropy;
  for (const auto& [t, m] : answers) {
    double h = 0, n = 0;
    for (const auto& kv : m) n += kv.second;
    for (const auto& kv : m) h -= kv.second / n * std::log(kv.second / n);
    entropy[t] = m.size() > 1 ? h / std::log(static_cast<double>(m.size())) : 0.0;
  }
  s["answer_entropy_normalized"] = entropy;
  if (!train_dir.empty()) {
    const Loaded train = Load(train_dir);
    std::map<std::string, std::map<std::string, int>> by_program, by_type;
    for (const json& e : train.episodes) {
      const json& q = e.at("question");
      ++by_program[q.at("program").get<std::string>()][q.at("answer").get<std::string>()];
      ++by_type[q.at("type").get<std::string>()][q.at("answer").get<std::string>()];
    }
    std::map<std::string, std::pair<int, int>> score;  // type -> (correct, total)
    int correct = 0;
    for (const json& e : l.episodes) {
      const json& q = e.at("question");
      const std::string program = q.at("program").get<std::string>();
      const std::string type = q.at("type").get<std::string>();
      std::string guess;
      if (by_program.count(program)) {
        guess = Top(by_program[program]).first;
      } else if (by_type.count(type)) {
        guess = Top(by_type[type]).first;
      }
      const bool ok = guess == q.at("answer").get<std::string>();
      correct += ok;
      ++score[type].second;
      score[type].first += ok;
    }
    json b = {
        {"train", train_dir},
        {"accuracy", l.episodes.empty() ? 0.0 : static_cast<double>(correct) / l.episodes.size()}};
    for (const auto& [t, cs] : score)
      b["accuracy_" + t] = static_cast<double>(cs.first) / cs.second;
    s["blind_baseline"] = b;
  }
  return s;
}

std::string FormatStats(const json& s) {
  std::ostringstream out;
  out << "split " << s["split"].get<std::string>() << ", difficulty "
      << s["difficulty"].get<std::string>() << ": " << s["scenes"] << " scenes, " << s["episodes"]
      << " episodes\n";
  out << "question types:";
  for (const auto& [t, n] : s["question_types"].items()) out << " " << t << "=" << n;
  out << "\nanswers:\n";
  for (const auto& [t, m] : s["answers"].items()) {
    out << "  " << t << " (entropy " << s["answer_entropy_normalized"].value(t, 0.0) << "):";
    for (const auto& [a, n] : m.items()) out << " " << a << "=" << n;
    out << "\n";
  }
  out << "objects per scene:";
  for (const auto& [n, c] : s["objects_per_scene"].items()) out << " " << n << ":" << c;
  out << "\nvisible fraction (10 bins, frame 0): " << s["visible_fraction_hist_10bins"].dump()
      << "\n";
  out << "oracle pushes (q1/median/q3):\n";
  for (const auto& [t, v] : s["oracle_pushes"].items()) {
    out << "  " << t << ": " << v["q1"] << " / " << v["median"] << " / " << v["q3"]
        << " (n=" << v["n"] << ")\n";
  }
  out << "oracle answerable: " << s["oracle_answerable_fraction"] << "\n";
  out << "oracle push outcomes: " << s["oracle_push_outcomes"].dump() << "\n";
  out << "episodes with pushes: " << s["episodes_with_pushes"].dump() << "\n";
  if (s.contains("answerability")) {
    out << "answerable under the rule of this build (recomputed from the frames):\n";
    for (const auto& [t, v] : s["answerability"].items()) {
      out << "  " << t << ": end " << v["answerable"] << ", frame 0 " << v["answerable_at_frame0"]
          << ", needs manipulation " << v["needs_manipulation"] << ", v1 rule "
          << v["answerable_v1_rule"] << " (n=" << v["n"] << ")\n";
    }
  }
  if (s.contains("answerable_by_evidence_layers_above")) {
    out << "answerable at the end by evidence layers above at frame 0:";
    for (const auto& [k, v] : s["answerable_by_evidence_layers_above"].items()) {
      out << " " << k << ": " << v["answerable"] << " (n=" << v["n"] << ")";
    }
    out << "\n";
  }
  if (s.contains("blind_frame0")) {
    out << "blind baselines (in-sample majority answer):\n";
    for (const auto& [t, v] : s["blind_frame0"].items()) {
      out << "  " << t << ": type majority " << v["type_majority"]
          << ", given frame-0 reference visibility " << v["majority_given_frame0_visibility"];
      if (v.contains("by_reference_visibility")) out << " " << v["by_reference_visibility"].dump();
      out << "\n";
    }
  }
  if (s.contains("spatial_yesno_negative_kinds")) {
    out << "SPATIAL_YESNO negatives by kind: " << s["spatial_yesno_negative_kinds"].dump() << "\n";
  }
  if (s.contains("blind_baseline")) out << "blind baseline: " << s["blind_baseline"].dump() << "\n";
  return out.str();
}

void ShowEpisode(const std::string& dir, const std::string& id, const std::string& out_png) {
  const std::string edir = dir + "/episodes/" + id;
  const json e = ReadJsonFile(edir + "/episode.json");
  const json& frames = e.at("frames");
  const json& actions = e.at("actions");
  constexpr int kScale = 2;
  const int n = static_cast<int>(frames.size());
  cv::Mat strip(oracle::kImagePx * kScale + 40, n * (oracle::kImagePx * kScale + 8), CV_8UC3,
                cv::Scalar(255, 255, 255));
  for (int k = 0; k < n; ++k) {
    cv::Mat img =
        cv::imread(edir + "/" + frames[static_cast<size_t>(k)].at("rgb").get<std::string>());
    if (img.empty()) throw std::runtime_error("cannot read a frame of episode '" + id + "'");
    cv::resize(img, img, {}, kScale, kScale, cv::INTER_NEAREST);
    if (k < static_cast<int>(actions.size()) &&
        !actions[static_cast<size_t>(k)].at("stop").get<bool>()) {
      const json& a = actions[static_cast<size_t>(k)];
      const Eigen::Vector2d p0(8.0 * a.at("grid_x").get<int>() + 4,
                               8.0 * a.at("grid_y").get<int>() + 4);
      const Eigen::Vector2d p1 =
          p0 + oracle::kPushPx * oracle::DirectionPx(a.at("direction").get<int>());
      cv::arrowedLine(
          img, cv::Point(static_cast<int>(p0.x() * kScale), static_cast<int>(p0.y() * kScale)),
          cv::Point(static_cast<int>(p1.x() * kScale), static_cast<int>(p1.y() * kScale)),
          cv::Scalar(0, 0, 255), 3, cv::LINE_AA, 0, 0.2);
    }
    img.copyTo(strip(cv::Rect(k * (img.cols + 8), 40, img.cols, img.rows)));
    cv::putText(strip, "step " + std::to_string(k), {k * (img.cols + 8) + 4, 28},
                cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(0, 0, 0), 2);
  }
  cv::Mat out(strip.rows + 40, strip.cols, CV_8UC3, cv::Scalar(255, 255, 255));
  strip.copyTo(out(cv::Rect(0, 0, strip.cols, strip.rows)));
  const json& q = e.at("question");
  cv::putText(out, q.at("text").get<std::string>() + "  ->  " + q.at("answer").get<std::string>(),
              {4, strip.rows + 28}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1);
  if (!cv::imwrite(out_png, out)) throw std::runtime_error("cannot write '" + out_png + "'");
}

}  // namespace mqa::dataset
