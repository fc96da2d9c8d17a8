#include "components/perception/learned/perception_trainer.h"

#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <ostream>
#include <stdexcept>

#include "components/common/plot/line_chart.h"
#include "components/common/random/random.h"
#include "components/common/torch/torch_threads.h"
#include "components/perception/core/instance_grouping.h"
#include "components/perception/core/instance_matching.h"
#include "components/perception/learned/segmenter_input.h"
#include "components/perception/learned/segmenter_io.h"
#include "components/perception/learned/segmenter_net.h"

namespace mqa::perception {

namespace {

namespace F = torch::nn::functional;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr int kMinInstancePx = 8;
constexpr double kSigmaPx = 4.0;  // of the centre Gaussian, full-resolution pixels
constexpr double kSeenThreshold = 0.5;
// Instances smaller than this (visible px, full resolution) weigh more in the centre and offset
// losses (small_instance_weight > 1) and the semantic loss (small_semantic_weight > 1):
// SmallInstanceWeight below. A pen (~120 px) or a key against a book (~3000 px).
constexpr double kSmallRefPx = 1000.0;

// The weight of an instance of `area` px: sqrt(kSmallRefPx / area), clamped to [1, cap].
float SmallInstanceWeight(int area, double cap) {
  return static_cast<float>(std::clamp(std::sqrt(kSmallRefPx / area), 1.0, cap));
}

// One frame's network input and targets.
struct Sample {
  std::vector<float> input;                         // 4 x H x W
  std::vector<int64_t> sem;                         // H x W
  std::vector<float> centre;                        // h x w (head)
  std::vector<float> offset;                        // 2 x h x w
  std::vector<float> offset_w, visible, visible_w;  // h x w
  std::vector<float> centre_w;                      // h x w; empty: every pixel weighs 1
  std::vector<float> sem_w;                         // H x W; empty: every pixel weighs 1
};

// The frame, augmented (same geometric transform for image, depth and ids).
void Augment(const LabelledFrame& f, bool augment, Rng& rng, cv::Mat& rgb, cv::Mat& depth,
             cv::Mat& ids) {
  rgb = f.rgb.clone();
  depth = f.depth.clone();
  ids = f.ids.clone();
  if (!augment) return;
  const int k = static_cast<int>(rng.UniformInt(0, 3));
  if (k > 0) {
    const int code = k == 1 ? cv::ROTATE_90_CLOCKWISE
                            : (k == 2 ? cv::ROTATE_180 : cv::ROTATE_90_COUNTERCLOCKWISE);
    cv::rotate(rgb, rgb, code);
    cv::rotate(depth, depth, code);
    cv::rotate(ids, ids, code);
  }
  if (rng.Bernoulli(0.5)) {
    cv::flip(rgb, rgb, 1);
    cv::flip(depth, depth, 1);
    cv::flip(ids, ids, 1);
  }
  const double alpha = rng.Uniform(0.85, 1.15), beta = rng.Uniform(-15.0, 15.0);
  rgb.convertTo(rgb, -1, alpha, beta);
  // Depth noise of 1.5 mm where there is a return.
  cv::RNG cv_rng(rng.NextU64());
  cv::Mat noise(depth.size(), CV_32FC1);
  cv_rng.fill(noise, cv::RNG::NORMAL, 0.0, 0.0015);
  const cv::Mat valid = depth > 0;
  cv::add(depth, noise, depth, valid);
}

// stride: of the instance maps (net::InstanceStride of the model version).
void MakeSample(const LabelledFrame& f, const std::map<std::string, int>& class_of, bool augment,
                Rng rng, double small_weight, double semantic_weight, int stride, int channels,
                Sample& s) {
  cv::Mat rgb, depth, ids;
  Augment(f, augment, rng, rgb, depth, ids);
  const int w = rgb.cols, h = rgb.rows, hw = w / stride, hh = h / stride;
  const size_t n = static_cast<size_t>(w) * h, hn = static_cast<size_t>(hw) * hh;
  s.input.resize(channels * n);
  FillSegmenterInput(rgb.ptr<uint8_t>(), depth.ptr<float>(), w, h, channels, s.input.data());

  // Per id: class, visible fraction, centroid of its visible pixels.
  std::map<int, std::pair<int, double>> label;  // id -> (class, visible fraction)
  for (const ObjectLabel& o : f.objects) {
    const auto it = class_of.find(o.category);
    label[o.id] = {it == class_of.end() ? 0 : it->second, o.visible_fraction};
  }
  struct Acc {
    int area = 0;
    double su = 0, sv = 0;
  };
  std::map<int, Acc> acc;
  s.sem.assign(n, 0);
  const uint16_t* id = ids.ptr<uint16_t>();
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      if (id[i] == 0) continue;
      const auto it = label.find(id[i]);
      if (it == label.end() || it->second.first == 0) continue;
      s.sem[i] = it->second.first;
      Acc& a = acc[id[i]];
      ++a.area;
      a.su += u;
      a.sv += v;
    }
  }
  // Head-resolution targets.
  s.centre.assign(hn, 0.0f);
  s.offset.assign(2 * hn, 0.0f);
  s.offset_w.assign(hn, 0.0f);
  s.visible.assign(hn, 0.0f);
  s.visible_w.assign(hn, 0.0f);
  const auto instance_weight = [&](int area) { return SmallInstanceWeight(area, small_weight); };
  // Semantic weights: a small instance's pixels weigh more, up to the option.
  if (semantic_weight > 1) {
    s.sem_w.assign(n, 1.0f);
    for (size_t i = 0; i < n; ++i) {
      if (s.sem[i] != 0) s.sem_w[i] = SmallInstanceWeight(acc.at(id[i]).area, semantic_weight);
    }
  } else {
    s.sem_w.clear();
  }
  if (small_weight > 1) {
    s.centre_w.assign(hn, 1.0f);
  } else {
    s.centre_w.clear();
  }
  for (int hv = 0; hv < hh; ++hv) {
    for (int hu = 0; hu < hw; ++hu) {
      const size_t j = static_cast<size_t>(hv) * hw + hu;
      const int u = hu * stride, v = hv * stride;
      const int obj = id[static_cast<size_t>(v) * w + u];
      const auto a = acc.find(obj);
      if (obj == 0 || a == acc.end()) continue;
      s.visible[j] = static_cast<float>(label[obj].second);
      s.visible_w[j] = 1.0f;
      if (a->second.area < kMinInstancePx) continue;
      const double cu = a->second.su / a->second.area, cv = a->second.sv / a->second.area;
      const double pu = u + 0.5 * (stride - 1), pv = v + 0.5 * (stride - 1);
      s.offset[j] = static_cast<float>((cu - pu) / net::kOffsetScale);
      s.offset[hn + j] = static_cast<float>((cv - pv) / net::kOffsetScale);
      s.offset_w[j] = instance_weight(a->second.area);  // 1 unless small_weight > 1
    }
  }
  const double sigma = kSigmaPx / stride;  // head pixels
  const int r = static_cast<int>(std::ceil(3 * sigma));
  for (const auto& [obj, a] : acc) {
    if (a.area < kMinInstancePx) continue;
    const double hcu = (a.su / a.area + 0.5) / stride - 0.5;
    const double hcv = (a.sv / a.area + 0.5) / stride - 0.5;
    const int u0 = static_cast<int>(std::lround(hcu)), v0 = static_cast<int>(std::lround(hcv));
    for (int hv = std::max(0, v0 - r); hv <= std::min(hh - 1, v0 + r); ++hv) {
      for (int hu = std::max(0, u0 - r); hu <= std::min(hw - 1, u0 + r); ++hu) {
        const double d2 = (hu - hcu) * (hu - hcu) + (hv - hcv) * (hv - hcv);
        const float g = static_cast<float>(std::exp(-d2 / (2 * sigma * sigma)));
        float& c = s.centre[static_cast<size_t>(hv) * hw + hu];
        c = std::max(c, g);
        if (small_weight > 1) {
          float& cw = s.centre_w[static_cast<size_t>(hv) * hw + hu];
          cw = std::max(cw, instance_weight(a.area));
        }
      }
    }
  }
}

struct Batch {
  torch::Tensor x, sem, centre, offset, offset_w, visible, visible_w;
  torch::Tensor centre_w;  // undefined: the plain mean squared error
  torch::Tensor sem_w;     // undefined: every pixel's cross-entropy weighs 1
};

Batch Stack(const std::vector<Sample>& samples, int w, int h, int stride) {
  const int64_t b = static_cast<int64_t>(samples.size());
  const int64_t hw = w / stride, hh = h / stride;
  const size_t n = static_cast<size_t>(w) * h, hn = static_cast<size_t>(hw * hh);
  const int64_t channels =
      samples.empty() ? kSegmenterInputChannels : static_cast<int64_t>(samples[0].input.size() / n);
  Batch out;
  out.x = torch::empty({b, channels, h, w});
  out.sem = torch::empty({b, h, w}, torch::kInt64);
  out.centre = torch::empty({b, 1, hh, hw});
  out.offset = torch::empty({b, 2, hh, hw});
  out.offset_w = torch::empty({b, 1, hh, hw});
  out.visible = torch::empty({b, 1, hh, hw});
  out.visible_w = torch::empty({b, 1, hh, hw});
  if (!samples.empty() && !samples[0].centre_w.empty()) out.centre_w = torch::empty({b, 1, hh, hw});
  if (!samples.empty() && !samples[0].sem_w.empty()) out.sem_w = torch::empty({b, h, w});
  for (int64_t k = 0; k < b; ++k) {
    const Sample& s = samples[k];
    std::copy(s.input.begin(), s.input.end(), out.x.data_ptr<float>() + k * channels * n);
    std::copy(s.sem.begin(), s.sem.end(), out.sem.data_ptr<int64_t>() + k * n);
    std::copy(s.centre.begin(), s.centre.end(), out.centre.data_ptr<float>() + k * hn);
    std::copy(s.offset.begin(), s.offset.end(), out.offset.data_ptr<float>() + k * 2 * hn);
    std::copy(s.offset_w.begin(), s.offset_w.end(), out.offset_w.data_ptr<float>() + k * hn);
    std::copy(s.visible.begin(), s.visible.end(), out.visible.data_ptr<float>() + k * hn);
    std::copy(s.visible_w.begin(), s.visible_w.end(), out.visible_w.data_ptr<float>() + k * hn);
    if (out.centre_w.defined()) {
      std::copy(s.centre_w.begin(), s.centre_w.end(), out.centre_w.data_ptr<float>() + k * hn);
    }
    if (out.sem_w.defined()) {
      std::copy(s.sem_w.begin(), s.sem_w.end(), out.sem_w.data_ptr<float>() + k * n);
    }
  }
  return out;
}

struct LossParts {
  torch::Tensor total, sem, centre, offset, visible;
};

LossParts Loss(net::SegmenterNet& model, const Batch& b) {
  const net::SegmenterOut out = model->forward(b.x);
  torch::Tensor ce =
      F::cross_entropy(out.semantic, b.sem, F::CrossEntropyFuncOptions().reduction(torch::kNone));
  // Weighted before the hardest 30 % are chosen: a small object's pixels are chosen more often.
  if (b.sem_w.defined()) ce = ce * b.sem_w;
  ce = ce.flatten();
  const int64_t k =
      std::max<int64_t>(1, static_cast<int64_t>(0.3 * static_cast<double>(ce.numel())));
  LossParts l;
  l.sem = std::get<0>(ce.topk(k)).mean();
  l.centre = b.centre_w.defined()
                 ? 200.0 * (b.centre_w * (out.centre - b.centre).square()).sum() / b.centre_w.sum()
                 : 200.0 * F::mse_loss(out.centre, b.centre);
  l.offset = ((out.offset - b.offset).abs() * b.offset_w).sum() / (2.0 * b.offset_w.sum() + 1.0);
  l.visible = ((out.visible - b.visible).abs() * b.visible_w).sum() / (b.visible_w.sum() + 1.0);
  l.total = l.sem + l.centre + l.offset + l.visible;
  return l;
}

std::string Hms(double seconds) {
  const int s = static_cast<int>(std::max(0.0, seconds));
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%02d:%02d:%02d", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

json Fingerprint(const PerceptionTrainOptions& o, const std::vector<std::string>& categories,
                 const FrameSplit& split) {
  json f = {{"seed", o.seed},
            {"epochs", o.epochs},
            {"batch", o.batch},
            {"lr", o.lr},
            {"val_fraction", o.val_fraction},
            {"base_channels", o.base_channels},
            {"augment", o.augment},
            {"init", o.init},
            {"init_bytes", o.init.empty() ? std::uintmax_t{0} : std::filesystem::file_size(o.init)},
            {"categories", categories},
            {"train_frames", split.train.size()},
            {"val_frames", split.val.size()}};
  // Only when set, so checkpoints written before the option existed still resume.
  if (o.small_instance_weight > 1) f["small_instance_weight"] = o.small_instance_weight;
  if (o.small_semantic_weight > 1) f["small_semantic_weight"] = o.small_semantic_weight;
  if (o.model_version != 3) f["model_version"] = o.model_version;
  if (o.relief) f["relief"] = true;
  if (o.deep_channels > 0) f["deep_channels"] = o.deep_channels;
  return f;
}

json ToJson(const EpochRecord& r) {
  return {
      {"epoch", r.epoch},           {"train_loss", r.train_loss},       {"val_loss", r.val_loss},
      {"val_recall", r.val_recall}, {"val_precision", r.val_precision}, {"seconds", r.seconds}};
}

EpochRecord EpochFromJson(const json& j) {
  EpochRecord r;
  r.epoch = j.at("epoch").get<int>();
  r.train_loss = j.at("train_loss").get<double>();
  r.val_loss = j.at("val_loss").get<double>();
  r.val_recall = j.at("val_recall").get<double>();
  r.val_precision = j.at("val_precision").get<double>();
  r.seconds = j.at("seconds").get<double>();
  return r;
}

void WriteCurve(const std::vector<EpochRecord>& history, const std::string& path) {
  plot::LineChart c{"perception training", "epoch", {}};
  plot::Series train{"train loss", {}, {}, false}, val{"val loss", {}, {}, false},
      rec{"val recall (vis>=0.5)", {}, {}, true}, prec{"val precision", {}, {}, true};
  for (const EpochRecord& r : history) {
    for (plot::Series* s : {&train, &val, &rec, &prec}) s->x.push_back(r.epoch + 1);
    train.y.push_back(r.train_loss);
    val.y.push_back(r.val_loss);
    rec.y.push_back(r.val_recall);
    prec.y.push_back(r.val_precision);
  }
  c.series = {train, val, rec, prec};
  plot::WriteLineChart(c, path);
}

}  // namespace

PerceptionTrainReport TrainPerception(const std::vector<LabelledFrame>& frames,
                                      const PerceptionTrainOptions& options, std::ostream& log) {
  // A deep width of 4 x base is the default network: one spelling of it (0) in the file, the
  // checkpoint's fingerprint and the warm-start check.
  PerceptionTrainOptions o = options;
  if (o.deep_channels == 4 * o.base_channels) o.deep_channels = 0;
  if (o.out.empty()) throw std::invalid_argument("--out: the model file is required");
  if (o.epochs < 1) throw std::invalid_argument("--epochs: must be >= 1");
  if (o.batch < 1) throw std::invalid_argument("--batch: must be >= 1");
  if (o.threads < 1) throw std::invalid_argument("--threads: must be >= 1");
  if (o.base_channels < 2) throw std::invalid_argument("--channels: must be >= 2");
  if (o.deep_channels < 0 || o.deep_channels > kMaxDeepChannels) {
    throw std::invalid_argument("--deep-channels: must be in [0, " +
                                std::to_string(kMaxDeepChannels) + "]");
  }
  if (!(o.small_instance_weight >= 1)) {
    throw std::invalid_argument("--small-instance-weight: must be >= 1");
  }
  if (!(o.small_semantic_weight >= 1)) {
    throw std::invalid_argument("--small-semantic-weight: must be >= 1");
  }
  if (o.model_version != 3 && o.model_version != 4) {
    throw std::invalid_argument("--model-version: must be 3 or 4, not " +
                                std::to_string(o.model_version));
  }
  if (frames.empty()) throw std::invalid_argument("--data: no labelled frames");
  const int w = frames.front().rgb.cols, h = frames.front().rgb.rows;
  if (w % 16 != 0 || h % 16 != 0) {
    throw std::invalid_argument("--data: frame size " + std::to_string(w) + "x" +
                                std::to_string(h) + " is not a multiple of 16");
  }
  for (const LabelledFrame& f : frames) {
    if (f.rgb.cols != w || f.rgb.rows != h || f.depth.size() != f.rgb.size() ||
        f.ids.size() != f.rgb.size()) {
      throw std::invalid_argument("--data: " + f.episode_id + " step " + std::to_string(f.step) +
                                  ": frames of different sizes");
    }
  }
  SetTorchThreads(o.threads);
  torch::manual_seed(o.seed);

  PerceptionTrainReport report;
  report.categories = CategoriesOf(frames);
  std::map<std::string, int> class_of;
  for (size_t k = 0; k < report.categories.size(); ++k) {
    class_of[report.categories[k]] = static_cast<int>(k) + 1;
  }
  const FrameSplit split = SplitByScene(frames, o.val_fraction, o.seed);
  if (split.train.empty())
    throw std::invalid_argument("--data: no training frames after the split");
  report.train_frames = static_cast<int>(split.train.size());
  report.val_frames = static_cast<int>(split.val.size());

  SegmenterInfo info;
  info.categories = report.categories;
  info.width = w;
  info.height = h;
  info.version = o.model_version;
  info.stride = net::InstanceStride(o.model_version);
  const int stride = info.stride;
  info.grouping.nms_radius = 6 / stride;  // 6 full-resolution pixels, as version 3's default
  info.base_channels = o.base_channels;
  info.deep_channels = o.deep_channels;
  info.input_channels = o.relief ? kSegmenterReliefInputChannels : kSegmenterInputChannels;
  net::SegmenterNet model(static_cast<int>(report.categories.size()), o.base_channels,
                          o.model_version, info.input_channels, o.deep_channels);
  // Warm start: an earlier model of the same categories, size and width, of this version or an
  // older one (version 3 into 4: the full-resolution instance refinement keeps its fresh start,
  // whose corrections are zero).
  if (!o.init.empty()) {
    SegmenterInfo from;
    net::SegmenterNet init{nullptr};
    try {
      init = LoadSegmenterModel(o.init, &from);
    } catch (const std::exception& e) {
      throw std::invalid_argument(std::string("--init: ") + e.what());
    }
    if (from.categories != report.categories) {
      throw std::invalid_argument("--init: " + o.init +
                                  " was trained on other categories than these frames'");
    }
    if (from.width != w || from.height != h) {
      throw std::invalid_argument("--init: " + o.init + " is for " + std::to_string(from.width) +
                                  "x" + std::to_string(from.height) + " frames, these are " +
                                  std::to_string(w) + "x" + std::to_string(h));
    }
    if (from.base_channels != o.base_channels) {
      throw std::invalid_argument("--init: " + o.init + " has base width " +
                                  std::to_string(from.base_channels) + ", --channels is " +
                                  std::to_string(o.base_channels));
    }
    if (from.deep_channels != o.deep_channels) {
      const auto width = [&](int deep) {
        return std::to_string(net::DeepWidth(o.base_channels, deep)) +
               (deep > 0 ? "" : " (4 x base)");
      };
      throw std::invalid_argument("--init: " + o.init + " has deep width " +
                                  width(from.deep_channels) + ", --deep-channels gives " +
                                  width(o.deep_channels));
    }
    if (from.version > o.model_version) {
      throw std::invalid_argument("--init: " + o.init + " is of model version " +
                                  std::to_string(from.version) + ", --model-version is " +
                                  std::to_string(o.model_version));
    }
    if (from.input_channels > info.input_channels) {
      throw std::invalid_argument("--init: " + o.init + " reads " +
                                  std::to_string(from.input_channels) +
                                  " input channels (pass --relief)");
    }
    // Every parameter and buffer of the same name and shape. A 4-channel file starts a
    // 5-channel model (--relief): the convolutions over the input (stem, e1a) keep their
    // weights for the first four channels and read the relief with weight zero, so the
    // warm-started model's maps are the file's until training moves them.
    int copied = 0, widened = 0, fresh = 0;
    {
      torch::NoGradGuard no_grad;
      const auto params = init->named_parameters(), buffers = init->named_buffers();
      for (auto& p : model->named_parameters()) {
        const torch::Tensor* from_p = params.find(p.key());
        torch::Tensor& to = p.value();
        if (from_p != nullptr && from_p->sizes() == to.sizes()) {
          to.copy_(*from_p);
          ++copied;
        } else if (from_p != nullptr && from_p->dim() == 4 && to.dim() == 4 &&
                   from_p->size(0) == to.size(0) && from_p->size(1) == from.input_channels &&
                   to.size(1) == info.input_channels && from_p->size(2) == to.size(2) &&
                   from_p->size(3) == to.size(3)) {
          to.zero_();
          to.narrow(1, 0, from.input_channels).copy_(*from_p);
          ++widened;
        } else {
          ++fresh;
        }
      }
      for (auto& b : model->named_buffers()) {
        const torch::Tensor* from_b = buffers.find(b.key());
        if (from_b != nullptr && from_b->sizes() == b.value().sizes()) b.value().copy_(*from_b);
      }
    }
    log << "starting from the weights of " << o.init << " (model version " << from.version
        << "): " << copied << " tensors copied, "
        << (widened > 0 ? std::to_string(widened) + " widened to the relief, " : std::string())
        << fresh << " new\n";
  }
  for (const torch::Tensor& p : model->parameters()) report.parameters += p.numel();
  info.parameters = report.parameters;
  torch::optim::AdamW optimizer(model->parameters(),
                                torch::optim::AdamWOptions(o.lr).weight_decay(1e-4));

  // Resume from the checkpoint of the same options and data.
  const std::string ckpt = o.out + ".ckpt";
  const json fingerprint = Fingerprint(o, report.categories, split);
  int start_epoch = 0;
  double best_score = -std::numeric_limits<double>::infinity();
  double elapsed_before = 0;
  if (o.resume && std::filesystem::exists(ckpt + "/state.json")) {
    std::ifstream in(ckpt + "/state.json");
    const json state = json::parse(in);
    if (state.at("fingerprint") == fingerprint) {
      torch::serialize::InputArchive weights;
      weights.load_from(ckpt + "/model.pt");
      model->load(weights);
      torch::load(optimizer, ckpt + "/optim.pt");
      start_epoch = state.at("epoch").get<int>() + 1;
      best_score = state.at("best_score").get<double>();
      report.best_epoch = state.at("best_epoch").get<int>();
      for (const json& r : state.at("history")) report.history.push_back(EpochFromJson(r));
      if (!report.history.empty()) elapsed_before = report.history.back().seconds;
      report.resumed = true;
      log << "resuming from " << ckpt << " after epoch " << start_epoch << "\n";
    } else {
      log << "checkpoint " << ckpt << " is of other options or data: starting afresh\n";
    }
  }
  log << "train perception: " << report.train_frames << " train / " << report.val_frames
      << " val frames, " << report.categories.size() << " categories, " << report.parameters
      << " parameters, " << o.threads << " thread(s), batch " << o.batch << "\n";

  const int batches = static_cast<int>((split.train.size() + o.batch - 1) / o.batch);
  const int64_t total_iters = static_cast<int64_t>(batches) * o.epochs;
  const Clock::time_point t0 = Clock::now();
  const auto seconds = [&] {
    return elapsed_before + std::chrono::duration<double>(Clock::now() - t0).count();
  };
  std::vector<Sample> samples;
  SegmenterInputBuffer scratch;
  SegmenterMaps maps;
  for (int epoch = start_epoch; epoch < o.epochs; ++epoch) {
    // The epoch's order and augmentation depend only on (seed, epoch).
    const Rng epoch_rng = Rng(o.seed).Fork("perception-train").Fork(static_cast<uint64_t>(epoch));
    std::vector<int> order = split.train;
    Rng shuffle = epoch_rng.Fork("order");
    for (size_t i = order.size(); i > 1; --i) {
      std::swap(order[i - 1],
                order[static_cast<size_t>(shuffle.UniformInt(0, static_cast<int64_t>(i) - 1))]);
    }
    model->train();
    double loss_sum = 0;
    const Clock::time_point e0 = Clock::now();
    for (int b = 0; b < batches; ++b) {
      const int64_t iter = static_cast<int64_t>(epoch) * batches + b;
      const double lr = o.lr * std::pow(1.0 - static_cast<double>(iter) / total_iters, 0.9);
      for (auto& g : optimizer.param_groups()) {
        static_cast<torch::optim::AdamWOptions&>(g.options()).lr(lr);
      }
      const size_t lo = static_cast<size_t>(b) * o.batch;
      const size_t hi = std::min(order.size(), lo + o.batch);
      samples.resize(hi - lo);
      for (size_t i = lo; i < hi; ++i) {
        MakeSample(frames[order[i]], class_of, o.augment, epoch_rng.Fork(static_cast<uint64_t>(i)),
                   o.small_instance_weight, o.small_semantic_weight, stride, info.input_channels,
                   samples[i - lo]);
      }
      const Batch batch = Stack(samples, w, h, stride);
      optimizer.zero_grad();
      const LossParts l = Loss(model, batch);
      l.total.backward();
      optimizer.step();
      loss_sum += l.total.item<double>();
      if (o.log_every_batches > 0 && ((b + 1) % o.log_every_batches == 0 || b + 1 == batches)) {
        const double per_batch = std::chrono::duration<double>(Clock::now() - e0).count() / (b + 1);
        const double left = per_batch * ((o.epochs - epoch - 1) * batches + (batches - b - 1));
        char buf[256];
        std::snprintf(buf, sizeof(buf),
                      "epoch %d/%d batch %d/%d loss %.4f (sem %.3f centre %.3f offset %.3f "
                      "visible %.3f) lr %.2e %.2f s/batch ETA %s\n",
                      epoch + 1, o.epochs, b + 1, batches, l.total.item<double>(),
                      l.sem.item<double>(), l.centre.item<double>(), l.offset.item<double>(),
                      l.visible.item<double>(), lr, per_batch, Hms(left).c_str());
        log << buf << std::flush;
      }
    }

    // Validation: loss without augmentation, and instance recall / precision.
    EpochRecord rec;
    rec.epoch = epoch;
    rec.train_loss = loss_sum / batches;
    model->eval();
    {
      torch::NoGradGuard no_grad;
      double val_loss = 0;
      int val_batches = 0;
      int truth_seen = 0, truth_seen_matched = 0, detections = 0, detections_matched = 0;
      for (size_t lo = 0; lo < split.val.size(); lo += o.batch) {
        const size_t hi = std::min(split.val.size(), lo + o.batch);
        samples.resize(hi - lo);
        for (size_t i = lo; i < hi; ++i) {
          MakeSample(frames[split.val[i]], class_of, false, Rng(0), o.small_instance_weight,
                     o.small_semantic_weight, stride, info.input_channels, samples[i - lo]);
        }
        val_loss += Loss(model, Stack(samples, w, h, stride)).total.item<double>();
        ++val_batches;
      }
      for (int fi : split.val) {
        const LabelledFrame& f = frames[fi];
        RunSegmenterNet(model, info, f.rgb.ptr<uint8_t>(), f.depth.ptr<float>(), scratch, maps);
        const std::vector<GroupedInstance> inst = GroupInstances(maps, info.grouping);
        std::vector<const graph::Mask*> masks;
        for (const GroupedInstance& g : inst) masks.push_back(&g.mask);
        std::vector<int> truth_ids;
        for (const ObjectLabel& ob : f.objects) truth_ids.push_back(ob.id);
        const InstanceMatch m = MatchInstances(masks, f.ids.ptr<uint16_t>(), w, h, truth_ids);
        for (size_t t = 0; t < truth_ids.size(); ++t) {
          if (f.objects[t].visible_fraction < kSeenThreshold || m.truth_area[t] == 0) continue;
          ++truth_seen;
          if (m.detection_of_truth[t] >= 0) ++truth_seen_matched;
        }
        detections += static_cast<int>(masks.size());
        for (int t : m.truth_of_detection) detections_matched += t >= 0 ? 1 : 0;
      }
      rec.val_loss = val_batches > 0 ? val_loss / val_batches : 0.0;
      rec.val_recall = truth_seen > 0 ? static_cast<double>(truth_seen_matched) / truth_seen : 0.0;
      rec.val_precision =
          detections > 0 ? static_cast<double>(detections_matched) / detections : 0.0;
    }
    rec.seconds = seconds();
    report.history.push_back(rec);
    char buf[256];
    std::snprintf(buf, sizeof(buf),
                  "epoch %d/%d done: train loss %.4f val loss %.4f val recall %.3f precision %.3f "
                  "(%s elapsed)\n",
                  epoch + 1, o.epochs, rec.train_loss, rec.val_loss, rec.val_recall,
                  rec.val_precision, Hms(rec.seconds).c_str());
    log << buf << std::flush;

    // The best model so far, the checkpoint, the curve.
    // Validation recall + precision; the validation loss breaks ties (a tiny or early model that
    // finds nothing yet still keeps its best epoch, not its first).
    const double score = split.val.empty()
                             ? -rec.train_loss
                             : rec.val_recall + rec.val_precision - 1e-6 * rec.val_loss;
    if (score > best_score) {
      best_score = score;
      report.best_epoch = epoch;
      SaveSegmenterModel(model, info, o.out);
    }
    std::filesystem::create_directories(ckpt);
    SaveSegmenterModel(model, info, ckpt + "/model.pt");
    torch::save(optimizer, ckpt + "/optim.pt");
    json history = json::array();
    for (const EpochRecord& r : report.history) history.push_back(ToJson(r));
    json state = {{"fingerprint", fingerprint},
                  {"epoch", epoch},
                  {"best_score", best_score},
                  {"best_epoch", report.best_epoch},
                  {"history", history}};
    {
      std::ofstream out(ckpt + "/state.json.tmp");
      out << state.dump(2) << "\n";
    }
    std::filesystem::rename(ckpt + "/state.json.tmp", ckpt + "/state.json");
    {
      std::ofstream out(o.out + ".history.json");
      out << json{{"categories", report.categories},
                  {"train_frames", report.train_frames},
                  {"val_frames", report.val_frames},
                  {"parameters", report.parameters},
                  {"best_epoch", report.best_epoch},
                  {"threads", o.threads},
                  {"history", history}}
                 .dump(2)
          << "\n";
    }
    WriteCurve(report.history, o.out + ".curve.png");
    if (o.max_minutes > 0 && seconds() > 60.0 * o.max_minutes) {
      log << "time budget of " << o.max_minutes << " min reached after epoch " << epoch + 1 << "\n";
      break;
    }
  }
  return report;
}

}  // namespace mqa::perception
