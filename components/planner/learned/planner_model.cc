#include "components/planner/learned/planner_model.h"

#include <torch/torch.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "components/common/demand.h"

namespace mqa::planner::learned {
namespace {

constexpr const char* kFormat = "mqa-planner-model";
constexpr const char* kCheckpointFormat = "mqa-planner-checkpoint";
constexpr int kFormatVersion = 1;
constexpr int kStartCell = kGridCells;  // the last-action token at t = 0
constexpr int kStartDirection = kDirectionClasses;

template <size_t N>
int ArgMax(const std::array<float, N>& a, size_t n = N) {
  return static_cast<int>(std::max_element(a.begin(), a.begin() + n) - a.begin());
}

// The network. Inputs are built by MakeBatch below.
struct NetImpl : torch::nn::Module {
  explicit NetImpl(const PlannerModelConfig& c) : cfg(c) {
    const int s = c.image_size;
    conv1 = register_module(
        "conv1", torch::nn::Conv2d(
                     torch::nn::Conv2dOptions(c.InputChannels() + 2, 16, 5).stride(2).padding(2)));
    conv2 = register_module(
        "conv2", torch::nn::Conv2d(torch::nn::Conv2dOptions(16, 32, 3).stride(2).padding(1)));
    conv3 = register_module(
        "conv3", torch::nn::Conv2d(torch::nn::Conv2dOptions(32, 32, 3).stride(2).padding(1)));
    auto out = [](int n, int k, int st, int p) { return (n + 2 * p - k) / st + 1; };
    const int o = out(out(out(s, 5, 2, 2), 3, 2, 1), 3, 2, 1);
    image_fc = register_module("image_fc", torch::nn::Linear(32 * o * o, c.image_dim));
    words = register_module("words", torch::nn::Embedding(c.vocabulary.size(), c.word_dim));
    question = register_module(
        "question",
        torch::nn::LSTM(
            torch::nn::LSTMOptions(c.word_dim, c.question_dim).num_layers(2).batch_first(true)));
    last_x = register_module("last_x", torch::nn::Embedding(kGridCells + 1, c.action_dim));
    last_y = register_module("last_y", torch::nn::Embedding(kGridCells + 1, c.action_dim));
    last_o = register_module("last_o", torch::nn::Embedding(kDirectionClasses + 1, c.action_dim));
    state_fc = register_module(
        "state_fc", torch::nn::Linear(c.image_dim + c.question_dim + 3 * c.action_dim, c.hidden));
    if (c.encoder == "gru") {
      gru = register_module(
          "gru", torch::nn::GRU(torch::nn::GRUOptions(c.hidden, c.hidden).batch_first(true)));
    } else if (c.encoder == "lstm") {
      lstm = register_module(
          "lstm", torch::nn::LSTM(torch::nn::LSTMOptions(c.hidden, c.hidden).batch_first(true)));
    } else if (c.encoder == "rnn") {
      rnn = register_module(
          "rnn", torch::nn::RNN(torch::nn::RNNOptions(c.hidden, c.hidden).batch_first(true)));
    } else if (c.encoder == "transformer") {
      position = register_module("position", torch::nn::Embedding(c.max_steps, c.hidden));
      transformer = register_module(
          "transformer",
          torch::nn::TransformerEncoder(torch::nn::TransformerEncoderOptions(
              torch::nn::TransformerEncoderLayerOptions(c.hidden, c.transformer_heads)
                  .dim_feedforward(2 * c.hidden)
                  .dropout(0.0),
              c.transformer_layers)));
    } else {
      CheckEncoderName(c.encoder);
    }
    head_x = register_module("head_x", torch::nn::Linear(c.hidden, kGridCells));
    head_y = register_module("head_y", torch::nn::Linear(c.hidden, kGridCells));
    head_o = register_module("head_o", torch::nn::Linear(c.hidden, kDirectionClasses));
  }

  // images [N, C, S, S] -> [N, image_dim]
  torch::Tensor Image(const torch::Tensor& images) {
    const int64_t n = images.size(0), s = images.size(2);
    auto lin = torch::linspace(-1.0, 1.0, s);
    auto yy = lin.view({1, 1, s, 1}).expand({n, 1, s, s});
    auto xx = lin.view({1, 1, 1, s}).expand({n, 1, s, s});
    auto x = torch::cat({images, xx, yy}, 1);
    x = torch::relu(conv1(x));
    x = torch::relu(conv2(x));
    x = torch::relu(conv3(x));
    return torch::relu(image_fc(x.flatten(1)));
  }

  // tokens [B, L] (0-padded), lengths [B] -> [B, question_dim]
  torch::Tensor Question(const torch::Tensor& tokens, const torch::Tensor& lengths) {
    auto out = std::get<0>(question(words(tokens)));  // [B, L, H]
    auto idx = (lengths - 1).view({-1, 1, 1}).expand({out.size(0), 1, out.size(2)});
    return out.gather(1, idx).squeeze(1);
  }

  // image features [B, T, D], question [B, Q], last actions [B, T] x3 -> states [B, T, hidden]
  torch::Tensor States(const torch::Tensor& image, const torch::Tensor& q, const torch::Tensor& ax,
                       const torch::Tensor& ay, const torch::Tensor& ao) {
    const int64_t t = image.size(1);
    auto qq = q.unsqueeze(1).expand({q.size(0), t, q.size(1)});
    auto s = torch::cat({image, qq, last_x(ax), last_y(ay), last_o(ao)}, 2);
    return torch::relu(state_fc(s));
  }

  // states [B, T, hidden] -> encoded [B, T, hidden]; step t depends on steps <= t only.
  torch::Tensor Encode(const torch::Tensor& states) {
    if (gru) return std::get<0>(gru(states));
    if (lstm) return std::get<0>(lstm(states));
    if (rnn) return std::get<0>(rnn(states));
    const int64_t t = states.size(1);
    if (t > cfg.max_steps)
      throw std::invalid_argument("episode: " + std::to_string(t) +
                                  " steps is more than the transformer's max_steps " +
                                  std::to_string(cfg.max_steps));
    auto x = states + position(torch::arange(t)).unsqueeze(0);
    auto mask = torch::full({t, t}, -std::numeric_limits<float>::infinity()).triu(1);
    return transformer(x.transpose(0, 1), mask).transpose(0, 1);
  }

  PlannerModelConfig cfg;
  torch::nn::Conv2d conv1{nullptr}, conv2{nullptr}, conv3{nullptr};
  torch::nn::Linear image_fc{nullptr}, state_fc{nullptr};
  torch::nn::Embedding words{nullptr}, last_x{nullptr}, last_y{nullptr}, last_o{nullptr};
  torch::nn::LSTM question{nullptr};
  torch::nn::GRU gru{nullptr};
  torch::nn::LSTM lstm{nullptr};
  torch::nn::RNN rnn{nullptr};
  torch::nn::Embedding position{nullptr};
  torch::nn::TransformerEncoder transformer{nullptr};
  torch::nn::Linear head_x{nullptr}, head_y{nullptr}, head_o{nullptr};
};
TORCH_MODULE(Net);

struct Outputs {
  torch::Tensor x, y, o;     // [B, T, classes]
  torch::Tensor valid;       // [B, T] bool
  torch::Tensor push;        // [B, T] bool: valid and the target pushes
  torch::Tensor tx, ty, to;  // [B, T] targets
};

void CheckSample(const PlannerSample& s, const PlannerModelConfig& c) {
  if (s.frames.empty()) throw std::invalid_argument("sample: no frame");
  if (s.frames.size() != s.actions.size())
    throw std::invalid_argument("sample: frames and actions differ in number");
  if (s.tokens.empty()) throw std::invalid_argument("sample: no question token");
  const size_t n = static_cast<size_t>(c.InputChannels()) * c.image_size * c.image_size;
  for (const auto& f : s.frames)
    if (f.size() != n)
      throw std::invalid_argument("sample: frame has " + std::to_string(f.size()) +
                                  " values, the model takes " + std::to_string(n));
  for (int tok : s.tokens)
    if (tok < 0 || tok >= c.vocabulary.size())
      throw std::invalid_argument("sample: token id outside the vocabulary");
  for (const auto& a : s.actions)
    if (a.grid_x < 0 || a.grid_x >= kGridCells || a.grid_y < 0 || a.grid_y >= kGridCells ||
        a.direction < 0 || a.direction >= kDirections)
      throw std::invalid_argument("sample: action outside the grid or the directions");
}

}  // namespace

struct PlannerModel::Impl {
  explicit Impl(const PlannerModelConfig& c) : cfg(c), net(c) {}
  PlannerModelConfig cfg;
  Net net;
  std::unique_ptr<torch::optim::Adam> optimizer;
  TrainHyper hyper;

  void EnsureOptimizer(const TrainHyper& h) {
    if (optimizer && h.learning_rate == hyper.learning_rate && h.weight_decay == hyper.weight_decay)
      return;
    hyper = h;
    if (!optimizer) {
      optimizer = std::make_unique<torch::optim::Adam>(
          net->parameters(),
          torch::optim::AdamOptions(h.learning_rate).weight_decay(h.weight_decay));
      return;
    }
    for (auto& g : optimizer->param_groups()) {
      auto& o = static_cast<torch::optim::AdamOptions&>(g.options());
      o.lr(h.learning_rate);
      o.weight_decay(h.weight_decay);
    }
  }

  Outputs Forward(const std::vector<const PlannerSample*>& batch) {
    if (batch.empty()) throw std::invalid_argument("batch: empty");
    const int64_t b = static_cast<int64_t>(batch.size());
    int64_t t_max = 0, l_max = 0, n = 0;
    for (const PlannerSample* s : batch) {
      MQA_DEMAND(s != nullptr);
      CheckSample(*s, cfg);
      t_max = std::max<int64_t>(t_max, s->frames.size());
      l_max = std::max<int64_t>(l_max, s->tokens.size());
      n += s->frames.size();
    }
    const int64_t side = cfg.image_size;
    const int64_t plane = cfg.InputChannels() * side * side;
    auto images = torch::empty({n, cfg.InputChannels(), side, side});
    auto where = torch::empty({n}, torch::kLong);
    auto tokens = torch::zeros({b, l_max}, torch::kLong);
    auto lengths = torch::empty({b}, torch::kLong);
    auto ax = torch::full({b, t_max}, kStartCell, torch::kLong);
    auto ay = torch::full({b, t_max}, kStartCell, torch::kLong);
    auto ao = torch::full({b, t_max}, kStartDirection, torch::kLong);
    auto tx = torch::zeros({b, t_max}, torch::kLong);
    auto ty = torch::zeros({b, t_max}, torch::kLong);
    auto to = torch::zeros({b, t_max}, torch::kLong);
    auto valid = torch::zeros({b, t_max}, torch::kBool);
    auto push = torch::zeros({b, t_max}, torch::kBool);
    float* img = images.data_ptr<float>();
    int64_t* wh = where.data_ptr<int64_t>();
    auto tok_a = tokens.accessor<int64_t, 2>();
    auto ax_a = ax.accessor<int64_t, 2>(), ay_a = ay.accessor<int64_t, 2>(),
         ao_a = ao.accessor<int64_t, 2>();
    auto tx_a = tx.accessor<int64_t, 2>(), ty_a = ty.accessor<int64_t, 2>(),
         to_a = to.accessor<int64_t, 2>();
    auto valid_a = valid.accessor<bool, 2>(), push_a = push.accessor<bool, 2>();
    int64_t k = 0;
    for (int64_t i = 0; i < b; ++i) {
      const PlannerSample& s = *batch[i];
      for (size_t j = 0; j < s.tokens.size(); ++j) tok_a[i][j] = s.tokens[j];
      lengths[i] = static_cast<int64_t>(s.tokens.size());
      for (size_t t = 0; t < s.frames.size(); ++t, ++k) {
        std::copy(s.frames[t].begin(), s.frames[t].end(), img + k * plane);
        wh[k] = i * t_max + static_cast<int64_t>(t);
        const PlannerAction& a = s.actions[t];
        valid_a[i][t] = true;
        push_a[i][t] = !a.stop;
        tx_a[i][t] = a.grid_x;
        ty_a[i][t] = a.grid_y;
        to_a[i][t] = a.DirectionClass();
        if (t + 1 < s.frames.size()) {
          ax_a[i][t + 1] = a.stop ? kStartCell : a.grid_x;
          ay_a[i][t + 1] = a.stop ? kStartCell : a.grid_y;
          ao_a[i][t + 1] = a.DirectionClass();
        }
      }
    }
    auto feat = net->Image(images);  // [N, D]
    auto full = torch::zeros({b * t_max, feat.size(1)}).index_copy(0, where, feat);
    auto q = net->Question(tokens, lengths);
    auto states = net->States(full.view({b, t_max, -1}), q, ax, ay, ao);
    auto enc = net->Encode(states);
    Outputs out;
    out.x = net->head_x(enc);
    out.y = net->head_y(enc);
    out.o = net->head_o(enc);
    out.valid = valid;
    out.push = push;
    out.tx = tx;
    out.ty = ty;
    out.to = to;
    return out;
  }

  // Cross entropy over the masked steps; `weight` (per class, or undefined) weighs the classes.
  static torch::Tensor MaskedCe(const torch::Tensor& logits, const torch::Tensor& target,
                                const torch::Tensor& mask, const torch::Tensor& weight = {}) {
    auto m = mask.flatten();
    if (m.sum().item<int64_t>() == 0) return torch::zeros({});
    auto l = logits.flatten(0, 1).index({m});
    auto options = torch::nn::functional::CrossEntropyFuncOptions();
    if (weight.defined()) options.weight(weight);
    return torch::nn::functional::cross_entropy(l, target.flatten().index({m}), options);
  }

  // Cross entropy against a Gaussian over the cells around the target (sigma in cells).
  static torch::Tensor MaskedSoftCe(const torch::Tensor& logits, const torch::Tensor& target,
                                    const torch::Tensor& mask, double sigma) {
    if (sigma <= 0) return MaskedCe(logits, target, mask);
    auto m = mask.flatten();
    if (m.sum().item<int64_t>() == 0) return torch::zeros({});
    auto l = logits.flatten(0, 1).index({m});
    auto t = target.flatten().index({m}).to(torch::kFloat).unsqueeze(1);
    auto cells = torch::arange(l.size(1), torch::kFloat).unsqueeze(0);
    auto q = torch::exp(-(cells - t).pow(2) / (2.0 * sigma * sigma));
    q = q / q.sum(1, true);
    return -(q * torch::log_softmax(l, 1)).sum(1).mean();
  }

  std::pair<torch::Tensor, LossParts> LossOf(const Outputs& o, double cell_sigma,
                                             double stop_weight) {
    auto lx = MaskedSoftCe(o.x, o.tx, o.push, cell_sigma);
    auto ly = MaskedSoftCe(o.y, o.ty, o.push, cell_sigma);
    torch::Tensor class_weight;  // undefined at 1: the paper's unweighted loss
    if (stop_weight != 1.0) {
      class_weight = torch::ones({kDirectionClasses});
      class_weight[kStopClass] = stop_weight;
    }
    auto lo = MaskedCe(o.o, o.to, o.valid, class_weight);
    auto total = kLossWeightX * lx + kLossWeightY * ly + kLossWeightDirection * lo;
    LossParts p;
    p.total = total.item<double>();
    p.x = lx.item<double>();
    p.y = ly.item<double>();
    p.direction = lo.item<double>();
    return {total, p};
  }
};

void CheckEncoderName(const std::string& name) {
  if (std::find(kEncoderNames.begin(), kEncoderNames.end(), name) == kEncoderNames.end())
    throw std::invalid_argument("encoder: unknown '" + name +
                                "' (one of gru, lstm, rnn, transformer)");
}

std::string ConfigToJson(const PlannerModelConfig& c) {
  nlohmann::json j;
  j["encoder"] = c.encoder;
  j["image_size"] = c.image_size;
  j["image_channels"] = c.InputChannels();
  j["question_channels"] = c.question_channels;
  j["image_dim"] = c.image_dim;
  j["word_dim"] = c.word_dim;
  j["question_dim"] = c.question_dim;
  j["action_dim"] = c.action_dim;
  j["hidden"] = c.hidden;
  j["transformer_layers"] = c.transformer_layers;
  j["transformer_heads"] = c.transformer_heads;
  j["max_steps"] = c.max_steps;
  j["vocabulary"] = c.vocabulary.words();
  return j.dump();
}

PlannerModelConfig ConfigFromJson(const std::string& text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("meta: not JSON: ") + e.what());
  }
  PlannerModelConfig c;
  auto get_int = [&](const char* key, int lo, int hi) {
    if (!j.contains(key) || !j[key].is_number_integer())
      throw std::invalid_argument(std::string("meta: ") + key + ": missing or not an integer");
    const int v = j[key].get<int>();
    if (v < lo || v > hi)
      throw std::invalid_argument(std::string("meta: ") + key + ": " + std::to_string(v) +
                                  " outside " + std::to_string(lo) + ".." + std::to_string(hi));
    return v;
  };
  if (!j.contains("encoder") || !j["encoder"].is_string())
    throw std::invalid_argument("meta: encoder: missing");
  c.encoder = j["encoder"].get<std::string>();
  CheckEncoderName(c.encoder);
  // Absent in the models written before the question channels: the frame only.
  if (j.contains("question_channels")) {
    c.question_channels = get_int("question_channels", 0, kQuestionChannels);
    if (c.question_channels != 0 && c.question_channels != kQuestionChannels)
      throw std::invalid_argument("meta: question_channels: 0 or " +
                                  std::to_string(kQuestionChannels));
  }
  if (get_int("image_channels", 1, 64) != c.InputChannels())
    throw std::invalid_argument("meta: image_channels: this build reads " +
                                std::to_string(c.InputChannels()) + " (4 + question_channels)");
  c.image_size = get_int("image_size", 8, 224);
  c.image_dim = get_int("image_dim", 1, 4096);
  c.word_dim = get_int("word_dim", 1, 4096);
  c.question_dim = get_int("question_dim", 1, 4096);
  c.action_dim = get_int("action_dim", 1, 4096);
  c.hidden = get_int("hidden", 1, 4096);
  c.transformer_layers = get_int("transformer_layers", 1, 64);
  c.transformer_heads = get_int("transformer_heads", 1, 64);
  c.max_steps = get_int("max_steps", 1, 4096);
  if (!j.contains("vocabulary") || !j["vocabulary"].is_array())
    throw std::invalid_argument("meta: vocabulary: missing");
  c.vocabulary = Vocabulary::FromWords(j["vocabulary"].get<std::vector<std::string>>());
  return c;
}

int StepPrediction::BestX() const { return ArgMax(x); }
int StepPrediction::BestY() const { return ArgMax(y); }
int StepPrediction::BestDirection() const { return ArgMax(direction, kDirections); }
bool StepPrediction::Stop() const { return ArgMax(direction) == kStopClass; }
PlannerAction StepPrediction::Best() const {
  PlannerAction a;
  a.stop = Stop();
  a.grid_x = BestX();
  a.grid_y = BestY();
  a.direction = BestDirection();
  return a;
}

PlannerModel::PlannerModel(const PlannerModelConfig& config, uint64_t seed) {
  CheckEncoderName(config.encoder);
  if (config.transformer_heads <= 0 || config.hidden % config.transformer_heads != 0)
    throw std::invalid_argument("transformer_heads: must divide hidden");
  torch::manual_seed(seed);
  impl_ = std::make_unique<Impl>(config);
}
PlannerModel::~PlannerModel() = default;
PlannerModel::PlannerModel(PlannerModel&&) noexcept = default;
PlannerModel& PlannerModel::operator=(PlannerModel&&) noexcept = default;

const PlannerModelConfig& PlannerModel::config() const { return impl_->cfg; }

int64_t PlannerModel::ParameterCount() const {
  int64_t n = 0;
  for (const auto& p : impl_->net->parameters()) n += p.numel();
  return n;
}

namespace {

void SaveArchive(torch::serialize::OutputArchive& archive, const std::string& path) {
  const std::string tmp = path + ".tmp";
  try {
    archive.save_to(tmp);
  } catch (const c10::Error& e) {
    throw std::runtime_error(path + ": cannot write: " + e.what_without_backtrace());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error(path + ": cannot write: " + ec.message());
}

// Reads the archive's format and config; throws runtime_error naming the file.
PlannerModelConfig ReadHeader(torch::serialize::InputArchive& archive, const std::string& path,
                              const char* format) {
  c10::IValue v;
  if (!archive.try_read("format", v) || !v.isString() || v.toStringRef() != format)
    throw std::runtime_error("planner model '" + path + "': not a " + format + " file");
  if (!archive.try_read("version", v) || !v.isInt() || v.toInt() != kFormatVersion)
    throw std::runtime_error("planner model '" + path + "': unsupported version");
  if (!archive.try_read("meta", v) || !v.isString())
    throw std::runtime_error("planner model '" + path + "': no meta");
  try {
    return ConfigFromJson(v.toStringRef());
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("planner model '" + path + "': " + e.what());
  }
}

void OpenArchive(torch::serialize::InputArchive& archive, const std::string& path) {
  if (!std::filesystem::is_regular_file(path))
    throw std::runtime_error("planner model '" + path + "': no such file");
  try {
    archive.load_from(path);
  } catch (const c10::Error& e) {
    throw std::runtime_error("planner model '" + path +
                             "': not a readable torch archive (corrupt or truncated?)");
  }
}

}  // namespace

void PlannerModel::Save(const std::string& path) const {
  torch::serialize::OutputArchive archive, model;
  archive.write("format", c10::IValue(std::string(kFormat)));
  archive.write("version", c10::IValue(int64_t{kFormatVersion}));
  archive.write("meta", c10::IValue(ConfigToJson(impl_->cfg)));
  impl_->net->save(model);
  archive.write("model", model);
  SaveArchive(archive, path);
}

PlannerModel PlannerModel::Load(const std::string& path) {
  torch::serialize::InputArchive archive;
  OpenArchive(archive, path);
  PlannerModel m(ReadHeader(archive, path, kFormat), 0);
  try {
    torch::serialize::InputArchive model;
    archive.read("model", model);
    m.impl_->net->load(model);
  } catch (const c10::Error& e) {
    throw std::runtime_error("planner model '" + path +
                             "': weights do not match its meta (corrupt file?)");
  }
  return m;
}

void PlannerModel::SaveCheckpoint(const std::string& path, const std::string& trainer) const {
  torch::serialize::OutputArchive archive, model, optim;
  archive.write("format", c10::IValue(std::string(kCheckpointFormat)));
  archive.write("version", c10::IValue(int64_t{kFormatVersion}));
  archive.write("meta", c10::IValue(ConfigToJson(impl_->cfg)));
  archive.write("trainer", c10::IValue(trainer));
  impl_->net->save(model);
  archive.write("model", model);
  archive.write("has_optimizer", c10::IValue(impl_->optimizer != nullptr));
  if (impl_->optimizer) {
    impl_->optimizer->save(optim);
    archive.write("optimizer", optim);
    archive.write("lr", c10::IValue(impl_->hyper.learning_rate));
    archive.write("weight_decay", c10::IValue(impl_->hyper.weight_decay));
  }
  SaveArchive(archive, path);
}

PlannerModel PlannerModel::LoadCheckpoint(const std::string& path, std::string* trainer) {
  torch::serialize::InputArchive archive;
  OpenArchive(archive, path);
  PlannerModel m(ReadHeader(archive, path, kCheckpointFormat), 0);
  try {
    c10::IValue v;
    archive.read("trainer", v);
    if (trainer) *trainer = v.toStringRef();
    torch::serialize::InputArchive model;
    archive.read("model", model);
    m.impl_->net->load(model);
    archive.read("has_optimizer", v);
    if (v.toBool()) {
      TrainHyper h;
      archive.read("lr", v);
      h.learning_rate = v.toDouble();
      archive.read("weight_decay", v);
      h.weight_decay = v.toDouble();
      m.impl_->EnsureOptimizer(h);
      torch::serialize::InputArchive optim;
      archive.read("optimizer", optim);
      m.impl_->optimizer->load(optim);
    }
  } catch (const c10::Error& e) {
    throw std::runtime_error("planner checkpoint '" + path + "': corrupt (" +
                             e.what_without_backtrace() + ")");
  }
  return m;
}

namespace {
std::vector<StepPrediction> ToPredictions(const Outputs& o, int64_t i, int64_t steps) {
  auto x = o.x[i].contiguous(), y = o.y[i].contiguous(), d = o.o[i].contiguous();
  std::vector<StepPrediction> out(steps);
  for (int64_t t = 0; t < steps; ++t) {
    std::copy_n(x[t].data_ptr<float>(), kGridCells, out[t].x.begin());
    std::copy_n(y[t].data_ptr<float>(), kGridCells, out[t].y.begin());
    std::copy_n(d[t].data_ptr<float>(), kDirectionClasses, out[t].direction.begin());
  }
  return out;
}
}  // namespace

std::vector<StepPrediction> PlannerModel::Predict(const PlannerSample& sample) const {
  return PredictBatch({&sample}).front();
}

std::vector<std::vector<StepPrediction>> PlannerModel::PredictBatch(
    const std::vector<const PlannerSample*>& batch) const {
  torch::NoGradGuard no_grad;
  impl_->net->eval();
  const Outputs o = impl_->Forward(batch);
  std::vector<std::vector<StepPrediction>> out;
  for (size_t i = 0; i < batch.size(); ++i)
    out.push_back(
        ToPredictions(o, static_cast<int64_t>(i), static_cast<int64_t>(batch[i]->frames.size())));
  return out;
}

LossParts PlannerModel::Loss(const std::vector<const PlannerSample*>& batch, double cell_sigma,
                             double stop_weight) const {
  torch::NoGradGuard no_grad;
  impl_->net->eval();
  return impl_->LossOf(impl_->Forward(batch), cell_sigma, stop_weight).second;
}

LossParts PlannerModel::TrainStep(const std::vector<const PlannerSample*>& batch,
                                  const TrainHyper& hyper) {
  impl_->EnsureOptimizer(hyper);
  impl_->net->train();
  impl_->optimizer->zero_grad();
  auto [loss, parts] = impl_->LossOf(impl_->Forward(batch), hyper.cell_sigma, hyper.stop_weight);
  loss.backward();
  impl_->optimizer->step();
  return parts;
}

struct PlannerSession::State {
  torch::Tensor question;             // [1, Q]
  std::vector<torch::Tensor> states;  // [hidden] each
  PlannerAction last;
  bool committed = false;
};

PlannerSession::PlannerSession(const PlannerModel& model, const std::string& question_text)
    : model_(&model), state_(std::make_unique<State>()) {
  torch::NoGradGuard no_grad;
  auto& net = model.impl().net;
  net->eval();
  const std::vector<int> ids = model.config().vocabulary.Encode(question_text);
  auto tokens = torch::empty({1, static_cast<int64_t>(ids.size())}, torch::kLong);
  for (size_t i = 0; i < ids.size(); ++i) tokens[0][i] = ids[i];
  state_->question = net->Question(tokens, torch::full({1}, int64_t(ids.size()), torch::kLong));
}
PlannerSession::~PlannerSession() = default;

StepPrediction PlannerSession::Step(const std::vector<float>& frame) {
  torch::NoGradGuard no_grad;
  const PlannerModelConfig& c = model_->config();
  const int64_t side = c.image_size;
  if (frame.size() != static_cast<size_t>(c.InputChannels() * side * side))
    throw std::invalid_argument("frame: wrong size for the model's image input");
  auto& net = model_->impl().net;
  auto img = torch::from_blob(const_cast<float*>(frame.data()), {1, c.InputChannels(), side, side})
                 .clone();
  auto feat = net->Image(img).unsqueeze(1);  // [1, 1, D]
  if (!state_->states.empty() && !state_->committed)
    throw std::logic_error("PlannerSession: Commit the action taken after the previous Step");
  const PlannerAction& a = state_->last;
  const bool has = !state_->states.empty();
  auto ax = torch::full({1, 1}, has ? a.grid_x : kStartCell, torch::kLong);
  auto ay = torch::full({1, 1}, has ? a.grid_y : kStartCell, torch::kLong);
  auto ao = torch::full({1, 1}, has ? a.DirectionClass() : kStartDirection, torch::kLong);
  state_->states.push_back(net->States(feat, state_->question, ax, ay, ao)[0][0]);
  auto enc = net->Encode(torch::stack(state_->states).unsqueeze(0));  // [1, T, hidden]
  auto last = enc[0][enc.size(1) - 1].unsqueeze(0);
  StepPrediction p;
  auto x = net->head_x(last).contiguous(), y = net->head_y(last).contiguous(),
       o = net->head_o(last).contiguous();
  std::copy_n(x.data_ptr<float>(), kGridCells, p.x.begin());
  std::copy_n(y.data_ptr<float>(), kGridCells, p.y.begin());
  std::copy_n(o.data_ptr<float>(), kDirectionClasses, p.direction.begin());
  state_->committed = false;
  return p;
}

void PlannerSession::Commit(const PlannerAction& taken) {
  if (state_->states.empty()) throw std::logic_error("PlannerSession: Commit before Step");
  state_->last = taken;
  state_->committed = true;
}

int PlannerSession::steps() const { return static_cast<int>(state_->states.size()); }

}  // namespace mqa::planner::learned
