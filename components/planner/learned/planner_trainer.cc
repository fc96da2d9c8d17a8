#include "components/planner/learned/planner_trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <set>
#include <stdexcept>
#include <utility>

#include "components/common/random/random.h"
#include "components/common/torch/torch_threads.h"
#include "components/planner/learned/planner_eval.h"

namespace mqa::planner::learned {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

template <typename T>
void Shuffle(std::vector<T>& v, Rng& rng) {
  for (size_t i = v.size(); i > 1; --i)
    std::swap(v[i - 1], v[static_cast<size_t>(rng.UniformInt(0, static_cast<int64_t>(i) - 1))]);
}

nlohmann::json Fingerprint(const TrainPlannerOptions& o, size_t episodes) {
  nlohmann::json f = {{"data", o.data_dirs},
                      {"encoder", o.encoder},
                      {"seed", o.seed},
                      {"batch_size", o.batch_size},
                      {"learning_rate", o.learning_rate},
                      {"weight_decay", o.weight_decay},
                      {"cell_sigma", o.cell_sigma},
                      {"val_fraction", o.val_fraction},
                      {"augment", o.augment},
                      {"episodes", episodes}};
  // Only when set, so checkpoints written before the option existed still resume.
  if (o.stop_weight != 1.0) f["stop_weight"] = o.stop_weight;
  if (o.augment && o.augment_transpose) f["augment_symmetries"] = 8;
  return f;
}

nlohmann::json HistoryJson(const std::vector<EpochRecord>& h) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& e : h)
    j.push_back({e.epoch, e.train_loss, e.val_loss, e.val_dis_e, e.val_a_e, e.val_stop_accuracy,
                 e.elapsed_s});
  return j;
}

std::vector<EpochRecord> HistoryFromJson(const nlohmann::json& j) {
  std::vector<EpochRecord> h;
  for (const auto& r : j) {
    EpochRecord e;
    e.epoch = r.at(0).get<int>();
    e.train_loss = r.at(1).get<double>();
    e.val_loss = r.at(2).get<double>();
    e.val_dis_e = r.at(3).get<double>();
    e.val_a_e = r.at(4).get<double>();
    e.val_stop_accuracy = r.at(5).get<double>();
    e.elapsed_s = r.at(6).get<double>();
    h.push_back(e);
  }
  return h;
}

std::string Fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

}  // namespace

SceneSplit SplitByScene(const std::vector<PlannerEpisode>& episodes, double val_fraction,
                        uint64_t seed) {
  if (!(val_fraction >= 0.0 && val_fraction <= 0.9))
    throw std::invalid_argument("--val-fraction: must be in [0, 0.9]");
  std::set<std::string> keys;
  for (const auto& e : episodes) keys.insert(e.scene_key);
  std::vector<std::string> scenes(keys.begin(), keys.end());
  Rng rng = Rng(seed).Fork("planner-val-split");
  Shuffle(scenes, rng);
  int n_val = static_cast<int>(std::lround(val_fraction * scenes.size()));
  if (val_fraction > 0 && n_val == 0 && scenes.size() >= 2) n_val = 1;
  const std::set<std::string> val(scenes.begin(), scenes.begin() + n_val);
  SceneSplit s;
  s.val_scenes = n_val;
  s.train_scenes = static_cast<int>(scenes.size()) - n_val;
  for (size_t i = 0; i < episodes.size(); ++i)
    (val.count(episodes[i].scene_key) ? s.val : s.train).push_back(static_cast<int>(i));
  return s;
}

namespace {

// Every channel of every frame of `out` (a copy of `in`) read from `in` at source(r, c): the
// (row, column) of the square image that lands at (r, c).
template <typename Source>
void RemapFrames(const PlannerSample& in, int image_size, Source source, PlannerSample& out) {
  const int s = image_size;
  for (size_t f = 0; f < in.frames.size(); ++f) {
    const std::vector<float>& src = in.frames[f];
    std::vector<float>& dst = out.frames[f];
    const int channels = static_cast<int>(src.size() / (static_cast<size_t>(s) * s));
    for (int ch = 0; ch < channels; ++ch)
      for (int r = 0; r < s; ++r)
        for (int c = 0; c < s; ++c) {
          const auto [sr, sc] = source(r, c);
          dst[(static_cast<size_t>(ch) * s + r) * s + c] =
              src[(static_cast<size_t>(ch) * s + sr) * s + sc];
        }
  }
}

}  // namespace

PlannerSample FlipSample(const PlannerSample& in, bool horizontal, bool vertical, int image_size) {
  PlannerSample out = in;
  if (!horizontal && !vertical) return out;
  const int s = image_size;
  RemapFrames(
      in, s,
      [&](int r, int c) {
        return std::pair{vertical ? s - 1 - r : r, horizontal ? s - 1 - c : c};
      },
      out);
  for (PlannerAction& a : out.actions) {
    if (a.stop) continue;
    // Direction d points along angle 45 d in (u, v): mirroring u maps it to 180 - angle,
    // mirroring v to -angle.
    if (horizontal) {
      a.grid_x = kGridCells - 1 - a.grid_x;
      a.direction = (kDirections + 4 - a.direction) % kDirections;
    }
    if (vertical) {
      a.grid_y = kGridCells - 1 - a.grid_y;
      a.direction = (kDirections - a.direction) % kDirections;
    }
  }
  return out;
}

PlannerSample TransposeSample(const PlannerSample& in, int image_size) {
  PlannerSample out = in;
  RemapFrames(
      in, image_size,
      [](int r, int c) {
        return std::pair{c, r};
      },
      out);
  // Direction d points along angle 45 d in (u, v); swapping u and v maps it to 90 - angle.
  for (PlannerAction& a : out.actions) {
    if (a.stop) continue;
    std::swap(a.grid_x, a.grid_y);
    a.direction = (kDirections + 2 - a.direction) % kDirections;
  }
  return out;
}

std::string CheckpointPath(const std::string& model_path) { return model_path + ".ckpt"; }

std::string CurvePath(const std::string& model_path) {
  fs::path p(model_path);
  if (p.extension() == ".pt") p.replace_extension("");
  return p.string() + ".curve.png";
}

void WriteTrainingCurve(const std::vector<EpochRecord>& h, const std::string& title,
                        const std::string& path) {
  const int w = 900, hgt = 420, pad = 50, panel = (w - 3 * pad) / 2;
  cv::Mat img(hgt, w, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(img, title, {pad, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.55, {0, 0, 0}, 1, cv::LINE_AA);
  auto draw_panel = [&](int x0, const std::string& name,
                        const std::vector<std::pair<std::string, std::vector<double>>>& series,
                        const std::vector<cv::Scalar>& colours) {
    const int y0 = pad, ph = hgt - 2 * pad;
    double ymax = 1e-9;
    for (const auto& [n, s] : series)
      for (double v : s)
        if (std::isfinite(v)) ymax = std::max(ymax, v);
    ymax *= 1.05;
    cv::rectangle(img, {x0, y0}, {x0 + panel, y0 + ph}, {0, 0, 0});
    cv::putText(img, name, {x0, y0 - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
    cv::putText(img, Fmt("%.2f", ymax), {x0 - 45, y0 + 10}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                {0, 0, 0}, 1, cv::LINE_AA);
    cv::putText(img, "0", {x0 - 15, y0 + ph}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1,
                cv::LINE_AA);
    cv::putText(img, "epoch " + std::to_string(h.empty() ? 0 : h.back().epoch),
                {x0 + panel - 80, y0 + ph + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1,
                cv::LINE_AA);
    for (size_t k = 0; k < series.size(); ++k) {
      const auto& s = series[k].second;
      std::vector<cv::Point> pts;
      for (size_t i = 0; i < s.size(); ++i) {
        const double fx = s.size() > 1 ? double(i) / (s.size() - 1) : 0.0;
        pts.emplace_back(x0 + static_cast<int>(fx * panel),
                         y0 + ph - static_cast<int>(std::clamp(s[i] / ymax, 0.0, 1.0) * ph));
      }
      if (pts.size() > 1) cv::polylines(img, pts, false, colours[k], 2, cv::LINE_AA);
      if (pts.size() == 1) cv::circle(img, pts[0], 3, colours[k], -1);
      cv::putText(img, series[k].first, {x0 + 10, y0 + 18 + 16 * static_cast<int>(k)},
                  cv::FONT_HERSHEY_SIMPLEX, 0.45, colours[k], 1, cv::LINE_AA);
    }
  };
  std::vector<double> tl, vl, de, ae;
  for (const auto& e : h) {
    tl.push_back(e.train_loss);
    vl.push_back(e.val_loss);
    de.push_back(e.val_dis_e);
    ae.push_back(e.val_a_e);
  }
  draw_panel(pad, "loss (0.25 x + 0.25 y + 0.5 o)", {{"train", tl}, {"validation", vl}},
             {{200, 80, 0}, {0, 0, 220}});
  draw_panel(2 * pad + panel, "validation imitation error", {{"dis_e", de}, {"a_e", ae}},
             {{0, 150, 0}, {0, 120, 240}});
  if (!cv::imwrite(path, img)) throw std::runtime_error(path + ": cannot write");
}

TrainPlannerReport TrainPlanner(const TrainPlannerOptions& o,
                                const std::function<void(const std::string&)>& log_fn) {
  auto log = [&](const std::string& s) {
    if (log_fn) log_fn(s);
  };
  CheckEncoderName(o.encoder);
  if (o.out.empty()) throw std::invalid_argument("--out: required");
  if (o.epochs < 1) throw std::invalid_argument("--epochs: must be at least 1");
  if (o.minutes < 0) throw std::invalid_argument("--minutes: must not be negative");
  if (o.batch_size < 1) throw std::invalid_argument("--batch-size: must be at least 1");
  if (o.patience < 1) throw std::invalid_argument("--patience: must be at least 1");
  if (!(o.learning_rate > 0)) throw std::invalid_argument("--lr: must be positive");
  if (!(o.cell_sigma >= 0)) throw std::invalid_argument("--cell-sigma: must not be negative");
  if (!(o.stop_weight > 0) || !(o.stop_weight <= 1e3)) {
    throw std::invalid_argument("--stop-weight: must be in (0, 1000]");
  }
  SetTorchThreads(o.threads);

  const auto load_start = Clock::now();
  const std::vector<PlannerEpisode> episodes = ReadPlannerEpisodes(o.data_dirs);
  const SceneSplit split = SplitByScene(episodes, o.val_fraction, o.seed);
  if (split.train.empty()) throw std::invalid_argument("--data: no training episode");
  std::vector<std::string> texts;
  for (int i : split.train) texts.push_back(episodes[i].question_text);

  TrainPlannerReport rep;
  rep.model_path = o.out;
  rep.checkpoint_path = CheckpointPath(o.out);
  rep.curve_path = CurvePath(o.out);
  rep.train_episodes = static_cast<int>(split.train.size());
  rep.val_episodes = static_cast<int>(split.val.size());
  rep.train_scenes = split.train_scenes;
  rep.val_scenes = split.val_scenes;
  const nlohmann::json fingerprint = Fingerprint(o, episodes.size());

  PlannerModelConfig cfg = o.model;
  cfg.encoder = o.encoder;
  cfg.vocabulary = Vocabulary::Build(texts);
  std::optional<PlannerModel> model;
  int start_epoch = 0, bad_epochs = 0;
  double prior_seconds = 0;
  if (o.resume && fs::exists(rep.checkpoint_path)) {
    std::string state_text;
    model.emplace(PlannerModel::LoadCheckpoint(rep.checkpoint_path, &state_text));
    const nlohmann::json state = nlohmann::json::parse(state_text);
    if (state.at("fingerprint") != fingerprint)
      throw std::invalid_argument(
          "--out: " + rep.checkpoint_path +
          " was written by another training configuration (data, encoder, seed or "
          "hyper-parameters differ); delete it or choose another --out");
    rep.history = HistoryFromJson(state.at("history"));
    rep.best_epoch = state.at("best_epoch").get<int>();
    rep.best_val_loss = state.at("best_val_loss").get<double>();
    bad_epochs = state.at("bad_epochs").get<int>();
    prior_seconds = state.at("train_seconds").get<double>();
    start_epoch = static_cast<int>(rep.history.size());
    rep.resumed = true;
    // A finished run stays finished unless it stopped at a limit that is now higher.
    const std::string why = state.value("stop_reason", "");
    const bool more_epochs = start_epoch < o.epochs;
    const size_t n = rep.history.size();
    const double last_epoch_s =
        n == 0 ? 0.0 : rep.history[n - 1].elapsed_s - (n > 1 ? rep.history[n - 2].elapsed_s : 0.0);
    const bool more_time = o.minutes == 0 || prior_seconds + last_epoch_s <= o.minutes * 60.0;
    const bool can_continue = (why == "epochs" || why == "minutes") && more_epochs && more_time;
    if (state.value("finished", false) && !can_continue) {
      rep.already_finished = true;
      rep.stop_reason = state.value("stop_reason", "");
      rep.train_seconds = prior_seconds;
      rep.parameters = model->ParameterCount();
      log("already finished (" + rep.stop_reason + ") at epoch " + std::to_string(start_epoch) +
          "; delete " + rep.checkpoint_path + " to train again");
      return rep;
    }
    log("resuming from " + rep.checkpoint_path + " after epoch " + std::to_string(start_epoch));
  } else {
    model.emplace(cfg, o.seed);
  }
  rep.parameters = model->ParameterCount();
  const Vocabulary& vocab = model->config().vocabulary;
  const int side = model->config().image_size;

  log("loading " + std::to_string(episodes.size()) + " episodes (" +
      std::to_string(split.train.size()) + " train / " + std::to_string(split.val.size()) +
      " validation, " + std::to_string(split.train_scenes) + " / " +
      std::to_string(split.val_scenes) + " scenes)");
  std::vector<PlannerSample> train, val;
  for (int i : split.train) train.push_back(MakeSample(episodes[i], model->config()));
  for (int i : split.val) val.push_back(MakeSample(episodes[i], model->config()));
  for (const auto& s : train) rep.train_steps += static_cast<int>(s.actions.size());
  rep.load_seconds = std::chrono::duration<double>(Clock::now() - load_start).count();
  log("loaded in " + Fmt("%.1f", rep.load_seconds) + " s; " + std::to_string(rep.train_steps) +
      " training steps; model " + o.encoder + ", " + std::to_string(rep.parameters) +
      " parameters, " + std::to_string(vocab.size()) + " words");
  std::vector<const PlannerSample*> val_ptrs;
  for (const auto& s : val) val_ptrs.push_back(&s);

  TrainHyper hyper;
  hyper.learning_rate = o.learning_rate;
  hyper.cell_sigma = o.cell_sigma;
  hyper.weight_decay = o.weight_decay;
  hyper.stop_weight = o.stop_weight;
  const auto run_start = Clock::now();
  auto elapsed = [&] {
    return prior_seconds + std::chrono::duration<double>(Clock::now() - run_start).count();
  };
  const double budget_s = o.minutes * 60.0;
  rep.stop_reason = "epochs";
  for (int epoch = start_epoch; epoch < o.epochs; ++epoch) {
    const double epoch_start = elapsed();
    std::vector<int> order(train.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    Rng rng = Rng(o.seed).Fork("planner-epoch").Fork(static_cast<uint64_t>(epoch));
    Shuffle(order, rng);
    double loss_sum = 0;
    int batches = 0;
    for (size_t b = 0; b < order.size(); b += o.batch_size) {
      std::vector<PlannerSample> flipped;
      std::vector<const PlannerSample*> batch;
      const size_t end = std::min(order.size(), b + o.batch_size);
      flipped.reserve(end - b);
      for (size_t i = b; i < end; ++i) {
        const PlannerSample& s = train[order[i]];
        if (o.augment) {
          Rng frng = rng.Fork(static_cast<uint64_t>(order[i]));
          const bool h = frng.Bernoulli(0.5), v = frng.Bernoulli(0.5);
          const bool t = o.augment_transpose && frng.Bernoulli(0.5);
          flipped.push_back(t ? FlipSample(TransposeSample(s, side), h, v, side)
                              : FlipSample(s, h, v, side));
          batch.push_back(&flipped.back());
        } else {
          batch.push_back(&s);
        }
      }
      loss_sum += model->TrainStep(batch, hyper).total;
      ++batches;
    }
    EpochRecord rec;
    rec.epoch = epoch + 1;
    rec.train_loss = batches ? loss_sum / batches : 0;
    if (!val_ptrs.empty()) {
      double vl = 0;
      size_t n = 0;
      for (size_t i = 0; i < val_ptrs.size(); i += 64) {
        const std::vector<const PlannerSample*> part(
            val_ptrs.begin() + i, val_ptrs.begin() + std::min(val_ptrs.size(), i + 64));
        vl += model->Loss(part, o.cell_sigma, o.stop_weight).total * part.size();
        n += part.size();
      }
      rec.val_loss = vl / n;
      const ImitationMetrics m = EvaluateImitation(*model, val_ptrs, 64);
      rec.val_dis_e = m.dis_e();
      rec.val_a_e = m.a_e();
      rec.val_stop_accuracy = m.stop_accuracy();
    } else {
      rec.val_loss = rec.train_loss;
    }
    rec.elapsed_s = elapsed();
    rep.history.push_back(rec);
    const bool better = rep.best_epoch == 0 || rec.val_loss < rep.best_val_loss;
    if (better) {
      rep.best_epoch = rec.epoch;
      rep.best_val_loss = rec.val_loss;
      bad_epochs = 0;
      model->Save(o.out);
    } else {
      ++bad_epochs;
    }
    const double epoch_s = rec.elapsed_s - epoch_start;
    const double mean_epoch_s = rec.elapsed_s / static_cast<double>(rep.history.size());
    double eta_s = mean_epoch_s * (o.epochs - rec.epoch);
    if (budget_s > 0) eta_s = std::min(eta_s, std::max(0.0, budget_s - rec.elapsed_s));
    bool stop = false;
    if (bad_epochs >= o.patience) {
      rep.stop_reason = "patience";
      stop = true;
    } else if (budget_s > 0 && rec.elapsed_s + epoch_s > budget_s) {
      rep.stop_reason = "minutes";
      stop = true;
    } else if (rec.epoch >= o.epochs) {
      rep.stop_reason = "epochs";
      stop = true;
    }
    log("[train planner " + o.encoder + "] epoch " + std::to_string(rec.epoch) + "/" +
        std::to_string(o.epochs) + "  loss " + Fmt("%.4f", rec.train_loss) + "  val loss " +
        Fmt("%.4f", rec.val_loss) + "  val dis_e " + Fmt("%.4f", rec.val_dis_e) + "  a_e " +
        Fmt("%.4f", rec.val_a_e) + "  stop acc " + Fmt("%.3f", rec.val_stop_accuracy) +
        (better ? "  *best*" : "") + "  " + Fmt("%.1f", epoch_s) + " s/epoch  ETA " +
        Fmt("%.1f", stop ? 0.0 : eta_s / 60.0) + " min");
    nlohmann::json state = {{"fingerprint", fingerprint},
                            {"history", HistoryJson(rep.history)},
                            {"best_epoch", rep.best_epoch},
                            {"best_val_loss", rep.best_val_loss},
                            {"bad_epochs", bad_epochs},
                            {"train_seconds", rec.elapsed_s},
                            {"finished", stop},
                            {"stop_reason", stop ? rep.stop_reason : ""}};
    model->SaveCheckpoint(rep.checkpoint_path, state.dump());
    WriteTrainingCurve(rep.history,
                       "planner " + o.encoder + " seed " + std::to_string(o.seed) +
                           ", best epoch " + std::to_string(rep.best_epoch),
                       rep.curve_path);
    if (stop) break;
  }
  rep.train_seconds = elapsed();
  log("done (" + rep.stop_reason + "): best epoch " + std::to_string(rep.best_epoch) +
      " val loss " + Fmt("%.4f", rep.best_val_loss) + ", " + Fmt("%.1f", rep.train_seconds) +
      " s of training; model " + o.out + ", curve " + rep.curve_path);
  return rep;
}

}  // namespace mqa::planner::learned
