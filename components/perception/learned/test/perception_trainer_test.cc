// Training of the segmenter on synthetic RGB-D frames (seconds): the loss falls,
// the tiny model finds the objects of its own data far better than chance, the
// same seed and thread count give the same weights, a killed run resumes, and
// bad input or a bad model file gives clear errors. Also the learned detector on
// the trained model (shape and content of its detections) and its input checks.
#include "components/perception/learned/perception_trainer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <utility>

#include "components/common/random/random.h"
#include "components/perception/learned/learned_detector.h"
#include "components/perception/learned/segmenter.h"
#include "components/perception/learned/segmenter_io.h"
#include "components/perception/learned/segmenter_net.h"

namespace mqa::perception {
namespace {

namespace fs = std::filesystem;

// 64 x 64 frames with 2-3 objects: red squares ("block") and blue disks ("puck"),
// 3-4 cm above a grey floor 0.8 m away.
std::vector<LabelledFrame> SyntheticFrames(int count, uint64_t seed) {
  std::vector<LabelledFrame> frames;
  Rng rng(seed);
  for (int k = 0; k < count; ++k) {
    LabelledFrame f;
    f.dataset = "synthetic";
    f.episode_id = "e" + std::to_string(k);
    f.scene_index = k;
    f.rgb = cv::Mat(64, 64, CV_8UC3, cv::Scalar(120, 120, 120));
    f.depth = cv::Mat(64, 64, CV_32FC1, cv::Scalar(0.8));
    f.ids = cv::Mat(64, 64, CV_16UC1, cv::Scalar(0));
    const int n = static_cast<int>(rng.UniformInt(2, 3));
    for (int i = 0; i < n; ++i) {
      const int id = i + 1;
      const int cu = static_cast<int>(rng.UniformInt(12, 52)),
                cv_ = static_cast<int>(rng.UniformInt(12, 52));
      const bool square = rng.Bernoulli(0.5);
      const float z = static_cast<float>(0.8 - rng.Uniform(0.03, 0.04));
      if (square) {
        const cv::Rect r(cu - 6, cv_ - 6, 12, 12);
        f.rgb(r).setTo(cv::Scalar(210, 40, 40));
        f.depth(r).setTo(z);
        f.ids(r).setTo(id);
      } else {
        cv::circle(f.rgb, {cu, cv_}, 7, cv::Scalar(40, 60, 210), cv::FILLED);
        cv::circle(f.depth, {cu, cv_}, 7, cv::Scalar(z), cv::FILLED);
        cv::circle(f.ids, {cu, cv_}, 7, cv::Scalar(id), cv::FILLED);
      }
      f.objects.push_back({id, square ? "block" : "puck", 1.0});
    }
    frames.push_back(std::move(f));
  }
  return frames;
}

PerceptionTrainOptions TinyOptions(const std::string& out) {
  PerceptionTrainOptions o;
  o.out = out;
  o.seed = 3;
  o.epochs = 2;
  o.threads = 1;
  o.batch = 4;
  o.base_channels = 4;
  o.val_fraction = 0.25;
  o.resume = false;
  o.log_every_batches = 0;
  return o;
}

std::string TempPath(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / "perception_trainer_test";
  fs::create_directories(dir);
  return (dir / name).string();
}

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(PerceptionTrainer, LossFallsAndTheModelFindsItsObjects) {
  const std::vector<LabelledFrame> frames = SyntheticFrames(24, 1);
  PerceptionTrainOptions o = TinyOptions(TempPath("learns.pt"));
  o.epochs = 12;
  o.base_channels = 6;
  std::ostringstream log;
  const PerceptionTrainReport r = TrainPerception(frames, o, log);
  ASSERT_EQ(r.history.size(), 12u);
  EXPECT_EQ(r.categories, (std::vector<std::string>{"block", "puck"}));
  EXPECT_LT(r.history.back().train_loss, 0.5 * r.history.front().train_loss) << log.str();

  // The best model, as the detector uses it, on its own training frames: most
  // objects found with the right category (chance: no instances at all).
  LearnedDetector detector(o.out);
  EXPECT_EQ(detector.input_size(), (ImageSize{64, 64}));
  int objects = 0, found = 0;
  for (const LabelledFrame& f : frames) {
    RgbdFrame frame;
    frame.episode_id = f.episode_id;
    frame.step = 2;
    frame.color_width = frame.color_height = 64;
    frame.rgb.assign(f.rgb.datastart, f.rgb.dataend);
    frame.depth.width = frame.depth.height = 64;
    frame.depth.data.assign(reinterpret_cast<const float*>(f.depth.datastart),
                            reinterpret_cast<const float*>(f.depth.dataend));
    const graph::FrameDetections d = detector.Detect(frame);
    EXPECT_EQ(d.episode_id, f.episode_id);
    EXPECT_EQ(d.step, 2);
    for (const ObjectLabel& ob : f.objects) {
      ++objects;
      for (const graph::Detection& det : d.detections) {
        // Same category, and the object's pixel at its centre is in the mask.
        int inter = 0, area = 0;
        for (int v = 0; v < 64; ++v)
          for (int u = 0; u < 64; ++u) {
            const bool t = f.ids.at<uint16_t>(v, u) == ob.id;
            area += t;
            inter += t && det.mask.At(u, v);
          }
        if (det.category == ob.category && inter > area / 2) {
          ++found;
          break;
        }
      }
    }
  }
  EXPECT_GT(found, objects * 6 / 10) << found << " of " << objects << "\n" << log.str();
}

TEST(PerceptionTrainer, SameSeedSameThreadsSameWeights) {
  const std::vector<LabelledFrame> frames = SyntheticFrames(8, 2);
  const PerceptionTrainOptions a = TinyOptions(TempPath("det_a.pt"));
  PerceptionTrainOptions b = a;
  b.out = TempPath("det_b.pt");
  std::ostringstream log;
  TrainPerception(frames, a, log);
  TrainPerception(frames, b, log);
  EXPECT_EQ(Bytes(a.out + ".ckpt/model.pt").size(), Bytes(b.out + ".ckpt/model.pt").size());
  // Compare the weights through the loader (archive bytes embed the file name).
  SegmenterMaps ma, mb;
  auto sa = Segmenter::Load(a.out + ".ckpt/model.pt");
  auto sb = Segmenter::Load(b.out + ".ckpt/model.pt");
  const LabelledFrame& f = frames[0];
  sa->Run(f.rgb.ptr<uint8_t>(), f.depth.ptr<float>(), ma);
  sb->Run(f.rgb.ptr<uint8_t>(), f.depth.ptr<float>(), mb);
  EXPECT_EQ(ma.centre, mb.centre);
  EXPECT_EQ(ma.offset_u, mb.offset_u);
  EXPECT_EQ(ma.semantic, mb.semantic);
  // Another seed gives other weights.
  PerceptionTrainOptions c = a;
  c.out = TempPath("det_c.pt");
  c.seed = 4;
  TrainPerception(frames, c, log);
  SegmenterMaps mc;
  Segmenter::Load(c.out + ".ckpt/model.pt")->Run(f.rgb.ptr<uint8_t>(), f.depth.ptr<float>(), mc);
  EXPECT_NE(ma.centre, mc.centre);
}

// Trains the tiny options and a copy changed by `change` from the same seed on the same frames,
// and runs both models on the first frame.
struct PlainAndChanged {
  PerceptionTrainReport plain_report, changed_report;
  SegmenterMaps plain_maps, changed_maps;
};
template <typename Change>
PlainAndChanged TrainPlainAndChanged(const std::string& name, Change change) {
  const std::vector<LabelledFrame> frames = SyntheticFrames(8, 2);
  const PerceptionTrainOptions plain = TinyOptions(TempPath(name + "_plain.pt"));
  PerceptionTrainOptions changed = plain;
  changed.out = TempPath(name + "_changed.pt");
  change(changed);
  std::ostringstream log;
  PlainAndChanged r;
  r.plain_report = TrainPerception(frames, plain, log);
  r.changed_report = TrainPerception(frames, changed, log);
  const LabelledFrame& f = frames[0];
  Segmenter::Load(plain.out + ".ckpt/model.pt")
      ->Run(f.rgb.ptr<uint8_t>(), f.depth.ptr<float>(), r.plain_maps);
  Segmenter::Load(changed.out + ".ckpt/model.pt")
      ->Run(f.rgb.ptr<uint8_t>(), f.depth.ptr<float>(), r.changed_maps);
  return r;
}

// Weighing small instances more changes the centre and offset losses, so the same seed learns
// other weights; the option's default (1) is the plain loss (the test above).
TEST(PerceptionTrainer, TheSmallInstanceWeightChangesWhatIsLearned) {
  const PlainAndChanged r = TrainPlainAndChanged(
      "instance", [](PerceptionTrainOptions& o) { o.small_instance_weight = 3; });
  EXPECT_NE(r.plain_report.history.front().train_loss, r.changed_report.history.front().train_loss);
  EXPECT_NE(r.plain_maps.centre, r.changed_maps.centre);
  EXPECT_EQ(r.plain_maps.semantic.size(), r.changed_maps.semantic.size());
}

// Weighing small instances' pixels more in the semantic cross-entropy: the weights are >= 1, so
// the first epoch's loss is higher than the plain one from the same start, and the semantics
// learned differ.
TEST(PerceptionTrainer, TheSmallSemanticWeightChangesWhatIsLearned) {
  const PlainAndChanged r = TrainPlainAndChanged(
      "semantic", [](PerceptionTrainOptions& o) { o.small_semantic_weight = 3; });
  EXPECT_GT(r.changed_report.history.front().train_loss, r.plain_report.history.front().train_loss);
  ASSERT_EQ(r.plain_maps.semantic_score.size(), r.changed_maps.semantic_score.size());
  EXPECT_NE(r.plain_maps.semantic_score, r.changed_maps.semantic_score);
}

TEST(PerceptionTrainer, AStoppedRunResumesFromItsCheckpoint) {
  const std::vector<LabelledFrame> frames = SyntheticFrames(8, 5);
  PerceptionTrainOptions o = TinyOptions(TempPath("resume.pt"));
  o.resume = true;
  o.epochs = 1;
  std::ostringstream log;
  fs::remove_all(o.out + ".ckpt");
  TrainPerception(frames, o, log);
  // The same options with more epochs would not match the fingerprint; a rerun of
  // the finished run resumes after its last epoch and trains nothing more.
  const PerceptionTrainReport again = TrainPerception(frames, o, log);
  EXPECT_TRUE(again.resumed);
  EXPECT_EQ(again.history.size(), 1u);
  EXPECT_NE(log.str().find("resuming from"), std::string::npos);
}

TEST(PerceptionTrainer, AWarmStartContinuesFromTheGivenWeights) {
  const std::vector<LabelledFrame> frames = SyntheticFrames(8, 7);
  std::ostringstream log;
  PerceptionTrainOptions first = TinyOptions(TempPath("warm_from.pt"));
  first.epochs = 6;
  const PerceptionTrainReport trained = TrainPerception(frames, first, log);
  // One epoch at a negligible learning rate: from the earlier weights the training loss is
  // where the earlier run ended; from the seeded initialisation it is where that run began.
  PerceptionTrainOptions warm = TinyOptions(TempPath("warm.pt"));
  warm.epochs = 1;
  warm.lr = 1e-7;
  warm.init = first.out + ".ckpt/model.pt";
  const PerceptionTrainReport w = TrainPerception(frames, warm, log);
  EXPECT_NE(log.str().find("starting from the weights of"), std::string::npos);
  PerceptionTrainOptions cold = warm;
  cold.out = TempPath("cold.pt");
  cold.init.clear();
  const PerceptionTrainReport c = TrainPerception(frames, cold, log);
  const double end = trained.history.back().train_loss, begin = trained.history.front().train_loss;
  ASSERT_LT(end, 0.8 * begin) << log.str();
  EXPECT_LT(std::abs(w.history.back().train_loss - end), 0.25 * (begin - end))
      << w.history.back().train_loss << " " << begin << " " << end;
  EXPECT_GT(c.history.back().train_loss, end + 0.5 * (begin - end))
      << c.history.back().train_loss << " " << begin << " " << end;

  // A model of another width, or a file that is not one, is refused naming --init.
  PerceptionTrainOptions wide = warm;
  wide.base_channels = 6;
  try {
    TrainPerception(frames, wide, log);
    ADD_FAILURE() << "another width was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--init"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("base width 4"), std::string::npos) << e.what();
  }
  PerceptionTrainOptions missing = warm;
  missing.init = TempPath("no_such_model.pt");
  EXPECT_THROW(TrainPerception(frames, missing, log), std::invalid_argument);
}

TEST(PerceptionTrainer, TheDeepWidthTravelsWithTheModel) {
  const std::vector<LabelledFrame> frames = SyntheticFrames(8, 7);
  std::ostringstream log;
  PerceptionTrainOptions plain = TinyOptions(TempPath("deep_plain.pt"));
  plain.epochs = 1;
  TrainPerception(frames, plain, log);
  PerceptionTrainOptions deep = plain;
  deep.out = TempPath("deep.pt");
  deep.deep_channels = 24;  // 4 x base is 16
  TrainPerception(frames, deep, log);
  // The file names its width, and the wider stages have more weights than the default's.
  const auto p = Segmenter::Load(plain.out), d = Segmenter::Load(deep.out);
  EXPECT_EQ(p->info().deep_channels, 0);
  EXPECT_EQ(d->info().deep_channels, 24);
  EXPECT_GT(d->info().parameters, p->info().parameters);
  // It runs on a frame like any model.
  SegmenterMaps maps;
  d->Run(frames[0].rgb.ptr<uint8_t>(), frames[0].depth.ptr<float>(), maps);
  EXPECT_EQ(maps.semantic.size(), 64u * 64u);
  // A warm start needs the same deep width.
  PerceptionTrainOptions warm = plain;
  warm.out = TempPath("deep_warm.pt");
  warm.init = deep.out;
  const auto refusal = [&](const PerceptionTrainOptions& o) {
    try {
      TrainPerception(frames, o, log);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string refused = refusal(warm);
  EXPECT_NE(refused.find("deep width 24, --deep-channels gives 16 (4 x base)"), std::string::npos)
      << refused;
  // 4 x base is the default network, spelled 0 in the file.
  PerceptionTrainOptions same = plain;
  same.out = TempPath("deep_same.pt");
  same.deep_channels = 16;
  TrainPerception(frames, same, log);
  EXPECT_EQ(Segmenter::Load(same.out)->info().deep_channels, 0);
  // A checkpoint of another deep width is not resumed.
  PerceptionTrainOptions resumed = deep;
  resumed.resume = true;
  resumed.deep_channels = 32;
  std::ostringstream resume_log;
  TrainPerception(frames, resumed, resume_log);
  EXPECT_NE(resume_log.str().find("of other options"), std::string::npos) << resume_log.str();
  EXPECT_EQ(Segmenter::Load(resumed.out)->info().deep_channels, 32);
  // Metadata that names another width than the weights have is refused when loading.
  SegmenterInfo mismatch = p->info();
  mismatch.deep_channels = 24;
  net::SegmenterNet narrow(2, 4, 3);  // the default 16 at 1/8
  SaveSegmenterModel(narrow, mismatch, TempPath("deep_mismatch.pt"));
  try {
    Segmenter::Load(TempPath("deep_mismatch.pt"));
    ADD_FAILURE() << "metadata of another deep width was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("deep_channels"), std::string::npos) << e.what();
  }
  PerceptionTrainOptions bad = plain;
  bad.deep_channels = -1;
  EXPECT_NE(refusal(bad).find("--deep-channels"), std::string::npos) << refusal(bad);
}

TEST(PerceptionTrainer, BadInputGivesClearErrors) {
  std::ostringstream log;
  PerceptionTrainOptions o = TinyOptions(TempPath("bad.pt"));
  EXPECT_THROW(TrainPerception({}, o, log), std::invalid_argument);
  std::vector<LabelledFrame> frames = SyntheticFrames(4, 6);
  o.epochs = 0;
  EXPECT_THROW(TrainPerception(frames, o, log), std::invalid_argument);
  o = TinyOptions("");
  EXPECT_THROW(TrainPerception(frames, o, log), std::invalid_argument);
  o = TinyOptions(TempPath("bad.pt"));
  o.small_instance_weight = 0.5;  // below 1 would weigh large instances more
  try {
    TrainPerception(frames, o, log);
    ADD_FAILURE() << "a small-instance weight below 1 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--small-instance-weight"), std::string::npos);
  }
  o.small_instance_weight = 1;
  o.small_semantic_weight = 0;
  try {
    TrainPerception(frames, o, log);
    ADD_FAILURE() << "a small-semantic weight below 1 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--small-semantic-weight"), std::string::npos);
  }
  frames[1].rgb = cv::Mat(48, 48, CV_8UC3);
  EXPECT_THROW(TrainPerception(frames, TinyOptions(TempPath("bad.pt")), log),
               std::invalid_argument);
}

TEST(Segmenter, MissingOrCorruptModelNamesTheFile) {
  try {
    Segmenter::Load("/nonexistent/model.pt");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/model.pt"), std::string::npos);
  }
  const std::string corrupt = TempPath("corrupt.pt");
  std::ofstream(corrupt) << "not a model at all";
  try {
    Segmenter::Load(corrupt);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot load model file '" + corrupt + "'"),
              std::string::npos)
        << e.what();
  }
}

// A tiny model trained one epoch on `frames`, written to TempPath(name); returns the path.
std::string TrainOneEpoch(const std::vector<LabelledFrame>& frames, const std::string& name) {
  PerceptionTrainOptions o = TinyOptions(TempPath(name));
  o.epochs = 1;
  std::ostringstream log;
  TrainPerception(frames, o, log);
  return o.out;
}

TEST(Segmenter, TheTunedGroupingTravelsWithTheModel) {
  const std::string model = TrainOneEpoch(SyntheticFrames(4, 8), "grouping.pt");
  EXPECT_EQ(Segmenter::Load(model)->info().grouping.min_area_px, GroupingOptions{}.min_area_px);
  GroupingOptions g;
  g.centre_threshold = 0.3f;
  g.nms_radius = 4;
  g.min_area_px = 50;
  g.min_area_px_by_category = {20, 70};
  WriteSegmenterGrouping(model, g, 1, TempPath("grouping_tuned.pt"));
  const SegmenterInfo info = Segmenter::Load(TempPath("grouping_tuned.pt"))->info();
  EXPECT_FLOAT_EQ(info.grouping.centre_threshold, 0.3f);
  EXPECT_EQ(info.grouping.nms_radius, 4);
  EXPECT_EQ(info.grouping.min_area_px, 50);
  EXPECT_EQ(info.grouping.min_area_px_by_category, (std::vector<int>{20, 70}));
  EXPECT_EQ(LearnedDetector(TempPath("grouping_tuned.pt")).grouping().min_area_px, 50);
  EXPECT_EQ(info.grouping.shape_weight, 0);
  EXPECT_TRUE(info.grouping.category_shapes.empty());
  EXPECT_EQ(info.grouping.min_score, 0);
  // The minimum score and the shape prior (by category name) travel too.
  g.min_score = 0.35;
  g.min_score_by_category = {0.2, 0.45};
  g.shape_weight = 0.5;
  g.category_shapes = {{5.0, 0.4, 0.1, 0.2}, {7.0, 0.3, 1.5, 0.25}};
  WriteSegmenterGrouping(model, g, 1, TempPath("grouping_shaped.pt"));
  const SegmenterInfo shaped = Segmenter::Load(TempPath("grouping_shaped.pt"))->info();
  EXPECT_EQ(shaped.grouping.shape_weight, 0.5);
  EXPECT_EQ(shaped.grouping.category_shapes, g.category_shapes);
  EXPECT_DOUBLE_EQ(shaped.grouping.min_score, 0.35);
  EXPECT_EQ(shaped.grouping.min_score_by_category, g.min_score_by_category);
  EXPECT_EQ(shaped.grouping.island_min_px, 0);
  // The class islands' settings too.
  g.island_min_px = 60;
  g.island_join_px = 4;
  g.island_min_centre = 0.2f;
  g.island_min_semantic = 0.7f;
  WriteSegmenterGrouping(model, g, 1, TempPath("grouping_islands.pt"));
  const GroupingOptions islands = Segmenter::Load(TempPath("grouping_islands.pt"))->info().grouping;
  EXPECT_EQ(islands.island_min_px, 60);
  EXPECT_EQ(islands.island_join_px, 4);
  EXPECT_FLOAT_EQ(islands.island_min_centre, 0.2f);
  EXPECT_FLOAT_EQ(islands.island_min_semantic, 0.7f);
  // An out-of-range value is refused, naming its key.
  g.island_min_centre = 1.5f;
  WriteSegmenterGrouping(model, g, 1, TempPath("grouping_islands_bad.pt"));
  try {
    Segmenter::Load(TempPath("grouping_islands_bad.pt"));
    ADD_FAILURE() << "an island_min_centre of 1.5 was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("grouping.island_min_centre"), std::string::npos)
        << e.what();
  }
}

// A loaded Segmenter runs channels-last (faster convolutions); its maps are those of the
// same weights in torch's default layout (as training runs them), up to float rounding.
TEST(Segmenter, ChannelsLastInferenceGivesTheMapsOfTheDefaultLayout) {
  const std::vector<LabelledFrame> frames = SyntheticFrames(4, 9);
  const std::string path = TrainOneEpoch(frames, "layout.pt");
  std::unique_ptr<Segmenter> seg = Segmenter::Load(path);
  SegmenterInfo info;
  net::SegmenterNet plain = LoadSegmenterModel(path, &info);
  plain->eval();
  ASSERT_FALSE(plain->stem->conv->weight.is_contiguous(at::MemoryFormat::ChannelsLast));
  SegmenterInputBuffer scratch;
  for (const LabelledFrame& f : frames) {
    SegmenterMaps a, b;
    seg->Run(f.rgb.ptr<uint8_t>(), f.depth.ptr<float>(), a);
    RunSegmenterNet(plain, info, f.rgb.ptr<uint8_t>(), f.depth.ptr<float>(), scratch, b);
    ASSERT_EQ(a.semantic.size(), b.semantic.size());
    double worst_score = 0, worst_centre = 0, worst_offset = 0;
    for (size_t i = 0; i < a.semantic_score.size(); ++i)
      worst_score =
          std::max(worst_score, std::abs(double(a.semantic_score[i]) - b.semantic_score[i]));
    for (size_t i = 0; i < a.centre.size(); ++i) {
      worst_centre = std::max(worst_centre, std::abs(double(a.centre[i]) - b.centre[i]));
      worst_offset = std::max(worst_offset, std::abs(double(a.offset_u[i]) - b.offset_u[i]));
      worst_offset = std::max(worst_offset, std::abs(double(a.offset_v[i]) - b.offset_v[i]));
    }
    EXPECT_LT(worst_score, 1e-4);
    EXPECT_LT(worst_centre, 1e-4);
    EXPECT_LT(worst_offset, 1e-3);  // pixels
  }
}

// How far the maps `b` of a transformed frame are from the maps `a` of the frame carried by the
// same transform: `cell(n, row, col)` is where a (row, col) of an n x n map goes, `turn(u, v)`
// what becomes of an offset vector. Each figure is the worst over the map.
struct Equivariance {
  double score = 0, centre = 0, offset = 0, visible = 0;
};
template <typename Cell, typename Turn>
Equivariance CalcEquivariance(const SegmenterMaps& a, const SegmenterMaps& b, Cell cell,
                              Turn turn) {
  Equivariance e;
  const int w = a.width, hw = a.head_width();
  for (int v = 0; v < a.height; ++v)
    for (int u = 0; u < w; ++u) {
      const auto [r, c] = cell(w, v, u);
      e.score = std::max(
          e.score, std::abs(double(a.semantic_score[v * w + u]) - b.semantic_score[r * w + c]));
    }
  for (int v = 0; v < a.head_height(); ++v)
    for (int u = 0; u < hw; ++u) {
      const auto [r, c] = cell(hw, v, u);
      const int i = v * hw + u, j = r * hw + c;
      const auto [tu, tv] = turn(double(a.offset_u[i]), double(a.offset_v[i]));
      e.centre = std::max(e.centre, std::abs(double(a.centre[i]) - b.centre[j]));
      e.offset =
          std::max(e.offset, std::max(std::abs(tu - b.offset_u[j]), std::abs(tv - b.offset_v[j])));
      e.visible = std::max(e.visible, std::abs(double(a.visible[i]) - b.visible[j]));
    }
  return e;
}

// Test-time views make the maps exactly equivariant under the views' symmetries: the maps of a
// mirrored or turned frame are the maps of the frame mirrored or turned, their offset vectors
// with them (a wrong flip, turn or sign breaks this for any network, trained or not). The
// transforms are OpenCV's, not the views' torch code.
TEST(Segmenter, TestTimeViewsAreEquivariantUnderTheirSymmetries) {
  const std::vector<LabelledFrame> frames = SyntheticFrames(4, 8);
  std::unique_ptr<Segmenter> seg = Segmenter::Load(TrainOneEpoch(frames, "views.pt"));
  EXPECT_EQ(seg->symmetries(), 1);
  const LabelledFrame& f = frames[0];
  // (row, col) of an n x n map after each transform, and an offset (u, v) after it.
  const auto mirror_cell = [](int n, int r, int c) { return std::pair{r, n - 1 - c}; };
  const auto mirror_turn = [](double u, double v) { return std::pair{-u, v}; };
  const auto half_cell = [](int n, int r, int c) { return std::pair{n - 1 - r, n - 1 - c}; };
  const auto half_turn = [](double u, double v) { return std::pair{-u, -v}; };
  // Counter-clockwise: a step right (u + 1) becomes a step up (v - 1).
  const auto quarter_cell = [](int n, int r, int c) { return std::pair{n - 1 - c, r}; };
  const auto quarter_turn = [](double u, double v) { return std::pair{v, -u}; };
  const auto run = [&](int code, SegmenterMaps& a, SegmenterMaps& b) {
    cv::Mat rgb_t, depth_t;
    if (code == -1) {
      cv::flip(f.rgb, rgb_t, 1);
      cv::flip(f.depth, depth_t, 1);
    } else {
      cv::rotate(f.rgb, rgb_t, code);
      cv::rotate(f.depth, depth_t, code);
    }
    seg->Run(f.rgb.ptr<uint8_t>(), f.depth.ptr<float>(), a);
    seg->Run(rgb_t.ptr<uint8_t>(), depth_t.ptr<float>(), b);
  };
  const auto expect_equivariant = [](const Equivariance& e, const std::string& what) {
    EXPECT_LT(e.score, 1e-4) << what;
    EXPECT_LT(e.centre, 1e-4) << what;
    EXPECT_LT(e.offset, 1e-3) << what;  // pixels
    EXPECT_LT(e.visible, 1e-4) << what;
  };
  SegmenterMaps a, b;
  // 2 views: the mirror.
  seg->set_symmetries(2);
  run(-1, a, b);
  expect_equivariant(CalcEquivariance(a, b, mirror_cell, mirror_turn), "2 views, mirror");
  // 4 views: the mirror and the half turn, but not the quarter turn.
  seg->set_symmetries(4);
  run(-1, a, b);
  expect_equivariant(CalcEquivariance(a, b, mirror_cell, mirror_turn), "4 views, mirror");
  run(cv::ROTATE_180, a, b);
  expect_equivariant(CalcEquivariance(a, b, half_cell, half_turn), "4 views, half turn");
  run(cv::ROTATE_90_COUNTERCLOCKWISE, a, b);
  EXPECT_GT(CalcEquivariance(a, b, quarter_cell, quarter_turn).offset, 1e-2);
  // 8 views: the quarter turn too.
  seg->set_symmetries(8);
  run(cv::ROTATE_90_COUNTERCLOCKWISE, a, b);
  expect_equivariant(CalcEquivariance(a, b, quarter_cell, quarter_turn), "8 views, quarter turn");
  run(cv::ROTATE_180, a, b);
  expect_equivariant(CalcEquivariance(a, b, half_cell, half_turn), "8 views, half turn");
  // One view: the one network's maps are not mirror-equivariant (the offsets show it).
  seg->set_symmetries(1);
  run(-1, a, b);
  EXPECT_GT(CalcEquivariance(a, b, mirror_cell, mirror_turn).offset, 1e-2);
  // Other counts are refused; 0 restores the model's.
  EXPECT_THROW(seg->set_symmetries(3), std::invalid_argument);
  EXPECT_THROW(seg->set_symmetries(16), std::invalid_argument);
  seg->set_symmetries(8);
  seg->set_symmetries(0);
  EXPECT_EQ(seg->symmetries(), 1);
}

// The view count the grouping was tuned with travels in the model file, and sets the
// segmenter's and the detector's; a count that is not one of 1, 2, 4, 8 is refused.
TEST(Segmenter, TheTunedViewCountTravelsWithTheModel) {
  const std::string model = TrainOneEpoch(SyntheticFrames(4, 8), "views_meta.pt");
  const GroupingOptions g = Segmenter::Load(model)->info().grouping;
  WriteSegmenterGrouping(model, g, 4, TempPath("views_meta4.pt"));
  EXPECT_EQ(Segmenter::Load(TempPath("views_meta4.pt"))->info().symmetries, 4);
  EXPECT_EQ(Segmenter::Load(TempPath("views_meta4.pt"))->symmetries(), 4);
  LearnedDetector detector(TempPath("views_meta4.pt"));
  EXPECT_EQ(detector.symmetries(), 4);
  detector.set_symmetries(1);
  EXPECT_EQ(detector.symmetries(), 1);
  detector.set_symmetries(0);
  EXPECT_EQ(detector.symmetries(), 4);
  // Written back with 1, the key is gone and the count is 1 again.
  WriteSegmenterGrouping(TempPath("views_meta4.pt"), g, 1, TempPath("views_meta1.pt"));
  EXPECT_EQ(Segmenter::Load(TempPath("views_meta1.pt"))->info().symmetries, 1);
  EXPECT_THROW(WriteSegmenterGrouping(model, g, 3, TempPath("views_bad.pt")),
               std::invalid_argument);
  // A file that says 3 is refused at load, naming the key.
  SegmenterInfo info;
  net::SegmenterNet net = LoadSegmenterModel(model, &info);
  info.symmetries = 3;
  SaveSegmenterModel(net, info, TempPath("views_bad.pt"));
  try {
    Segmenter::Load(TempPath("views_bad.pt"));
    ADD_FAILURE() << "a model of 3 views was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("symmetries"), std::string::npos) << e.what();
  }
}

// Model files of version 2 (the narrow full-resolution semantic head), 3 (that head residual
// over logits at 1/2) and 4 (the instance maps at full resolution, what training writes now) are
// read; others, or a stride that is not the version's, are refused. Training writes version 3
// unless told 4.
TEST(Segmenter, ReadsModelVersionsTwoToFourAndRefusesOthers) {
  SegmenterInfo info;
  info.categories = {"block", "puck"};
  info.width = info.height = 64;
  info.base_channels = 8;
  info.version = 2;
  net::SegmenterNet v2(2, 8, 2);
  SaveSegmenterModel(v2, info, TempPath("v2.pt"));
  info.version = 3;
  net::SegmenterNet v3(2, 8, 3);
  SaveSegmenterModel(v3, info, TempPath("v3.pt"));
  info.version = 4;
  info.stride = 1;
  net::SegmenterNet v4(2, 8, 4);
  SaveSegmenterModel(v4, info, TempPath("v4.pt"));
  const auto s2 = Segmenter::Load(TempPath("v2.pt"));
  const auto s3 = Segmenter::Load(TempPath("v3.pt"));
  const auto s4 = Segmenter::Load(TempPath("v4.pt"));
  EXPECT_EQ(s2->info().version, 2);
  EXPECT_EQ(s3->info().version, 3);
  EXPECT_EQ(s4->info().version, 4);
  EXPECT_EQ(s4->info().stride, 1);
  EXPECT_EQ(s3->info().parameters - s2->info().parameters, 2 * 8 * 3 + 3);  // the 1 x 1 conv
  // Version 4 adds the narrowing (1 x 1, 2c -> c0), the refinement (3 x 3 conv of 2 c0 -> c0
  // channels, its batch norm) and the two 1 x 1 corrections; c = 8, c0 = 8.
  EXPECT_EQ(s4->info().parameters - s3->info().parameters,
            (16 * 8 + 8) + (16 * 8 * 9 + 2 * 8) + (8 * 1 + 1) + (8 * 2 + 2));
  const LabelledFrame f = SyntheticFrames(1, 4)[0];
  SegmenterMaps m2, m3, m4;
  s2->Run(f.rgb.ptr<uint8_t>(), f.depth.ptr<float>(), m2);
  s3->Run(f.rgb.ptr<uint8_t>(), f.depth.ptr<float>(), m3);
  s4->Run(f.rgb.ptr<uint8_t>(), f.depth.ptr<float>(), m4);
  EXPECT_EQ(m2.semantic.size(), m3.semantic.size());
  EXPECT_EQ(m3.centre.size(), 32u * 32u);
  EXPECT_EQ(m4.stride, 1);
  EXPECT_EQ(m4.centre.size(), 64u * 64u);
  EXPECT_EQ(m4.offset_u.size(), 64u * 64u);
  EXPECT_NO_THROW(GroupInstances(m4));
  // Training writes version 3 unless told 4 (the newest).
  PerceptionTrainOptions o = TinyOptions(TempPath("default_version.pt"));
  o.epochs = 1;
  std::ostringstream log;
  TrainPerception(SyntheticFrames(4, 5), o, log);
  EXPECT_EQ(Segmenter::Load(o.out)->info().version, 3);
  EXPECT_EQ(Segmenter::Load(o.out)->info().stride, 2);
  o.out = TempPath("newest.pt");
  o.model_version = 4;
  TrainPerception(SyntheticFrames(4, 5), o, log);
  EXPECT_EQ(Segmenter::Load(o.out)->info().version, kSegmenterModelVersion);
  EXPECT_EQ(Segmenter::Load(o.out)->info().stride, 1);
  const auto refused = [](const std::string& path, const std::string& what) {
    try {
      Segmenter::Load(path);
      ADD_FAILURE() << path << " was read";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  };
  info.version = 5;
  SaveSegmenterModel(v4, info, TempPath("v5.pt"));
  refused(TempPath("v5.pt"), "segmenter model version 5");
  info.version = 3;  // stride 1 is version 4's
  SaveSegmenterModel(v3, info, TempPath("v3_stride1.pt"));
  refused(TempPath("v3_stride1.pt"), "stride 1 for model version 3");
}

// Version 4's full-resolution corrections start at zero: with version 3's weights copied in, its
// centre and offset maps are version 3's upsampled, so a version-3 model warm-starts it without a
// jump. Training from a version-3 file copies every tensor but the nine new ones.
TEST(Segmenter, VersionFourStartsAsVersionThreeUpsampled) {
  torch::manual_seed(5);
  net::SegmenterNet v3(2, 8, 3), v4(2, 8, 4);
  {
    torch::NoGradGuard no_grad;
    const auto from = v3->named_parameters();
    for (auto& p : v4->named_parameters()) {
      if (const torch::Tensor* q = from.find(p.key())) p.value().copy_(*q);
    }
  }
  v3->eval();
  v4->eval();
  {
    torch::NoGradGuard no_grad;
    const torch::Tensor x = torch::rand({1, 4, 64, 64});
    const net::SegmenterOut a = v3->forward(x), b = v4->forward(x);
    namespace F = torch::nn::functional;
    const auto up = [](const torch::Tensor& t) {
      return F::interpolate(t, F::InterpolateFuncOptions()
                                   .size(std::vector<int64_t>{64, 64})
                                   .mode(torch::kBilinear)
                                   .align_corners(false));
    };
    ASSERT_EQ(b.centre.size(2), 64);
    EXPECT_LT((b.centre - up(a.centre)).abs().max().item<double>(), 1e-5);
    EXPECT_LT((b.offset - up(a.offset)).abs().max().item<double>(), 1e-5);
    EXPECT_LT((b.semantic - a.semantic).abs().max().item<double>(), 1e-5);
    EXPECT_GT(b.centre.abs().max().item<double>(), 0.0);
  }

  const std::vector<LabelledFrame> frames = SyntheticFrames(4, 8);
  PerceptionTrainOptions old = TinyOptions(TempPath("from_v3.pt"));
  old.epochs = 1;
  old.model_version = 3;
  std::ostringstream log;
  TrainPerception(frames, old, log);
  EXPECT_EQ(Segmenter::Load(old.out)->info().version, 3);
  PerceptionTrainOptions up4 = TinyOptions(TempPath("to_v4.pt"));
  up4.epochs = 1;
  up4.model_version = 4;
  up4.init = old.out;
  TrainPerception(frames, up4, log);
  EXPECT_NE(log.str().find("(model version 3): "), std::string::npos) << log.str();
  EXPECT_NE(log.str().find(" tensors copied, 9 new"), std::string::npos) << log.str();
  EXPECT_EQ(Segmenter::Load(up4.out)->info().version, 4);
  // Not the other way: a version-4 file cannot start a version-3 model.
  PerceptionTrainOptions down = old;
  down.out = TempPath("down.pt");
  down.init = up4.out;
  try {
    TrainPerception(frames, down, log);
    ADD_FAILURE() << "a newer model started an older one";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--init"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("model version 4"), std::string::npos) << e.what();
  }
  PerceptionTrainOptions bad = old;
  bad.model_version = 5;
  EXPECT_THROW(TrainPerception(frames, bad, log), std::invalid_argument);
}

// --relief: a 4-channel file starts a 5-channel model. Its input convolutions keep the file's
// weights for the first four channels and read the relief with weight zero (one epoch at a
// negligible learning rate leaves both so); the file says which input it reads, and a
// 5-channel file cannot start a 4-channel model.
TEST(Segmenter, AReliefModelStartsFromAFourChannelOne) {
  const std::vector<LabelledFrame> frames = SyntheticFrames(8, 9);
  std::ostringstream log;
  PerceptionTrainOptions four = TinyOptions(TempPath("four.pt"));
  four.epochs = 1;
  TrainPerception(frames, four, log);
  PerceptionTrainOptions five = TinyOptions(TempPath("five.pt"));
  five.epochs = 1;
  five.lr = 1e-7;
  five.relief = true;
  five.init = four.out;
  TrainPerception(frames, five, log);
  EXPECT_NE(log.str().find("2 widened to the relief, 0 new"), std::string::npos) << log.str();

  SegmenterInfo a, b;
  net::SegmenterNet from = LoadSegmenterModel(four.out, &a);
  net::SegmenterNet to = LoadSegmenterModel(five.out, &b);
  EXPECT_EQ(a.input_channels, 4);
  EXPECT_EQ(b.input_channels, 5);
  for (const auto& [w4, w5] : {std::pair{from->stem->conv->weight, to->stem->conv->weight},
                               std::pair{from->e1a->conv->weight, to->e1a->conv->weight}}) {
    ASSERT_EQ(w5.size(1), 5);
    EXPECT_LT((w5.narrow(1, 0, 4) - w4).abs().max().item<double>(), 1e-5);
    EXPECT_LT(w5.narrow(1, 4, 1).abs().max().item<double>(), 1e-5);
    EXPECT_GT(w4.abs().max().item<double>(), 1e-3);
  }
  // The relief model runs as any other.
  SegmenterMaps maps;
  Segmenter::Load(five.out)->Run(frames[0].rgb.ptr<uint8_t>(), frames[0].depth.ptr<float>(), maps);
  EXPECT_EQ(maps.semantic.size(), 64u * 64u);

  // A file whose weights and metadata disagree on the input is refused at load, naming it.
  SegmenterInfo wrong = b;
  wrong.input_channels = 4;
  SaveSegmenterModel(to, wrong, TempPath("mismatch.pt"));
  try {
    Segmenter::Load(TempPath("mismatch.pt"));
    ADD_FAILURE() << "weights over 5 channels were read as 4";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("input: the metadata says 4"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("mismatch.pt"), std::string::npos) << e.what();
  }

  PerceptionTrainOptions back = TinyOptions(TempPath("back.pt"));
  back.init = five.out;
  try {
    TrainPerception(frames, back, log);
    ADD_FAILURE() << "a 5-channel model started a 4-channel one";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--init"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--relief"), std::string::npos) << e.what();
  }
}

TEST(LearnedDetector, RefusesFramesOfAnotherSize) {
  const std::vector<LabelledFrame> frames = SyntheticFrames(4, 7);
  PerceptionTrainOptions o = TinyOptions(TempPath("size.pt"));
  o.epochs = 1;
  std::ostringstream log;
  TrainPerception(frames, o, log);
  LearnedDetector detector(o.out);
  RgbdFrame frame;
  frame.color_width = frame.color_height = 224;
  frame.rgb.assign(224 * 224 * 3, 0);
  frame.depth.width = frame.depth.height = 224;
  frame.depth.data.assign(224 * 224, 0.8f);
  EXPECT_THROW(detector.Detect(frame), std::invalid_argument);
}

// Step 0's semantic bias (instance_grouping.h): the kept probabilities give back the network's
// own argmax with no bias; a bias written into the model travels with it, the detector applies
// it (keeping the probabilities by itself), and a bias out of range is refused by name.
TEST(LearnedDetector, TheSemanticBiasTravelsWithTheModelAndIsApplied) {
  const std::vector<LabelledFrame> frames = SyntheticFrames(4, 10);
  const std::string model = TrainOneEpoch(frames, "bias.pt");
  const RgbdFrame frame = ToRgbdFrame(frames[0]);
  std::unique_ptr<Segmenter> seg = Segmenter::Load(model);
  SegmenterMaps maps;
  seg->Run(frame.rgb.data(), frame.depth.data.data(), maps);
  EXPECT_TRUE(maps.semantic_prob.empty());
  seg->set_keep_probabilities(true);
  seg->Run(frame.rgb.data(), frame.depth.data.data(), maps);
  const size_t n = maps.semantic.size();
  ASSERT_EQ(maps.semantic_prob.size(), 3 * n);  // background and the two categories
  SegmenterMaps plain = maps;
  ApplySemanticBias({}, plain);
  EXPECT_EQ(plain.semantic, maps.semantic);
  for (size_t i = 0; i < n; i += 97)
    EXPECT_FLOAT_EQ(plain.semantic_score[i], maps.semantic_score[i]);

  GroupingOptions g = seg->info().grouping;
  g.semantic_log_bias = {0.0f, 10.0f};
  WriteSegmenterGrouping(model, g, 1, TempPath("bias_tuned.pt"));
  EXPECT_EQ(Segmenter::Load(TempPath("bias_tuned.pt"))->info().grouping.semantic_log_bias,
            g.semantic_log_bias);
  LearnedDetector unbiased(model), biased(TempPath("bias_tuned.pt"));
  unbiased.Detect(frame);
  biased.Detect(frame);
  const auto second = [](const SegmenterMaps& m) {
    return std::count(m.semantic.begin(), m.semantic.end(), uint8_t{2});
  };
  EXPECT_GT(second(biased.last_maps()), second(unbiased.last_maps()));

  g.semantic_log_bias = {0.0f, 20.0f};
  WriteSegmenterGrouping(model, g, 1, TempPath("bias_bad.pt"));
  try {
    Segmenter::Load(TempPath("bias_bad.pt"));
    ADD_FAILURE() << "a bias of 20 was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("grouping.semantic_log_bias."), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mqa::perception
