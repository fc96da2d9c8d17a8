#include "components/perception/learned/segmenter.h"

#include <torch/torch.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "components/perception/learned/segmenter_input.h"
#include "components/perception/learned/segmenter_io.h"
#include "components/perception/learned/segmenter_net.h"

namespace mqa::perception {

namespace {

using nlohmann::json;

// The metadata's name of each input encoding (segmenter_input.h).
constexpr const char* kInputRgbHeight = "rgb-height-v1";
constexpr const char* kInputRgbHeightRelief = "rgb-height-relief-v1";

std::string MetaJson(const SegmenterInfo& info) {
  json j;
  j["format"] = "mqa-segmenter";
  j["version"] = info.version;
  j["categories"] = info.categories;
  j["width"] = info.width;
  j["height"] = info.height;
  j["stride"] = info.stride;
  j["base_channels"] = info.base_channels;
  if (info.deep_channels > 0) j["deep_channels"] = info.deep_channels;
  j["input"] = info.input_channels == kSegmenterReliefInputChannels ? kInputRgbHeightRelief
                                                                    : kInputRgbHeight;
  if (info.symmetries > 1) j["symmetries"] = info.symmetries;
  j["grouping"] = {{"centre_threshold", info.grouping.centre_threshold},
                   {"nms_radius", info.grouping.nms_radius},
                   {"min_area_px", info.grouping.min_area_px}};
  if (info.grouping.min_score > 0) j["grouping"]["min_score"] = info.grouping.min_score;
  if (info.grouping.class_vote_slack_px > 0) {
    j["grouping"]["class_vote_slack_px"] = info.grouping.class_vote_slack_px;
  }
  if (info.grouping.island_min_px > 0) {
    j["grouping"]["island_min_px"] = info.grouping.island_min_px;
    j["grouping"]["island_join_px"] = info.grouping.island_join_px;
    j["grouping"]["island_min_centre"] = info.grouping.island_min_centre;
    j["grouping"]["island_min_semantic"] = info.grouping.island_min_semantic;
  }
  // Per-category values by category name, so that the file says which is which (the bias:
  // only its nonzero entries; none at all: no key).
  const auto by_category = [&](const char* key, const auto& values, bool skip_zero) {
    json by = json::object();
    for (size_t k = 0; k < values.size() && k < info.categories.size(); ++k) {
      if (!skip_zero || values[k] != 0) by[info.categories[k]] = values[k];
    }
    if (!by.empty()) j["grouping"][key] = by;
  };
  by_category("min_score_by_category", info.grouping.min_score_by_category, false);
  by_category("min_area_px_by_category", info.grouping.min_area_px_by_category, false);
  // Step 0's semantic log bias.
  by_category("semantic_log_bias", info.grouping.semantic_log_bias, true);
  // The shape prior: by category name, [log area mean, sd, log elongation mean, sd].
  if (info.grouping.shape_weight > 0 && !info.grouping.category_shapes.empty()) {
    json by = json::object();
    for (size_t k = 0; k < info.grouping.category_shapes.size() && k < info.categories.size();
         ++k) {
      const CategoryShape& c = info.grouping.category_shapes[k];
      by[info.categories[k]] = {c.log_area_mean, c.log_area_sd, c.log_elongation_mean,
                                c.log_elongation_sd};
    }
    j["grouping"]["shape_weight"] = info.grouping.shape_weight;
    j["grouping"]["category_shapes"] = by;
  }
  return j.dump();
}

}  // namespace

void SaveSegmenterModel(net::SegmenterNet& model, const SegmenterInfo& info,
                        const std::string& path) {
  torch::serialize::OutputArchive archive;
  model->save(archive);
  archive.write("meta", c10::IValue(MetaJson(info)));
  const std::string tmp = path + ".tmp";
  archive.save_to(tmp);
  std::filesystem::rename(tmp, path);
}

net::SegmenterNet LoadSegmenterModel(const std::string& path, SegmenterInfo* info_out) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::runtime_error("model file '" + path + "' not found");
  }
  torch::serialize::InputArchive archive;
  SegmenterInfo info;
  try {
    archive.load_from(path);
    c10::IValue meta;
    if (!archive.try_read("meta", meta) || !meta.isString()) {
      throw std::runtime_error("no segmenter metadata");
    }
    const json j = json::parse(meta.toStringRef());
    if (j.at("format").get<std::string>() != "mqa-segmenter") {
      throw std::runtime_error("not a segmenter model (format '" +
                               j.at("format").get<std::string>() + "')");
    }
    info.version = j.at("version").get<int>();
    if (info.version < kOldestSegmenterModelVersion || info.version > kSegmenterModelVersion) {
      throw std::runtime_error("segmenter model version " + std::to_string(info.version) +
                               " (this build reads " +
                               std::to_string(kOldestSegmenterModelVersion) + " to " +
                               std::to_string(kSegmenterModelVersion) + ")");
    }
    info.categories = j.at("categories").get<std::vector<std::string>>();
    info.width = j.at("width").get<int>();
    info.height = j.at("height").get<int>();
    info.stride = j.at("stride").get<int>();
    info.base_channels = j.at("base_channels").get<int>();
    info.deep_channels = j.value("deep_channels", 0);
    info.symmetries = j.value("symmetries", 1);
    if (!IsSegmenterSymmetryCount(info.symmetries)) {
      throw std::runtime_error("symmetries: expected 1, 2, 4 or 8, got " +
                               std::to_string(info.symmetries));
    }
    const std::string input = j.value("input", std::string(kInputRgbHeight));
    if (input == kInputRgbHeight) {
      info.input_channels = kSegmenterInputChannels;
    } else if (input == kInputRgbHeightRelief) {
      info.input_channels = kSegmenterReliefInputChannels;
    } else {
      throw std::runtime_error("input: unknown encoding '" + input + "' (this build reads " +
                               kInputRgbHeight + " and " + kInputRgbHeightRelief + ")");
    }
    if (j.contains("grouping")) {
      const json& g = j.at("grouping");
      info.grouping.centre_threshold = g.at("centre_threshold").get<float>();
      info.grouping.nms_radius = g.at("nms_radius").get<int>();
      info.grouping.min_area_px = g.at("min_area_px").get<int>();
      // An optional scalar of the grouping: `fallback` when absent, else within [lo, hi].
      const auto read = [&g](const char* key, auto fallback, double lo, double hi) {
        const auto value = g.value(key, fallback);
        if (!(value >= lo && value <= hi)) {
          std::ostringstream range;
          range << "grouping." << key << ": expected " << lo << ".." << hi;
          throw std::runtime_error(range.str());
        }
        return value;
      };
      const GroupingOptions defaults;
      info.grouping.min_score = read("min_score", 0.0, 0, 1);
      info.grouping.class_vote_slack_px = read("class_vote_slack_px", 0.0f, 0, 100);
      info.grouping.island_min_px = read("island_min_px", 0, 0, 10000);
      info.grouping.island_join_px = read("island_join_px", defaults.island_join_px, 0, 100);
      info.grouping.island_min_centre = read("island_min_centre", defaults.island_min_centre, 0, 1);
      info.grouping.island_min_semantic =
          read("island_min_semantic", defaults.island_min_semantic, 0, 1);
      if (g.contains("min_score_by_category")) {
        const json& by = g.at("min_score_by_category");
        for (const std::string& c : info.categories) {
          const double m = by.contains(c) ? by.at(c).get<double>() : info.grouping.min_score;
          if (!(m >= 0 && m <= 1)) {
            throw std::runtime_error("grouping.min_score_by_category." + c + ": expected 0..1");
          }
          info.grouping.min_score_by_category.push_back(m);
        }
      }
      if (g.contains("semantic_log_bias")) {
        const json& by = g.at("semantic_log_bias");
        const std::vector<std::string>& categories = info.categories;
        for (const auto& [name, value] : by.items()) {
          if (std::find(categories.begin(), categories.end(), name) == categories.end()) {
            throw std::runtime_error("grouping.semantic_log_bias." + name +
                                     ": not a category of the model");
          }
          if (!value.is_number() || !(std::fabs(value.get<double>()) <= 10)) {
            throw std::runtime_error("grouping.semantic_log_bias." + name + ": expected -10..10");
          }
        }
        for (const std::string& c : categories)
          info.grouping.semantic_log_bias.push_back(by.value(c, 0.0f));
      }
      if (g.contains("min_area_px_by_category")) {
        const json& by = g.at("min_area_px_by_category");
        for (const std::string& c : info.categories)
          info.grouping.min_area_px_by_category.push_back(
              by.contains(c) ? by.at(c).get<int>() : info.grouping.min_area_px);
      }
      if (g.contains("category_shapes")) {
        info.grouping.shape_weight = g.at("shape_weight").get<double>();
        const json& by = g.at("category_shapes");
        for (const std::string& c : info.categories) {
          CategoryShape shape;  // a category the tuning never matched: a flat prior
          shape.log_area_sd = shape.log_elongation_sd = 1e3;
          if (by.contains(c)) {
            const std::vector<double> v = by.at(c).get<std::vector<double>>();
            if (v.size() != 4 || !(v[1] > 0) || !(v[3] > 0)) {
              throw std::runtime_error("category_shapes." + c +
                                       ": expected [mean, sd > 0, mean, sd > 0]");
            }
            shape = {v[0], v[1], v[2], v[3]};
          }
          info.grouping.category_shapes.push_back(shape);
        }
        if (!(info.grouping.shape_weight >= 0)) throw std::runtime_error("shape_weight < 0");
      }
    }
    if (info.categories.empty() || info.categories.size() > 250 || info.width <= 0 ||
        info.height <= 0 || info.base_channels <= 0 || info.deep_channels < 0 ||
        info.deep_channels > kMaxDeepChannels) {
      throw std::runtime_error("invalid segmenter metadata");
    }
    if (info.stride != net::InstanceStride(info.version)) {
      throw std::runtime_error("stride " + std::to_string(info.stride) + " for model version " +
                               std::to_string(info.version) + " (expected " +
                               std::to_string(net::InstanceStride(info.version)) + ")");
    }
    net::SegmenterNet model(static_cast<int>(info.categories.size()), info.base_channels,
                            info.version, info.input_channels, info.deep_channels);
    model->load(archive);
    // load() takes the tensors' shapes from the file: weights over another number of input
    // channels than the metadata's "input" would fail only at the first frame.
    if (model->stem->conv->weight.size(1) != info.input_channels ||
        model->e1a->conv->weight.size(1) != info.input_channels) {
      throw std::runtime_error("input: the metadata says " + std::to_string(info.input_channels) +
                               " input channels, the weights read " +
                               std::to_string(model->stem->conv->weight.size(1)));
    }
    const int deep = net::DeepWidth(info.base_channels, info.deep_channels);
    if (model->e3a->conv->weight.size(0) != deep) {
      throw std::runtime_error("deep_channels: the metadata says " + std::to_string(deep) +
                               " channels at 1/8, the weights have " +
                               std::to_string(model->e3a->conv->weight.size(0)));
    }
    info.parameters = 0;
    for (const torch::Tensor& p : model->parameters()) info.parameters += p.numel();
    if (info_out != nullptr) *info_out = info;
    return model;
  } catch (const c10::Error& e) {
    throw std::runtime_error("cannot load model file '" + path +
                             "': " + e.what_without_backtrace());
  } catch (const json::exception& e) {
    throw std::runtime_error("cannot load model file '" + path + "': metadata: " + e.what());
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    if (what.rfind("cannot load model file", 0) == 0) throw;
    throw std::runtime_error("cannot load model file '" + path + "': " + what);
  }
}

void WriteSegmenterGrouping(const std::string& model_path, const GroupingOptions& grouping,
                            int symmetries, const std::string& out_path) {
  if (!IsSegmenterSymmetryCount(symmetries)) {
    throw std::invalid_argument("symmetries: expected 1, 2, 4 or 8, got " +
                                std::to_string(symmetries));
  }
  SegmenterInfo info;
  net::SegmenterNet model = LoadSegmenterModel(model_path, &info);
  info.grouping = grouping;
  info.symmetries = symmetries;
  SaveSegmenterModel(model, info, out_path);
}

struct Segmenter::Impl {
  net::SegmenterNet model{nullptr};
  SegmenterInfo info;
  SegmenterInputBuffer input;  // reused between frames
};

Segmenter::Segmenter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Segmenter::~Segmenter() = default;

std::unique_ptr<Segmenter> Segmenter::Load(const std::string& path) {
  auto impl = std::make_unique<Impl>();
  impl->model = LoadSegmenterModel(path, &impl->info);
  impl->model->eval();
  // Inference runs channels-last (NHWC): oneDNN's convolutions are 1.3-1.6x faster so
  // (README, Benchmarks). RunSegmenterNet gives the input the weights' layout; training
  // keeps torch's default layout.
  {
    c10::InferenceMode guard;
    for (torch::Tensor& p : impl->model->parameters()) {
      if (p.dim() == 4) p.set_data(p.contiguous(at::MemoryFormat::ChannelsLast));
    }
  }
  auto segmenter = std::unique_ptr<Segmenter>(new Segmenter(std::move(impl)));
  segmenter->symmetries_ = segmenter->impl_->info.symmetries;
  return segmenter;
}

void Segmenter::set_symmetries(int n) {
  if (n != 0 && !IsSegmenterSymmetryCount(n)) {
    throw std::invalid_argument("symmetries: expected 0 (the model's), 1, 2, 4 or 8, got " +
                                std::to_string(n));
  }
  symmetries_ = n == 0 ? impl_->info.symmetries : n;
}

const SegmenterInfo& Segmenter::info() const { return impl_->info; }

void Segmenter::Run(const uint8_t* rgb, const float* depth, SegmenterMaps& maps) {
  RunSegmenterNet(impl_->model, impl_->info, rgb, depth, impl_->input, maps,
                  {.symmetries = symmetries_, .keep_probabilities = keep_probabilities_});
}

void RunSegmenterNet(net::SegmenterNet& model, const SegmenterInfo& info, const uint8_t* rgb,
                     const float* depth, SegmenterInputBuffer& input, SegmenterMaps& maps,
                     const SegmenterRunOptions& options) {
  const int w = info.width, h = info.height, s = info.stride;
  const size_t n = static_cast<size_t>(w) * h;
  const int channels = info.input_channels;
  input.values.resize(channels * n);
  FillSegmenterInput(rgb, depth, w, h, channels, input.values.data(), input.scratch);

  c10::InferenceMode guard;
  torch::Tensor x = torch::from_blob(input.values.data(), {1, channels, h, w}, torch::kFloat32);
  // The input takes the weights' layout (channels-last in a loaded Segmenter).
  if (model->stem->conv->weight.is_contiguous(at::MemoryFormat::ChannelsLast)) {
    x = x.contiguous(at::MemoryFormat::ChannelsLast);
  }
  torch::Tensor semantic_prob, centre_map, offset_map, visible_map;
  if (!IsSegmenterSymmetryCount(options.symmetries) || (options.symmetries == 8 && w != h)) {
    throw std::invalid_argument("symmetries: " + std::to_string(options.symmetries) +
                                " views of a " + std::to_string(w) + " x " + std::to_string(h) +
                                " frame (1, 2 or 4; 8 for a square frame)");
  }
  if (options.symmetries == 1) {
    const net::SegmenterOut out = model->forward(x);
    semantic_prob = torch::softmax(out.semantic, 1);
    centre_map = out.centre;
    offset_map = out.offset;
    visible_map = out.visible;
  } else {
    // The views, as (left-right mirror first, then quarter turns counter-clockwise): 2 adds the
    // mirror; 4 the half turns of both (the half-turned mirror is the up-down mirror); 8 the
    // quarter turns of both (the diagonal mirrors among them).
    static constexpr std::array<std::pair<bool, int>, 8> kViews = {{{false, 0},
                                                                    {true, 0},
                                                                    {false, 2},
                                                                    {true, 2},
                                                                    {false, 1},
                                                                    {true, 1},
                                                                    {false, 3},
                                                                    {true, 3}}};
    const int views = options.symmetries;
    std::vector<torch::Tensor> inputs;
    for (int k = 0; k < views; ++k) {
      const auto [mirror, turns] = kViews[k];
      torch::Tensor v = mirror ? x.flip({3}) : x;
      inputs.push_back(turns == 0 ? v : torch::rot90(v, turns, {2, 3}));
    }
    torch::Tensor batch = torch::cat(inputs, 0);
    if (x.is_contiguous(at::MemoryFormat::ChannelsLast) && h > 1 && w > 1) {
      batch = batch.contiguous(at::MemoryFormat::ChannelsLast);
    }
    const net::SegmenterOut out = model->forward(batch);
    // Each view's map back in the frame: the turns undone, then the mirror.
    const auto back = [&](const torch::Tensor& t, int k) {
      const auto [mirror, turns] = kViews[k];
      torch::Tensor m = t.narrow(0, k, 1);
      if (turns != 0) m = torch::rot90(m, -turns, {2, 3});
      return mirror ? m.flip({3}) : m;
    };
    // A view's offset vector (u, v) back in the frame: each quarter turn (rot90 over H, W
    // takes the frame's (u, v) to (v, -u)) undone as (u, v) <- (-v, u), then the mirror
    // negates u.
    const auto back_offset = [&](int k) {
      const auto [mirror, turns] = kViews[k];
      torch::Tensor m = back(out.offset, k);
      torch::Tensor u = m.narrow(1, 0, 1), v = m.narrow(1, 1, 1);
      for (int t = 0; t < turns; ++t) {
        torch::Tensor nu = -v;
        v = u;
        u = nu;
      }
      if (mirror) u = -u;
      return torch::cat({u, v}, 1);
    };
    const torch::Tensor probs = torch::softmax(out.semantic, 1);
    semantic_prob = back(probs, 0);
    centre_map = back(out.centre, 0);
    visible_map = back(out.visible, 0);
    offset_map = back_offset(0);
    for (int k = 1; k < views; ++k) {
      semantic_prob = semantic_prob + back(probs, k);
      centre_map = centre_map + back(out.centre, k);
      visible_map = visible_map + back(out.visible, k);
      offset_map = offset_map + back_offset(k);
    }
    const double scale = 1.0 / views;
    semantic_prob = semantic_prob * scale;
    centre_map = centre_map * scale;
    visible_map = visible_map * scale;
    offset_map = offset_map * scale;
  }
  // Semantic (at the input size): the most likely class and its probability.
  const auto [prob, cls] = semantic_prob.max(1);
  const torch::Tensor cls8 = cls.to(torch::kUInt8).contiguous();
  const torch::Tensor probc = prob.contiguous();

  maps.width = w;
  maps.height = h;
  maps.stride = s;
  const size_t hn = static_cast<size_t>(w / s) * (h / s);
  maps.semantic.resize(n);
  maps.semantic_score.resize(n);
  maps.centre.resize(hn);
  maps.offset_u.resize(hn);
  maps.offset_v.resize(hn);
  maps.visible.resize(hn);
  std::memcpy(maps.semantic.data(), cls8.data_ptr<uint8_t>(), n);
  std::memcpy(maps.semantic_score.data(), probc.data_ptr<float>(), n * sizeof(float));
  if (options.keep_probabilities) {
    const torch::Tensor all = semantic_prob.contiguous();  // 1 x (classes + 1) x H x W
    maps.semantic_prob.resize(static_cast<size_t>(all.numel()));
    std::memcpy(maps.semantic_prob.data(), all.data_ptr<float>(),
                maps.semantic_prob.size() * sizeof(float));
  } else {
    maps.semantic_prob.clear();
  }
  const torch::Tensor centre = centre_map.contiguous();
  const torch::Tensor offset = (offset_map * net::kOffsetScale).contiguous();
  const torch::Tensor visible = visible_map.contiguous();
  std::memcpy(maps.centre.data(), centre.data_ptr<float>(), hn * sizeof(float));
  std::memcpy(maps.offset_u.data(), offset.data_ptr<float>(), hn * sizeof(float));
  std::memcpy(maps.offset_v.data(), offset.data_ptr<float>() + hn, hn * sizeof(float));
  std::memcpy(maps.visible.data(), visible.data_ptr<float>(), hn * sizeof(float));
}

}  // namespace mqa::perception
