#include "components/planner/learned/planner_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <tuple>

#include "components/common/random/random.h"
#include "components/common/torch/torch_threads.h"
#include "components/planner/core/push_geometry.h"
#include "components/planner/learned/learned_planner.h"
#include "components/planner/learned/planner_eval.h"
#include "components/planner/learned/planner_trainer.h"
#include "components/planner/learned/test/synthetic_episodes.h"

namespace mqa::planner::learned {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string Tmp(const std::string& name) { return testing::FreshDir("planner_model_test", name); }
using testing::ErrorOf;

PlannerModelConfig Small(const std::string& encoder) {
  PlannerModelConfig c;
  c.encoder = encoder;
  c.image_size = 16;
  c.image_dim = 32;
  c.word_dim = 8;
  c.question_dim = 16;
  c.action_dim = 4;
  c.hidden = 32;
  c.transformer_layers = 2;
  c.transformer_heads = 4;
  c.max_steps = 8;
  c.vocabulary = Vocabulary::Build({"Is there a key in the bin?", "How many pens?"});
  return c;
}

PlannerSample RandomSample(const PlannerModelConfig& c, int steps, uint64_t seed) {
  Rng rng(seed);
  PlannerSample s;
  s.tokens = c.vocabulary.Encode("How many pens are in the bin?");
  for (int t = 0; t < steps; ++t) {
    std::vector<float> f(static_cast<size_t>(c.InputChannels()) * c.image_size * c.image_size);
    for (float& v : f) v = static_cast<float>(rng.Uniform(-0.5, 0.5));
    s.frames.push_back(f);
    PlannerAction a;
    a.stop = t + 1 == steps;
    if (!a.stop) {
      a.grid_x = static_cast<int>(rng.UniformInt(0, 27));
      a.grid_y = static_cast<int>(rng.UniformInt(0, 27));
      a.direction = static_cast<int>(rng.UniformInt(0, 7));
    }
    s.actions.push_back(a);
  }
  return s;
}

void ExpectSame(const StepPrediction& a, const StepPrediction& b, double tol = 1e-5) {
  for (int i = 0; i < kGridCells; ++i) {
    EXPECT_NEAR(a.x[i], b.x[i], tol);
    EXPECT_NEAR(a.y[i], b.y[i], tol);
  }
  for (int i = 0; i < kDirectionClasses; ++i) EXPECT_NEAR(a.direction[i], b.direction[i], tol);
}

class EveryEncoder : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryEncoder, ShapesBatchesAndTheOnlineSessionAgree) {
  SetTorchThreads(1);
  const PlannerModelConfig c = Small(GetParam());
  PlannerModel model(c, 1);
  EXPECT_GT(model.ParameterCount(), 1000);
  const PlannerSample a = RandomSample(c, 3, 1), b = RandomSample(c, 1, 2);
  const auto batch = model.PredictBatch({&a, &b});
  ASSERT_EQ(batch.size(), 2u);
  ASSERT_EQ(batch[0].size(), 3u);  // one prediction per step, padded steps dropped
  ASSERT_EQ(batch[1].size(), 1u);
  for (const auto& p : batch[0])
    for (float v : p.direction) EXPECT_TRUE(std::isfinite(v));
  // Alone or in a padded batch: the same logits.
  const auto alone = model.Predict(a);
  for (int t = 0; t < 3; ++t) ExpectSame(alone[t], batch[0][t]);
  ExpectSame(model.Predict(b)[0], batch[1][0]);
  // The online session (one frame at a time, the taken actions committed) gives the
  // teacher-forced logits.
  PlannerSession session(model, "How many pens are in the bin?");
  for (int t = 0; t < 3; ++t) {
    ExpectSame(session.Step(a.frames[t]), alone[t]);
    session.Commit(a.actions[t]);
  }
  EXPECT_EQ(session.steps(), 3);
  PlannerSession s2(model, "How many pens are in the bin?");
  s2.Step(a.frames[0]);
  EXPECT_THROW(s2.Step(a.frames[1]), std::logic_error);  // no Commit in between
}

TEST_P(EveryEncoder, SaveAndLoadRoundTrip) {
  SetTorchThreads(1);
  const std::string dir = Tmp("roundtrip_" + GetParam());
  PlannerModel model(Small(GetParam()), 7);
  model.Save(dir + "/m.pt");
  const PlannerModel back = PlannerModel::Load(dir + "/m.pt");
  EXPECT_EQ(back.config().encoder, GetParam());
  EXPECT_EQ(back.config().hidden, 32);
  EXPECT_EQ(back.config().vocabulary.words(), model.config().vocabulary.words());
  const PlannerSample s = RandomSample(model.config(), 4, 3);
  const auto p = model.Predict(s), q = back.Predict(s);
  for (int t = 0; t < 4; ++t) ExpectSame(p[t], q[t], 0.0);
}

INSTANTIATE_TEST_SUITE_P(Encoders, EveryEncoder,
                         ::testing::Values("gru", "lstm", "rnn", "transformer"));

TEST(PlannerModelTest, LossIsWeightedQuarterQuarterHalf) {
  EXPECT_DOUBLE_EQ(kLossWeightX, 0.25);
  EXPECT_DOUBLE_EQ(kLossWeightY, 0.25);
  EXPECT_DOUBLE_EQ(kLossWeightDirection, 0.5);
  EXPECT_DOUBLE_EQ(CombinedLoss(1, 2, 3), 0.25 + 0.5 + 1.5);
  SetTorchThreads(1);
  PlannerModel model(Small("gru"), 2);
  const PlannerSample a = RandomSample(model.config(), 4, 5),
                      b = RandomSample(model.config(), 2, 6);
  const LossParts l = model.Loss({&a, &b});
  EXPECT_NEAR(l.total, CombinedLoss(l.x, l.y, l.direction), 1e-6);
  // Untrained: near the uniform cross entropies ln 28 and ln 9.
  EXPECT_NEAR(l.x, std::log(28.0), 0.5);
  EXPECT_NEAR(l.direction, std::log(9.0), 0.5);
  // A sample that only stops has no cell to learn: loss_x = loss_y = 0.
  const PlannerSample stop = RandomSample(model.config(), 1, 7);
  const LossParts ls = model.Loss({&stop});
  EXPECT_EQ(ls.x, 0.0);
  EXPECT_EQ(ls.y, 0.0);
  EXPECT_NEAR(ls.total, 0.5 * ls.direction, 1e-9);
  // Soft cell targets: still a cross entropy (>= the one-hot's lower bound 0), same o loss.
  const LossParts soft = model.Loss({&a, &b}, 1.5);
  EXPECT_EQ(soft.direction, l.direction);
  EXPECT_GT(soft.x, 0.0);
  EXPECT_NE(soft.x, l.x);
  EXPECT_NEAR(soft.total, CombinedLoss(soft.x, soft.y, soft.direction), 1e-6);
}

// The stop weight w weighs the stop class in loss_o: sum_t w_t * ce_t / sum_t w_t, computed
// here by hand from the logits; w = 1 is the paper's unweighted mean.
TEST(PlannerModelTest, StopWeightWeighsTheStopClassInTheDirectionLoss) {
  SetTorchThreads(1);
  PlannerModel model(Small("gru"), 3);
  const PlannerSample a = RandomSample(model.config(), 4, 8);  // 3 pushes, then a stop
  const std::vector<StepPrediction> p = model.Predict(a);
  const auto ce = [&](int t) {
    const auto& l = p[t].direction;
    const double m = *std::max_element(l.begin(), l.end());
    double z = 0;
    for (float v : l) z += std::exp(v - m);
    const int target = a.actions[t].stop ? kStopClass : a.actions[t].direction;
    return -(l[target] - m - std::log(z));
  };
  for (const double w : {1.0, 0.25, 4.0}) {
    double num = 0, den = 0;
    for (int t = 0; t < 4; ++t) {
      const double wt = a.actions[t].stop ? w : 1.0;
      num += wt * ce(t);
      den += wt;
    }
    const LossParts l = model.Loss({&a}, 0, w);
    EXPECT_NEAR(l.direction, num / den, 1e-4) << "stop weight " << w;
    EXPECT_NEAR(l.total, CombinedLoss(l.x, l.y, l.direction), 1e-6);
  }
  EXPECT_EQ(model.Loss({&a}).direction, model.Loss({&a}, 0, 1.0).direction);
  EXPECT_NE(model.Loss({&a}, 0, 0.25).direction, model.Loss({&a}).direction);
}

TEST(PlannerModelTest, CausalTransformerCannotSeeTheFuture) {
  SetTorchThreads(1);
  PlannerModel model(Small("transformer"), 3);
  const PlannerSample a = RandomSample(model.config(), 4, 11);
  PlannerSample b = a;
  // Change step 2's frame and the action after step 1 (step 2's last-action input), and step
  // 3 entirely: steps 0 and 1 must not move; step 2 must.
  for (float& v : b.frames[2]) v = -v;
  b.frames[3] = RandomSample(model.config(), 1, 99).frames[0];
  b.actions[1].grid_x = (a.actions[1].grid_x + 5) % 28;
  b.actions[1].direction = (a.actions[1].direction + 3) % 8;
  const auto pa = model.Predict(a), pb = model.Predict(b);
  ExpectSame(pa[0], pb[0], 1e-6);
  ExpectSame(pa[1], pb[1], 1e-6);
  double diff = 0;
  for (int i = 0; i < kDirectionClasses; ++i)
    diff += std::abs(pa[2].direction[i] - pb[2].direction[i]);
  EXPECT_GT(diff, 1e-4);
}

TEST(PlannerModelTest, FlipsMirrorTheActions) {
  PlannerModelConfig c = Small("gru");
  PlannerSample s = RandomSample(c, 3, 4);
  s.actions[0] = {3, 5, 0, false};
  s.actions[1] = {10, 20, 1, false};
  const PlannerSample h = FlipSample(s, true, false, c.image_size);
  EXPECT_EQ(h.actions[0].grid_x, 24);
  EXPECT_EQ(h.actions[0].grid_y, 5);
  EXPECT_EQ(h.actions[0].direction, 4);  // +u -> -u
  EXPECT_EQ(h.actions[1].direction, 3);  // down-right -> down-left
  const PlannerSample v = FlipSample(s, false, true, c.image_size);
  EXPECT_EQ(v.actions[1].grid_y, 7);
  EXPECT_EQ(v.actions[1].direction, 7);  // down-right -> up-right
  EXPECT_TRUE(v.actions[2].stop);
  EXPECT_EQ(h.frames[0][0], s.frames[0][c.image_size - 1]);  // row 0 mirrored
  const PlannerSample back = FlipSample(FlipSample(s, true, true, 16), true, true, 16);
  EXPECT_EQ(back.frames, s.frames);
  for (int t = 0; t < 3; ++t) {
    EXPECT_EQ(back.actions[t].grid_x, s.actions[t].grid_x);
    EXPECT_EQ(back.actions[t].direction, s.actions[t].direction);
  }
}

TEST(PlannerModelTest, TheDiagonalMirrorSwapsTheAxesAndTheDirections) {
  PlannerModelConfig c = Small("gru");
  PlannerSample s = RandomSample(c, 3, 4);
  s.actions[0] = {3, 5, 0, false};
  s.actions[1] = {10, 20, 3, false};
  const PlannerSample t = TransposeSample(s, c.image_size);
  EXPECT_EQ(t.actions[0].grid_x, 5);
  EXPECT_EQ(t.actions[0].grid_y, 3);
  EXPECT_EQ(t.actions[0].direction, 2);  // +u -> +v
  EXPECT_EQ(t.actions[1].direction, 7);  // down-left (-u, +v) -> up-right (+u, -v)
  EXPECT_TRUE(t.actions[2].stop);
  const int n = c.image_size;
  EXPECT_EQ(t.frames[1][1 * n + 4], s.frames[1][4 * n + 1]);  // pixel (u 4, v 1) -> (u 1, v 4)
  EXPECT_NE(t.frames, s.frames);
  const PlannerSample back = TransposeSample(t, n);
  EXPECT_EQ(back.frames, s.frames);
  // Every direction: mirrored twice it is itself; the diagonal directions 1 and 5 stay.
  for (int d = 0; d < kDirections; ++d) {
    s.actions[0].direction = d;
    const int td = TransposeSample(s, n).actions[0].direction;
    EXPECT_EQ(TransposeSample(TransposeSample(s, n), n).actions[0].direction, d);
    EXPECT_EQ(td == d, d == 1 || d == 5) << d;
  }
}

TEST(PlannerModelTest, SplitBySceneIsDeterministicAndKeepsScenesTogether) {
  std::vector<PlannerEpisode> eps;
  for (int s = 0; s < 20; ++s)
    for (int q = 0; q < 3; ++q) {
      PlannerEpisode e;
      e.scene_key = "d#" + std::to_string(s);
      eps.push_back(e);
    }
  const SceneSplit a = SplitByScene(eps, 0.1, 5), b = SplitByScene(eps, 0.1, 5),
                   c = SplitByScene(eps, 0.1, 6);
  EXPECT_EQ(a.val, b.val);
  EXPECT_NE(a.val, c.val);
  EXPECT_EQ(a.val_scenes, 2);
  EXPECT_EQ(a.val.size(), 6u);
  EXPECT_EQ(a.train.size(), 54u);
  for (int i : a.val)
    for (int j : a.train) EXPECT_NE(eps[i].scene_key, eps[j].scene_key);
  EXPECT_THROW(SplitByScene(eps, 0.95, 1), std::invalid_argument);
}

TrainPlannerOptions TinyTraining(const std::string& data, const std::string& out, int epochs) {
  TrainPlannerOptions o;
  o.data_dirs = {data};
  o.encoder = "gru";
  o.seed = 4;
  o.out = out;
  o.epochs = epochs;
  o.threads = 1;
  o.batch_size = 4;
  o.learning_rate = 3e-3;
  o.val_fraction = 0.2;
  o.patience = 1000;
  o.model = Small("gru");
  return o;
}

TEST(PlannerTrainerTest, TinyOverfitRunLossFalls) {
  const std::string dir = Tmp("overfit");
  testing::WriteSyntheticDataset(dir + "/data", 20, 1);
  TrainPlannerOptions o = TinyTraining(dir + "/data", dir + "/m.pt", 40);
  o.val_fraction = 0.0;
  o.augment = false;
  const TrainPlannerReport r = TrainPlanner(o);
  ASSERT_EQ(r.history.size(), 40u);
  EXPECT_EQ(r.stop_reason, "epochs");
  EXPECT_EQ(r.train_episodes, 20);
  EXPECT_LT(r.history.back().train_loss, 0.5 * r.history.front().train_loss);
  EXPECT_TRUE(fs::exists(dir + "/m.pt"));
  EXPECT_TRUE(fs::exists(dir + "/m.pt.ckpt"));
  EXPECT_TRUE(fs::exists(dir + "/m.curve.png"));
  // It learned the rule of the toy: direction from the question, stop on the empty frame.
  const PlannerModel m = PlannerModel::Load(dir + "/m.pt");
  const auto eps = ReadPlannerEpisodes(dir + "/data");
  const auto samples = MakeSamples(eps, m.config());
  const ImitationMetrics im = EvaluateImitation(m, samples);
  EXPECT_GT(im.stop_accuracy(), 0.9);
  EXPECT_GT(im.direction_accuracy(), 0.9);
}

TEST(PlannerTrainerTest, SameSeedSameModelAndAKilledRunResumesTheSameSequence) {
  const std::string dir = Tmp("determinism");
  testing::WriteSyntheticDataset(dir + "/data", 10, 2);
  const TrainPlannerReport a = TrainPlanner(TinyTraining(dir + "/data", dir + "/a.pt", 4));
  const TrainPlannerReport b = TrainPlanner(TinyTraining(dir + "/data", dir + "/b.pt", 4));
  ASSERT_EQ(a.history.size(), 4u);
  ASSERT_EQ(b.history.size(), 4u);
  for (int e = 0; e < 4; ++e) {
    EXPECT_EQ(a.history[e].train_loss, b.history[e].train_loss) << e;
    EXPECT_EQ(a.history[e].val_loss, b.history[e].val_loss) << e;
  }
  // Two epochs, "killed", then the same command with 4 epochs resumes from MODEL.ckpt.
  TrainPlanner(TinyTraining(dir + "/data", dir + "/c.pt", 2));
  const TrainPlannerReport c = TrainPlanner(TinyTraining(dir + "/data", dir + "/c.pt", 4));
  EXPECT_TRUE(c.resumed);
  ASSERT_EQ(c.history.size(), 4u);
  for (int e = 0; e < 4; ++e) EXPECT_EQ(a.history[e].train_loss, c.history[e].train_loss) << e;
  // The same command once more does nothing: the checkpoint says finished.
  EXPECT_TRUE(TrainPlanner(TinyTraining(dir + "/data", dir + "/c.pt", 4)).already_finished);
  // Another seed is another model.
  TrainPlannerOptions other = TinyTraining(dir + "/data", dir + "/d.pt", 1);
  other.seed = 5;
  EXPECT_NE(TrainPlanner(other).history[0].train_loss, a.history[0].train_loss);
  // A checkpoint of another configuration is refused, not silently reused.
  TrainPlannerOptions clash = TinyTraining(dir + "/data", dir + "/a.pt", 5);
  clash.encoder = "lstm";
  clash.model.encoder = "lstm";
  EXPECT_THAT(ErrorOf<std::invalid_argument>([&] { TrainPlanner(clash); }),
              HasSubstr("another training configuration"));
}

TEST(PlannerTrainerTest, BadInputGivesClearErrors) {
  const std::string dir = Tmp("bad");
  EXPECT_THAT(ErrorOf<std::invalid_argument>([] { PlannerModel(Small("gpt"), 1); }),
              HasSubstr("encoder: unknown 'gpt'"));
  TrainPlannerOptions o = TinyTraining(dir, dir + "/m.pt", 1);
  EXPECT_THAT(ErrorOf<std::invalid_argument>([&] { TrainPlanner(o); }),
              HasSubstr("holds no episode"));
  o.stop_weight = 0;
  EXPECT_THAT(ErrorOf<std::invalid_argument>([&] { TrainPlanner(o); }),
              HasSubstr("--stop-weight: must be in (0, 1000]"));
  o.stop_weight = 1;
  o.encoder = "bert";
  EXPECT_THAT(ErrorOf<std::invalid_argument>([&] { TrainPlanner(o); }), HasSubstr("encoder"));
  EXPECT_THAT(ErrorOf<std::runtime_error>([&] { PlannerModel::Load(dir + "/missing.pt"); }),
              HasSubstr(dir + "/missing.pt': no such file"));
  std::ofstream(dir + "/corrupt.pt") << "this is not a torch archive";
  EXPECT_THAT(ErrorOf<std::runtime_error>([&] { PlannerModel::Load(dir + "/corrupt.pt"); }),
              HasSubstr(dir + "/corrupt.pt"));
  // A truncated real model file.
  PlannerModel(Small("gru"), 1).Save(dir + "/whole.pt");
  {
    std::ifstream in(dir + "/whole.pt", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(dir + "/truncated.pt", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  EXPECT_THAT(ErrorOf<std::runtime_error>([&] { PlannerModel::Load(dir + "/truncated.pt"); }),
              HasSubstr(dir + "/truncated.pt"));
  // A checkpoint is not a model file.
  PlannerModel(Small("gru"), 1).SaveCheckpoint(dir + "/x.ckpt", "{}");
  EXPECT_THAT(ErrorOf<std::runtime_error>([&] { PlannerModel::Load(dir + "/x.ckpt"); }),
              HasSubstr("not a mqa-planner-model file"));
  PlannerModel m(Small("gru"), 1);
  PlannerSample s = RandomSample(m.config(), 2, 1);
  s.frames[0].resize(10);
  EXPECT_THAT(ErrorOf<std::invalid_argument>([&] { m.Predict(s); }), HasSubstr("frame has 10"));
}

// The question channels carry what the frame alone cannot: in this toy, every frame looks the
// same and the question's object is either seen (its channel marked: stop) or not (push).
TEST(QuestionChannelsModelTest, LearnsToStopWhenTheQuestionsObjectIsSeen) {
  SetTorchThreads(1);
  PlannerModelConfig c = Small("gru");
  c.question_channels = kQuestionChannels;
  EXPECT_EQ(ConfigFromJson(ConfigToJson(c)).question_channels, kQuestionChannels);
  PlannerModel model(c, 2);
  const int side = c.image_size;
  const size_t plane = static_cast<size_t>(side) * side;
  auto sample = [&](bool seen) {
    PlannerSample s;
    s.tokens = c.vocabulary.Encode("Is there a key in the bin?");
    std::vector<float> f(static_cast<size_t>(c.InputChannels()) * plane, 0.f);
    const std::vector<SeenBox> boxes = {{seen ? "key" : "pen", 40, 40, 60, 60, 0.9}};
    const auto q = QuestionChannels(boxes, "key", "", 224, side);
    std::copy(q.begin(), q.end(), f.begin() + static_cast<std::ptrdiff_t>(kImageChannels * plane));
    s.frames.push_back(f);
    PlannerAction a;
    a.stop = seen;
    if (!seen) a = {20, 6, 3, false};
    s.actions.push_back(a);
    return s;
  };
  const PlannerSample seen = sample(true), hidden = sample(false);
  // (At 3e-3 this toy stalls at loss_o = ln 2 for most channels and seeds: the image
  // pathway's ReLUs die.)
  TrainHyper h;
  h.learning_rate = 1e-3;
  for (int i = 0; i < 400; ++i) model.TrainStep({&seen, &hidden}, h);
  EXPECT_TRUE(model.Predict(seen)[0].Stop());
  const StepPrediction p = model.Predict(hidden)[0];
  EXPECT_FALSE(p.Stop());
  EXPECT_EQ(p.BestDirection(), 3);
  // The learned planner builds the same input from the detections it is given.
  const std::string dir = Tmp("question_channels");
  model.Save(dir + "/m.pt");
  LearnedPlanner planner(dir + "/m.pt");
  EXPECT_EQ(planner.model().config().question_channels, kQuestionChannels);
  const cv::Mat rgb(224, 224, CV_8UC3, cv::Scalar(0, 0, 0));
  const cv::Mat depth(224, 224, CV_32FC1, cv::Scalar(0.0f));
  planner.Begin("Is there a key in the bin?", "key");
  EXPECT_TRUE(planner.Plan(rgb, depth, {{"key", 40, 40, 60, 60, 0.9}}).stop);
  // Under the graph stop rule the stop class is ignored: the same frame gets a push.
  planner.Begin("Is there a key in the bin?", "key");
  const LearnedPlan no_stop = planner.Plan(rgb, depth, {{"key", 40, 40, 60, 60, 0.9}}, false);
  EXPECT_FALSE(no_stop.stop);
  const PlannerAction best = BestPush(model.Predict(seen)[0], {});
  EXPECT_EQ(std::tie(no_stop.push.grid_x, no_stop.push.grid_y, no_stop.push.direction),
            std::tie(best.grid_x, best.grid_y, best.direction));
  planner.Begin("Is there a key in the bin?", "key");
  EXPECT_FALSE(planner.Plan(rgb, depth, {{"pen", 40, 40, 60, 60, 0.9}}).stop);
  // A model file of the frame-only learner (no "question_channels" in its meta) still loads.
  nlohmann::json old = nlohmann::json::parse(ConfigToJson(Small("gru")));
  old.erase("question_channels");
  EXPECT_EQ(ConfigFromJson(old.dump()).question_channels, 0);
  old["question_channels"] = 2;
  old["image_channels"] = 6;
  EXPECT_THAT(ErrorOf<std::invalid_argument>([&] { ConfigFromJson(old.dump()); }),
              HasSubstr("question_channels"));
}

TEST(LearnedPlannerTest, StopRulesByName) {
  EXPECT_EQ(ParseStopRule("model"), StopRule::kModel);
  EXPECT_EQ(ParseStopRule("graph"), StopRule::kGraph);
  for (const StopRule r : {StopRule::kModel, StopRule::kGraph})
    EXPECT_EQ(ParseStopRule(StopRuleName(r)), r);
  EXPECT_THAT(ErrorOf<std::invalid_argument>([] { ParseStopRule("oracle"); }),
              HasSubstr("'oracle'"));
}

TEST(LearnedPlannerTest, PlansFromFramesAndNeverRepeatsARefusedPush) {
  SetTorchThreads(1);
  const std::string dir = Tmp("learned_planner");
  PlannerModel(Small("gru"), 3).Save(dir + "/m.pt");
  LearnedPlanner planner(dir + "/m.pt");
  planner.Begin("Is there a key in the bin?");
  const cv::Mat rgb(224, 224, CV_8UC3, cv::Scalar(60, 90, 120));
  const cv::Mat depth(224, 224, CV_32FC1, cv::Scalar(0.95f));
  LearnedPlan first = planner.Plan(rgb, depth);
  // Untrained weights may stop; the push order is what matters here, so test BestPush on the
  // same logits too.
  if (!first.stop) {
    planner.Refused(first.push);
    const LearnedPlan second = planner.Plan(rgb, depth);
    ASSERT_FALSE(second.stop);
    EXPECT_FALSE(second.push.grid_x == first.push.grid_x &&
                 second.push.grid_y == first.push.grid_y &&
                 second.push.direction == first.push.direction);
    planner.Accepted(second.push);
    planner.Plan(rgb, depth);  // the next step runs
  }
  StepPrediction p;
  p.x[5] = 3;
  p.y[7] = 3;
  p.direction[2] = 3;
  p.direction[6] = 2.5;
  const PlannerAction a = BestPush(p, {});
  EXPECT_EQ(a.grid_x, 5);
  EXPECT_EQ(a.grid_y, 7);
  EXPECT_EQ(a.direction, 2);
  const PlannerAction b = BestPush(p, {{5, 7, 2}});
  EXPECT_EQ(b.grid_x, 5);
  EXPECT_EQ(b.grid_y, 7);
  EXPECT_EQ(b.direction, 6);
  EXPECT_THAT(ErrorOf<std::runtime_error>([&] { LearnedPlanner(dir + "/none.pt"); }),
              HasSubstr(dir + "/none.pt"));
}

// PushChoice::kObjects: the grid's best cell lies in empty floor; the object decoder picks, by
// the same log-probabilities, the best of the push geometry's pushes of the detected box, skips
// a refused one, and falls back to the grid when nothing is detected.
TEST(LearnedPlannerTest, TheObjectDecoderPushesOnlyTheDetectedObjects) {
  StepPrediction p;
  p.x[20] = 4;  // the grid's favourite: cell (20, 20), far from the box
  p.y[20] = 4;
  for (int g = 0; g < kGridCells; ++g) {  // then the nearer to cell (10, 12), the better
    p.x[g] += -0.1f * std::abs(g - 10);
    p.y[g] += -0.1f * std::abs(g - 12);
  }
  p.direction[0] = 1;
  const std::vector<SeenBox> box = {{"book", 90, 90, 40, 30, 1.0}};
  const std::vector<planner::PushCandidate> candidates =
      planner::CandidatePushes({90, 90, 40, 30}, {90, 90, 40, 30}, {});
  ASSERT_GE(candidates.size(), 2u);
  const auto is_candidate = [&](const PlannerAction& a) {
    return std::any_of(candidates.begin(), candidates.end(), [&](const planner::PushCandidate& c) {
      return c.push.grid_x == a.grid_x && c.push.grid_y == a.grid_y &&
             c.push.direction == a.direction;
    });
  };
  const PlannerAction grid = BestPush(p, {});
  EXPECT_EQ(grid.grid_x, 20);
  EXPECT_EQ(grid.grid_y, 20);
  EXPECT_FALSE(is_candidate(grid));
  const PlannerAction first = BestObjectPush(p, {}, box);
  EXPECT_TRUE(is_candidate(first)) << first.grid_x << " " << first.grid_y << " " << first.direction;
  // No candidate scores higher than the one chosen.
  const auto score = [&](int x, int y, int d) { return p.x[x] + p.y[y] + p.direction[d]; };
  for (const planner::PushCandidate& c : candidates) {
    EXPECT_LE(score(c.push.grid_x, c.push.grid_y, c.push.direction),
              score(first.grid_x, first.grid_y, first.direction) + 1e-6);
  }
  const PlannerAction second =
      BestObjectPush(p, {{first.grid_x, first.grid_y, first.direction}}, box);
  EXPECT_TRUE(is_candidate(second));
  EXPECT_FALSE(second.grid_x == first.grid_x && second.grid_y == first.grid_y &&
               second.direction == first.direction);
  const PlannerAction none = BestObjectPush(p, {}, {});
  EXPECT_EQ(none.grid_x, grid.grid_x);
  EXPECT_EQ(none.grid_y, grid.grid_y);
  EXPECT_EQ(none.direction, grid.direction);
  EXPECT_EQ(ParsePushChoice("objects"), PushChoice::kObjects);
  EXPECT_EQ(PushChoiceName(ParsePushChoice("grid")), "grid");
  EXPECT_THROW(ParsePushChoice("cells"), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::planner::learned
