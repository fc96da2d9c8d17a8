#include "components/cli/perception_commands.h"

#include "components/cli/cli11_parse.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "components/common/config/deploy_path.h"
#include "components/common/dds/conversions.h"
#include "components/common/dds/participant.h"
#include "components/common/dds/publisher.h"
#include "components/common/dds/subscriber.h"
#include "components/common/dds/topics.h"
#include "components/common/scene_graph/mask_rle.h"
#include "components/common/stats/percentile.h"
#include "components/common/torch/torch_threads.h"
#include "components/eval/perception_eval.h"
#include "components/perception/core/detection_picture.h"
#include "components/perception/core/instance_grouping.h"
#include "components/perception/learned/frame_dataset.h"
#include "components/perception/learned/learned_detector.h"
#include "components/perception/learned/perception_trainer.h"
#include "components/perception/learned/segmenter.h"
#include "components/perception/perception_node.h"

namespace mqa::cli {

namespace {

using nlohmann::json;

std::vector<std::string> SplitDirs(const std::vector<std::string>& values) {
  std::vector<std::string> dirs;
  for (const std::string& v : values) {
    size_t start = 0;
    while (start <= v.size()) {
      const size_t comma = v.find(',', start);
      const std::string part =
          v.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      if (!part.empty()) dirs.push_back(part);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  return dirs;
}

std::string DefaultModel() { return mqa::DeployPath("models/perception.pt"); }

using stats::Median;

}  // namespace

int RunTrainPerceptionCommand(const std::vector<std::string>& args) {
  CLI::App app{"train the RGB-D instance segmenter on dataset frames", "mqa train perception"};
  std::vector<std::string> data;
  perception::PerceptionTrainOptions o;
  int max_frames = 0;
  bool no_resume = false;
  app.add_option("--data", data, "dataset directories (comma-separated or repeated)")->required();
  app.add_option("--seed", o.seed, "seed of the split, initialisation, order and augmentation")
      ->required();
  app.add_option("--out", o.out, "model file to write")->required();
  app.add_option("--epochs", o.epochs, "epochs")->check(CLI::Range(1, 10000));
  app.add_option("--minutes", o.max_minutes,
                 "stop after the epoch that passes this budget (0: none)")
      ->check(CLI::Range(0.0, 100000.0));
  app.add_option("--threads", o.threads, "torch threads (results vary with it)")
      ->check(CLI::Range(1, 64));
  app.add_option("--batch", o.batch, "frames per batch")->check(CLI::Range(1, 256));
  app.add_option("--lr", o.lr, "AdamW learning rate")->check(CLI::Range(1e-6, 1.0));
  app.add_option("--small-instance-weight", o.small_instance_weight,
                 "small instances weigh up to this much more in the centre and offset losses "
                 "(sqrt(1000 px / area), clamped; 1: every pixel alike)")
      ->check(CLI::Range(1.0, 100.0));
  app.add_option("--small-semantic-weight", o.small_semantic_weight,
                 "small instances' pixels weigh up to this much more in the semantic "
                 "cross-entropy (sqrt(1000 px / area), clamped; 1: every pixel alike)")
      ->check(CLI::Range(1.0, 100.0));
  app.add_option("--channels", o.base_channels, "base width of the network")
      ->check(CLI::Range(2, 128));
  app.add_option("--deep-channels", o.deep_channels,
                 "width of the encoder's 1/8 stage, its 1/16 stage twice it (0: 4 x --channels)")
      ->check(CLI::Range(0, perception::kMaxDeepChannels));
  app.add_option("--val-fraction", o.val_fraction, "share of scenes for validation")
      ->check(CLI::Range(0.0, 0.9));
  app.add_option("--max-frames", max_frames, "at most this many frames (0: all)")
      ->check(CLI::Range(0, 10000000));
  app.add_flag("--no-resume", no_resume, "ignore an existing checkpoint");
  app.add_option("--init", o.init,
                 "start from this model's weights (same categories, frame size, --channels and "
                 "--deep-channels; "
                 "a version-3 model may start a version-4 one)");
  app.add_option("--model-version", o.model_version,
                 "3: centre and offsets at 1/2, as the shipped weights; 4: at full resolution "
                 "(a version-3 --init starts it)")
      ->check(CLI::IsMember({3, 4}))
      ->capture_default_str();
  app.add_flag("--relief", o.relief,
               "a fifth input channel, the local relief (height minus its 9 x 9 mean; a "
               "4-channel --init starts it with the relief's weights at zero)");
  if (const auto rc = ParseCommandLine(app, args)) return *rc;
  o.resume = !no_resume;
  try {
    const std::vector<std::string> dirs = SplitDirs(data);
    std::cerr << "train perception: loading frames of " << dirs.size() << " dataset(s)\n";
    perception::FrameDatasetOptions fo;
    fo.max_frames = max_frames;
    std::vector<perception::LabelledFrame> frames;
    try {
      frames = perception::LoadLabelledFrames(dirs, fo);
    } catch (const std::exception& e) {  // a missing or malformed dataset is bad usage
      std::cerr << "mqa train perception: " << e.what() << "\n";
      return 2;
    }
    const perception::PerceptionTrainReport r = perception::TrainPerception(frames, o, std::cerr);
    if (r.history.empty()) {
      std::cerr << "train perception: nothing trained\n";
      return 1;
    }
    const perception::EpochRecord& best =
        r.history.at(static_cast<size_t>(std::max(0, r.best_epoch - (r.history.front().epoch))));
    std::printf("model %s (best epoch %d: val recall %.3f precision %.3f); curve %s.curve.png\n",
                o.out.c_str(), r.best_epoch + 1, best.val_recall, best.val_precision,
                o.out.c_str());
    return 0;
  } catch (const std::invalid_argument& e) {  // an option that does not fit: bad usage
    std::cerr << "mqa train perception: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "mqa train perception: " << e.what() << "\n";
    return 1;
  }
}

int RunEvalPerceptionCommand(const std::vector<std::string>& args) {
  CLI::App app{"the learned detector against the truth of dataset frames", "mqa eval perception"};
  std::vector<std::string> data;
  eval::PerceptionEvalOptions o;
  o.model = DefaultModel();
  std::string json_path;
  bool quiet = false;
  app.add_option("--data", data, "test dataset directories (repeat or comma-separate)")->required();
  app.add_option("--model", o.model, "model file (default deploy/models/perception.pt)");
  app.add_option("--threads", o.threads, "torch threads")->check(CLI::Range(1, 64));
  app.add_option("--symmetries", o.symmetries,
                 "test-time views of each frame averaged: 1, 2 (and its mirror), 4, 8 (0: the "
                 "model's)")
      ->check(CLI::IsMember({0, 1, 2, 4, 8}));
  app.add_option("--limit", o.limit, "at most this many frames per dataset (0: all)")
      ->check(CLI::Range(0, 10000000));
  app.add_option("--out", o.out_dir, "write the confusion and overlay pictures here");
  app.add_option("--overlays", o.overlays, "overlay pictures of the first N frames (with --out)")
      ->check(CLI::Range(0, 100000));
  app.add_option("--json", json_path, "write the figures as JSON to this file");
  app.add_flag("--quiet", quiet, "no progress on stderr");
  if (const auto rc = ParseCommandLine(app, args)) return *rc;
  o.progress = !quiet;
  if (o.overlays == 0 && !o.out_dir.empty()) o.overlays = 12;
  try {
    std::vector<eval::PerceptionEvalReport> reports;
    for (const std::string& dir : SplitDirs(data)) {
      reports.push_back(eval::EvaluatePerception(dir, o));
      std::printf("%s", eval::FormatPerceptionReport(reports.back()).c_str());
    }
    if (!json_path.empty()) {
      std::ofstream(json_path) << eval::PerceptionReportJson(reports);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "mqa eval perception: " << e.what() << "\n";
    return 2;  // a missing or unreadable model, dataset or image
  }
}

int RunPerceiveCommand(const std::vector<std::string>& args) {
  CLI::App app{"detections of one RGB-D image pair (no DDS)", "mqa perceive"};
  std::string rgb_path, depth_path, out_dir, model = DefaultModel();
  double depth_scale = 0.001;
  int threads = 1;
  app.add_option("--rgb", rgb_path, "colour image (any format OpenCV reads)")->required();
  app.add_option("--depth", depth_path,
                 "depth image: 16-bit (millimetres, see --depth-scale; 0 = no return) or 32-bit "
                 "float (metres)")
      ->required();
  app.add_option("--depth-scale", depth_scale, "metres per unit of a 16-bit depth image");
  app.add_option("--model", model, "model file (default deploy/models/perception.pt)");
  app.add_option("--threads", threads, "torch threads")->check(CLI::Range(1, 64));
  app.add_option("--out", out_dir, "output directory (detections.json, overlay.png)")->required();
  if (const auto rc = ParseCommandLine(app, args)) return *rc;
  try {
    SetTorchThreads(threads);
    perception::LearnedDetector detector(model);
    const cv::Mat bgr = cv::imread(rgb_path, cv::IMREAD_COLOR);
    if (bgr.empty()) throw std::runtime_error("--rgb: cannot read '" + rgb_path + "'");
    const cv::Mat depth_raw = cv::imread(depth_path, cv::IMREAD_UNCHANGED);
    if (depth_raw.empty()) throw std::runtime_error("--depth: cannot read '" + depth_path + "'");
    if (depth_raw.channels() != 1 || (depth_raw.depth() != CV_16U && depth_raw.depth() != CV_32F)) {
      throw std::runtime_error("--depth: '" + depth_path +
                               "' is not a one-channel 16-bit or 32-bit float image");
    }
    if (depth_raw.size() != bgr.size()) {
      throw std::runtime_error("--depth: its size differs from the colour image's");
    }
    cv::Mat rgb, depth;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    if (depth_raw.depth() == CV_16U)
      depth_raw.convertTo(depth, CV_32F, depth_scale);
    else
      depth = depth_raw;
    perception::RgbdFrame frame;
    frame.episode_id = "perceive";
    frame.color_width = rgb.cols;
    frame.color_height = rgb.rows;
    frame.rgb.assign(rgb.datastart, rgb.dataend);
    frame.depth.width = depth.cols;
    frame.depth.height = depth.rows;
    frame.depth.data.resize(depth.total());
    for (size_t i = 0; i < frame.depth.data.size(); ++i) {
      const float z = depth.ptr<float>()[i];
      frame.depth.data[i] = z > 0 ? z : std::nanf("");
    }
    const graph::FrameDetections d = detector.Detect(frame);
    std::filesystem::create_directories(out_dir);
    json dets = json::array();
    for (const graph::Detection& det : d.detections) {
      dets.push_back({{"id", det.id},
                      {"category", det.category},
                      {"score", det.score},
                      {"bbox", {det.bbox.x, det.bbox.y, det.bbox.w, det.bbox.h}},
                      {"visible_fraction", det.visible_fraction},
                      {"p_W", {det.p_W.x, det.p_W.y, det.p_W.z}},
                      {"mask_area", det.mask.Area()},
                      {"mask_runs", graph::EncodeRle(det.mask)}});
    }
    const json out = {{"width", d.width},
                      {"height", d.height},
                      {"model", model},
                      {"mask_encoding",
                       "run lengths over the row-major image, alternating background and "
                       "mask, starting with background (as Detection.mask_runs on the wire)"},
                      {"detections", dets}};
    std::ofstream(out_dir + "/detections.json") << out.dump(2) << "\n";
    cv::imwrite(out_dir + "/overlay.png", perception::DrawDetections(rgb, d.detections));
    std::printf("%zu detections: %s/detections.json, %s/overlay.png\n", d.detections.size(),
                out_dir.c_str(), out_dir.c_str());
    for (const graph::Detection& det : d.detections) {
      std::printf("  %2d %-12s score %.2f visible %.2f box %.0f,%.0f %.0fx%.0f\n", det.id,
                  det.category.c_str(), det.score, det.visible_fraction, det.bbox.x, det.bbox.y,
                  det.bbox.w, det.bbox.h);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "mqa perceive: " << e.what() << "\n";
    return 2;  // a missing or unreadable model, dataset or image
  }
}

namespace {

// Image in -> detections out over DDS: an in-process perception node (learned
// backend) and a bench participant on `domain`; one observation at a time, the
// time from its write to the matching Detections' arrival.
std::vector<double> BenchOverDds(const std::string& model, int threads, int domain,
                                 const std::vector<perception::RgbdFrame>& inputs, int frames) {
  perception::PerceptionNodeOptions o;
  o.node.component_name = "perception";
  o.node.dds.domain_id = domain;
  o.backend = "learned";
  o.model_path = model;
  o.threads = threads;
  perception::PerceptionNode node(o);
  dds::ParticipantOptions po;
  po.domain_id = domain;
  po.name = "bench-perception";
  dds::Participant participant(po);
  dds::Publisher<mqa::msg::ObservationPubSubType> pub(participant, dds::topics::kObservation);
  std::mutex mutex;
  std::condition_variable cv;
  int64_t last_step = -1;
  std::chrono::steady_clock::time_point received;
  dds::Subscriber<mqa::msg::DetectionsPubSubType> sub(
      participant, dds::topics::kDetections,
      [&](const mqa::msg::Detections& d, const dds::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        if (d.episode_id() != "bench-perception") return;
        last_step = d.step();
        received = std::chrono::steady_clock::now();
        cv.notify_all();
      });
  if (!pub.WaitForSubscribers(1, 10.0) || !sub.WaitForPublishers(1, 10.0)) {
    throw std::runtime_error("bench perception --dds: the node and the bench did not match");
  }
  std::vector<double> ms;
  for (int k = 0; k < frames + 3; ++k) {
    const perception::RgbdFrame& f = inputs[k % inputs.size()];
    mqa::msg::Observation obs;
    obs.episode_id("bench-perception");
    obs.step(static_cast<uint32_t>(k));
    dds::FillImage(f.color_width, f.color_height, "rgb8", f.rgb.data(), obs.color());
    dds::FillImage(f.depth.width, f.depth.height, "32FC1", f.depth.data.data(), obs.depth());
    std::unique_lock<std::mutex> lock(mutex);
    const auto t0 = std::chrono::steady_clock::now();
    lock.unlock();
    pub.Publish(obs);
    lock.lock();
    if (!cv.wait_for(lock, std::chrono::seconds(10), [&] { return last_step == k; })) {
      throw std::runtime_error("bench perception --dds: no detections for step " +
                               std::to_string(k) + " within 10 s");
    }
    if (k >= 3) ms.push_back(std::chrono::duration<double, std::milli>(received - t0).count());
  }
  return ms;
}

}  // namespace

int RunBenchPerceptionCommand(const std::vector<std::string>& args) {
  CLI::App app{"learned detector speed per frame (median) at 1 and 2 threads",
               "mqa bench perception"};
  std::string model = DefaultModel(), data;
  int frames = 30;
  bool quick = false;
  app.add_option("--model", model, "model file (default deploy/models/perception.pt)");
  app.add_option("--data", data, "take frames from this dataset (default: a synthetic frame)");
  app.add_option("--frames", frames, "timed frames per thread count")->check(CLI::Range(1, 100000));
  app.add_flag("--quick", quick, "5 frames");
  int symmetries = 0;
  app.add_option("--symmetries", symmetries,
                 "test-time views of each frame averaged, 1, 2, 4 or 8 (0: the model's)")
      ->check(CLI::IsMember({0, 1, 2, 4, 8}));
  bool over_dds = false;
  int domain = 97;
  app.add_flag("--dds", over_dds,
               "also image in -> detections out over DDS (an in-process node, 1 and 2 threads)");
  app.add_option("--domain-id", domain, "DDS domain of --dds")->check(CLI::Range(0, 232));
  if (const auto rc = ParseCommandLine(app, args)) return *rc;
  if (quick) frames = 5;
  try {
    perception::LearnedDetector detector(model);
    detector.set_symmetries(symmetries);
    const perception::SegmenterInfo info = detector.model_info();
    std::vector<perception::RgbdFrame> inputs;
    if (!data.empty()) {
      perception::FrameDatasetOptions fo;
      fo.max_frames = 10;
      for (const auto& f : perception::LoadLabelledFrames({data}, fo)) {
        inputs.push_back(perception::ToRgbdFrame(f));
      }
    }
    if (inputs.empty()) {
      perception::RgbdFrame frame;
      frame.color_width = info.width;
      frame.color_height = info.height;
      frame.rgb.assign(static_cast<size_t>(info.width) * info.height * 3, 128);
      frame.depth.width = info.width;
      frame.depth.height = info.height;
      frame.depth.data.assign(static_cast<size_t>(info.width) * info.height, 0.8f);
      inputs.push_back(std::move(frame));
    }
    std::printf(
        "bench perception: model %s (%lld parameters, %dx%d), %d frames per setting, %d test-time "
        "view(s)\n",
        model.c_str(), static_cast<long long>(info.parameters), info.width, info.height, frames,
        detector.symmetries());
    json out = json::array();
    for (int threads : {1, 2}) {
      SetTorchThreads(threads);
      auto seg = perception::Segmenter::Load(model);
      seg->set_symmetries(symmetries);
      perception::SegmenterMaps maps;
      std::vector<double> net_ms, group_ms, detect_ms;
      for (int k = 0; k < 3; ++k) detector.Detect(inputs[k % inputs.size()]);  // warm-up
      for (int k = 0; k < frames; ++k) {
        const perception::RgbdFrame& f = inputs[k % inputs.size()];
        const auto t0 = std::chrono::steady_clock::now();
        seg->Run(f.rgb.data(), f.depth.data.data(), maps);
        const auto t1 = std::chrono::steady_clock::now();
        perception::GroupInstances(maps);
        const auto t2 = std::chrono::steady_clock::now();
        detector.Detect(f);
        const auto t3 = std::chrono::steady_clock::now();
        net_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        group_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
        detect_ms.push_back(std::chrono::duration<double, std::milli>(t3 - t2).count());
      }
      std::printf("  threads %d: network %.1f ms  grouping %.2f ms  Detect() %.1f ms (medians)\n",
                  threads, Median(net_ms), Median(group_ms), Median(detect_ms));
      json row = {{"threads", threads},
                  {"network_ms_median", Median(net_ms)},
                  {"grouping_ms_median", Median(group_ms)},
                  {"detect_ms_median", Median(detect_ms)}};
      if (over_dds) {
        const double e2e = Median(BenchOverDds(model, threads, domain, inputs, frames));
        std::printf(
            "  threads %d: node over DDS, observation in -> detections out %.1f ms "
            "(median)\n",
            threads, e2e);
        row["dds_end_to_end_ms_median"] = e2e;
      }
      out.push_back(row);
    }
    std::printf("%s\n", out.dump().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "mqa bench perception: " << e.what() << "\n";
    return 2;  // a missing or unreadable model, dataset or image
  }
}

int RunTunePerceptionCommand(const std::vector<std::string>& args) {
  CLI::App app{"tune the learned detector's grouping on validation frames", "mqa tune perception"};
  std::vector<std::string> data;
  std::string model, out;
  eval::TuneGroupingOptions o;
  app.add_option("--data", data, "validation dataset directories (never the test split)")
      ->required();
  app.add_option("--model", model, "model file")->required();
  app.add_option("--out", out, "write the model with the best grouping here (default: --model)");
  app.add_option("--threads", o.threads, "torch threads")->check(CLI::Range(1, 64));
  app.add_option("--symmetries", o.symmetries,
                 "test-time views of each frame averaged while tuning, 1, 2, 4 or 8, recorded in "
                 "the file (0: the model's)")
      ->check(CLI::IsMember({0, 1, 2, 4, 8}));
  app.add_option("--limit", o.limit, "at most this many frames (0: all)")
      ->check(CLI::Range(0, 10000000));
  app.add_option("--centre-thresholds", o.centre_thresholds,
                 "centre thresholds to try (comma-separated; one fixes it, e.g. the one a QA "
                 "validation chose)")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--min-scores", o.min_scores,
                 "minimum instance scores to try (comma-separated; lower-scored instances are "
                 "dropped)")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 0.99))
      ->capture_default_str();
  app.add_option("--class-vote-slacks", o.class_vote_slacks,
                 "class-aware vote slacks to try, px (comma-separated; 0: off): a pixel votes "
                 "for the nearest centre of its own class when it is at most this much farther")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  app.add_option("--island-min-areas", o.island_min_areas,
                 "class-island sizes to try, px (comma-separated; 0: off): a region of one class "
                 "inside an instance of another joins one of its class nearby, or becomes an "
                 "instance when this large (and its centre value and semantic score pass the two "
                 "options below)")
      ->delimiter(',')
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  app.add_option("--island-min-centres", o.island_min_centres,
                 "the islands' minimum centre heatmap values to try (comma-separated)")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--island-min-semantics", o.island_min_semantics,
                 "the islands' minimum mean semantic scores to try (comma-separated)")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--semantic-biases", o.semantic_biases,
                 "semantic log bias levels to try per category (comma-separated; 0 alone: not "
                 "tuned): a class whose pixels the network under-calls gets its probability "
                 "times exp(bias) before the argmax")
      ->delimiter(',')
      ->check(CLI::Range(-10.0, 10.0))
      ->capture_default_str();
  if (const auto rc = ParseCommandLine(app, args)) return *rc;
  if (out.empty()) out = model;
  try {
    std::vector<eval::GroupingScore> shape_trials;
    const std::vector<eval::GroupingScore> scores =
        eval::TuneGrouping(SplitDirs(data), model, o, &shape_trials);
    std::printf(
        "centre_threshold nms_radius min_area min_score class_slack island island_centre "
        "island_semantic  recall_seen precision_seen\n");
    for (size_t k = 0; k < std::min<size_t>(scores.size(), 10); ++k) {
      const eval::GroupingScore& g = scores[k];
      // The islands' two levels only where islands are on ("-" otherwise).
      char centre[16] = "-", semantic[16] = "-";
      if (g.grouping.island_min_px > 0) {
        std::snprintf(centre, sizeof(centre), "%.2f", g.grouping.island_min_centre);
        std::snprintf(semantic, sizeof(semantic), "%.2f", g.grouping.island_min_semantic);
      }
      std::printf("%16.2f %10d %8d %9.2f %11.1f %6d %13s %15s  %11.3f %14.3f\n",
                  g.grouping.centre_threshold, g.grouping.nms_radius, g.grouping.min_area_px,
                  g.grouping.min_score, g.grouping.class_vote_slack_px, g.grouping.island_min_px,
                  centre, semantic, g.recall_seen, g.precision_seen);
    }
    // The model's metadata (category names, its view count), loaded once, when first needed.
    std::unique_ptr<perception::Segmenter> loaded;
    const auto info = [&]() -> const perception::SegmenterInfo& {
      if (loaded == nullptr) loaded = perception::Segmenter::Load(model);
      return loaded->info();
    };
    const perception::GroupingOptions& chosen = scores.front().grouping;
    std::vector<std::string> names;
    if (!chosen.min_area_px_by_category.empty() || !chosen.min_score_by_category.empty() ||
        !chosen.semantic_log_bias.empty()) {
      names = info().categories;
    }
    if (const auto& by = chosen.min_area_px_by_category; !by.empty()) {
      std::printf(
          "minimum area by category (the first row; tuned after its threshold and radius):");
      for (size_t k = 0; k < by.size() && k < names.size(); ++k)
        std::printf(" %s %d", names[k].c_str(), by[k]);
      std::printf("\n");
    }
    if (const auto& by = chosen.semantic_log_bias; !by.empty()) {
      std::printf("semantic log bias by category (tuned after the areas; areas tuned again):");
      for (size_t k = 0; k < by.size() && k < names.size(); ++k)
        if (by[k] != 0) std::printf(" %s %.2f", names[k].c_str(), by[k]);
      std::printf("\n");
    }
    if (const auto& by = chosen.min_score_by_category; !by.empty()) {
      std::printf("minimum score by category (tuned after the areas):");
      for (size_t k = 0; k < by.size() && k < names.size(); ++k)
        std::printf(" %s %.2f", names[k].c_str(), by[k]);
      std::printf("\n");
    }
    std::printf(
        "shape weight  recall_seen precision_seen  category_accuracy  right_category_seen\n");
    for (const eval::GroupingScore& g : shape_trials) {
      std::printf("%12.2f  %11.3f %14.3f  %17.3f  %19.3f\n", g.grouping.shape_weight, g.recall_seen,
                  g.precision_seen, g.category_accuracy, g.right_seen);
    }
    if (const eval::GroupingScore& g = scores.front(); g.grouping.shape_weight > 0) {
      std::printf(
          "shape prior: weight %.2f (category accuracy %.3f, seen objects detected with "
          "the right category %.3f)\n",
          g.grouping.shape_weight, g.category_accuracy, g.right_seen);
    } else {
      std::printf(
          "shape prior: not kept (seen objects detected with the right category %.3f "
          "without it)\n",
          g.right_seen);
    }
    const int symmetries = o.symmetries != 0 ? o.symmetries : info().symmetries;
    perception::WriteSegmenterGrouping(model, scores.front().grouping, symmetries, out);
    std::printf("best grouping written to %s (tuned over %d test-time view(s))\n", out.c_str(),
                symmetries);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "mqa tune perception: " << e.what() << "\n";
    return 2;  // a missing or unreadable model, dataset or image
  }
}

}  // namespace mqa::cli
