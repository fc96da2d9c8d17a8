#include "components/eval/perception_eval.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "components/common/torch/torch_threads.h"
#include "components/perception/core/detection_picture.h"
#include "components/perception/core/instance_grouping.h"
#include "components/perception/core/instance_matching.h"
#include "components/perception/learned/frame_dataset.h"
#include "components/perception/learned/learned_detector.h"
#include "components/perception/learned/segmenter.h"
#include "simulation/dataset/dataset_format.h"

namespace mqa::eval {

namespace {

using nlohmann::json;
constexpr double kSeen = 0.5;

double Ratio(double a, double b) { return b > 0 ? a / b : 0.0; }

void WriteConfusion(const PerceptionEvalReport& r, const std::string& path) {
  const int n = static_cast<int>(r.categories.size());
  // A title strip, then the rotated column labels (100 px), then the cells.
  const int cell = 28, left = 110, title = 20, top = title + 106;
  cv::Mat img(top + n * cell + 10, left + n * cell + 10, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int t = 0; t < n; ++t) {
    int row = 0;
    for (int p = 0; p < n; ++p) row += r.confusion[t][p];
    for (int p = 0; p < n; ++p) {
      const double share = Ratio(r.confusion[t][p], row);
      const int shade = static_cast<int>(255 * (1 - share));
      const cv::Rect box(left + p * cell, top + t * cell, cell - 1, cell - 1);
      cv::rectangle(img, box, cv::Scalar(255, shade, shade), cv::FILLED);
      if (r.confusion[t][p] > 0) {
        cv::putText(img, std::to_string(r.confusion[t][p]), {box.x + 2, box.y + 17},
                    cv::FONT_HERSHEY_SIMPLEX, 0.33,
                    share > 0.5 ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
      }
    }
    cv::putText(img, r.categories[t], {4, top + t * cell + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  for (int p = 0; p < n; ++p) {
    cv::Mat label(cell, 100, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(label, r.categories[p], {2, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0),
                1, cv::LINE_AA);
    cv::Mat rotated;
    cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    rotated.copyTo(img(cv::Rect(left + p * cell, title + 2, cell, 100)));
  }
  cv::putText(img, "truth (rows) x predicted (columns), matched pairs", {4, 14},
              cv::FONT_HERSHEY_SIMPLEX, 0.3, cv::Scalar(80, 80, 80), 1, cv::LINE_AA);
  if (!cv::imwrite(path, img)) throw std::runtime_error(path + ": cannot write");
}

}  // namespace

PerceptionEvalReport EvaluatePerception(const std::string& data_dir,
                                        const PerceptionEvalOptions& o) {
  PerceptionEvalReport r;
  r.data_dir = data_dir;
  r.model = o.model;
  r.difficulty =
      std::string(dataset::DifficultyName(dataset::ReadManifest(data_dir).config.difficulty));
  SetTorchThreads(o.threads);
  perception::LearnedDetector detector(o.model);
  detector.set_symmetries(o.symmetries);
  perception::FrameDatasetOptions fo;
  fo.max_frames = o.limit;
  const std::vector<perception::LabelledFrame> frames =
      perception::LoadLabelledFrames({data_dir}, fo);
  r.categories = detector.model_info().categories;
  std::map<std::string, int> index_of;
  for (size_t k = 0; k < r.categories.size(); ++k) index_of[r.categories[k]] = static_cast<int>(k);
  // Truth categories the model does not know get rows of their own.
  for (const auto& f : frames) {
    for (const auto& ob : f.objects) {
      if (index_of.emplace(ob.category, static_cast<int>(r.categories.size())).second) {
        r.categories.push_back(ob.category);
      }
    }
  }
  r.confusion.assign(r.categories.size(), std::vector<int>(r.categories.size(), 0));
  if (!o.out_dir.empty()) std::filesystem::create_directories(o.out_dir);

  std::vector<double> times_ms;
  for (size_t fi = 0; fi < frames.size(); ++fi) {
    const perception::LabelledFrame& f = frames[fi];
    const perception::RgbdFrame frame = perception::ToRgbdFrame(f);
    const auto t0 = std::chrono::steady_clock::now();
    const graph::FrameDetections d = detector.Detect(frame);
    times_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    std::vector<const graph::Mask*> masks;
    for (const graph::Detection& det : d.detections) masks.push_back(&det.mask);
    std::vector<int> truth_ids;
    for (const auto& ob : f.objects) truth_ids.push_back(ob.id);
    const perception::InstanceMatch m =
        perception::MatchInstances(masks, f.ids.ptr<uint16_t>(), f.ids.cols, f.ids.rows, truth_ids);
    // The grouping's centre peaks, as full-resolution pixel indices (for the misses' diagnosis).
    const perception::SegmenterMaps& maps = detector.last_maps();
    std::vector<size_t> peak_pixels;
    std::vector<std::pair<float, float>> peak_uv;  // frame positions, as the vote sees them
    for (const perception::CentrePeak& p : perception::FindCentres(
             maps.centre, maps.head_width(), maps.head_height(), detector.model_info().grouping)) {
      const auto [u, v] = perception::CalcFramePixel(p, maps.stride, maps.width, maps.height);
      peak_pixels.push_back(static_cast<size_t>(v) * maps.width + u);
      peak_uv.emplace_back(perception::CalcFramePosition(p.u, maps.stride),
                           perception::CalcFramePosition(p.v, maps.stride));
    }
    ++r.frames;
    r.detections += static_cast<int>(masks.size());
    for (size_t t = 0; t < truth_ids.size(); ++t) {
      if (m.truth_area[t] == 0) continue;
      const auto& ob = f.objects[t];
      const bool seen = ob.visible_fraction >= kSeen;
      CategoryFigures& c = r.per_category[ob.category];
      ++r.truth_all;
      ++c.objects;
      if (seen) {
        ++r.truth_seen;
        ++c.seen;
      }
      const int di = m.detection_of_truth[t];
      if (di < 0) {
        if (seen) {
          // The largest share of its visible pixels that one detection covers.
          double best = 0;
          const graph::Detection* covering = nullptr;
          const uint16_t* id = f.ids.ptr<uint16_t>();
          for (const graph::Detection& det : d.detections) {
            int inside = 0;
            for (size_t k = 0; k < det.mask.data.size(); ++k) {
              inside += det.mask.data[k] != 0 && id[k] == ob.id;
            }
            const double share = static_cast<double>(inside) / m.truth_area[t];
            if (share > best) {
              best = share;
              covering = &det;
            }
          }
          if (best < 0.5) {
            ++c.missed_absent;
          } else {
            ++(covering->category == ob.category ? c.missed_loose : c.missed_merged);
          }
          bool centred = false;
          for (const size_t i : peak_pixels) centred = centred || id[i] == ob.id;
          c.missed_with_centre += centred;
          if (centred) {
            // Where the plain vote (every pixel to the peak nearest to where its offset points)
            // sends the object's pixels: to a peak of its own, or away.
            int own_votes = 0;
            for (int v = 0; v < maps.height; ++v) {
              for (int u = 0; u < maps.width; ++u) {
                const size_t i = static_cast<size_t>(v) * maps.width + u;
                if (id[i] != ob.id) continue;
                const size_t j =
                    static_cast<size_t>(v / maps.stride) * maps.head_width() + u / maps.stride;
                const float pu = u + maps.offset_u[j], pv = v + maps.offset_v[j];
                size_t nearest = 0;
                float nearest_d2 = std::numeric_limits<float>::max();
                for (size_t k = 0; k < peak_uv.size(); ++k) {
                  const float du = pu - peak_uv[k].first, dv = pv - peak_uv[k].second;
                  if (du * du + dv * dv < nearest_d2) {
                    nearest_d2 = du * du + dv * dv;
                    nearest = k;
                  }
                }
                own_votes += id[peak_pixels[nearest]] == ob.id;
              }
            }
            c.missed_centred_own_offset_sum += static_cast<double>(own_votes) / m.truth_area[t];
          }
          // Every truth category has an index (unknown ones were appended above).
          const int own_class = index_of.at(ob.category) + 1;
          int own_px = 0;
          for (size_t k = 0; k < maps.semantic.size(); ++k) {
            own_px += id[k] == ob.id && maps.semantic[k] == own_class;
          }
          c.missed_own_semantic_sum += static_cast<double>(own_px) / m.truth_area[t];
        }
        continue;
      }
      const graph::Detection& det = d.detections[di];
      ++r.matched_all;
      ++c.matched;
      const bool correct = det.category == ob.category;
      r.category_correct += correct;
      c.correct += correct;
      r.visible_abs_sum += std::fabs(det.visible_fraction - ob.visible_fraction);
      const auto pi = index_of.find(det.category);
      if (pi != index_of.end()) ++r.confusion[index_of.at(ob.category)][pi->second];
      if (seen) {
        ++r.matched_seen;
        ++c.seen_matched;
        r.iou_sum_seen += m.iou_of_detection[di];
        c.iou_sum += m.iou_of_detection[di];
      }
    }
    for (size_t di = 0; di < masks.size(); ++di) {
      const int t = m.truth_of_detection[di];
      if (t >= 0 && f.objects[t].visible_fraction < kSeen) ++r.detections_low_vis;
    }
    if (!o.out_dir.empty() && static_cast<int>(fi) < o.overlays) {
      char name[128];
      std::snprintf(name, sizeof(name), "/overlay_%s_%03zu_%s_step%d.png", r.difficulty.c_str(), fi,
                    f.episode_id.c_str(), f.step);
      cv::imwrite(o.out_dir + name, perception::DrawDetections(f.rgb, d.detections));
    }
    if (o.progress && (fi + 1) % 50 == 0) {
      std::fprintf(stderr, "\reval perception: %zu/%zu frames", fi + 1, frames.size());
    }
  }
  if (o.progress) std::fprintf(stderr, "\n");
  r.recall_all = Ratio(r.matched_all, r.truth_all);
  r.recall_seen = Ratio(r.matched_seen, r.truth_seen);
  r.precision_all = Ratio(r.matched_all, r.detections);
  r.precision_seen = Ratio(r.matched_seen, r.detections - r.detections_low_vis);
  r.category_accuracy = Ratio(r.category_correct, r.matched_all);
  r.mask_miou = Ratio(r.iou_sum_seen, r.matched_seen);
  r.visible_mae = Ratio(r.visible_abs_sum, r.matched_all);
  if (!times_ms.empty()) {
    std::nth_element(times_ms.begin(), times_ms.begin() + times_ms.size() / 2, times_ms.end());
    r.net_ms_median = times_ms[times_ms.size() / 2];
  }
  if (!o.out_dir.empty()) WriteConfusion(r, o.out_dir + "/confusion_" + r.difficulty + ".png");
  return r;
}

namespace {

// The grouped instances of a frame matched to its truth (mask IoU >= 0.5, one-to-one).
perception::InstanceMatch MatchToTruth(const std::vector<perception::GroupedInstance>& inst,
                                       const perception::LabelledFrame& f) {
  std::vector<const graph::Mask*> masks;
  for (const auto& i : inst) masks.push_back(&i.mask);
  std::vector<int> truth_ids;
  for (const auto& ob : f.objects) truth_ids.push_back(ob.id);
  return perception::MatchInstances(masks, f.ids.ptr<uint16_t>(), f.ids.cols, f.ids.rows,
                                    truth_ids);
}

// The index of `name` in the model's category list (its size when it is not there).
int CategoryIndex(const std::vector<std::string>& categories, const std::string& name) {
  return static_cast<int>(std::find(categories.begin(), categories.end(), name) -
                          categories.begin());
}

// The figures of grouping `g` over the tuning frames (their maps): seen recall and precision
// (a detection of a mostly hidden object counts in neither), the category accuracy of the
// matched detections and the share of seen objects detected with the right category.
GroupingScore ScoreGrouping(const perception::GroupingOptions& g,
                            const std::vector<perception::LabelledFrame>& frames,
                            const std::vector<perception::SegmenterMaps>& maps,
                            const std::vector<std::string>& categories) {
  int seen = 0, seen_matched = 0, seen_right = 0, detections = 0, low_vis = 0, matched = 0,
      right = 0, right_of_seen = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    const perception::LabelledFrame& f = frames[k];
    const std::vector<perception::GroupedInstance> inst = perception::GroupInstances(maps[k], g);
    const perception::InstanceMatch m = MatchToTruth(inst, f);
    for (size_t t = 0; t < f.objects.size(); ++t) {
      if (m.truth_area[t] == 0 || f.objects[t].visible_fraction < kSeen) continue;
      ++seen;
      const int d = m.detection_of_truth[t];
      if (d < 0) continue;
      ++seen_matched;
      seen_right += inst[d].category_index == CategoryIndex(categories, f.objects[t].category);
    }
    detections += static_cast<int>(inst.size());
    for (size_t d = 0; d < inst.size(); ++d) {
      const int t = m.truth_of_detection[d];
      if (t < 0) continue;
      low_vis += f.objects[t].visible_fraction < kSeen;
      ++matched;
      const bool ok = inst[d].category_index == CategoryIndex(categories, f.objects[t].category);
      right += ok;
      right_of_seen += ok && f.objects[t].visible_fraction >= kSeen;
    }
  }
  GroupingScore out;
  out.grouping = g;
  out.recall_seen = Ratio(seen_matched, seen);
  out.precision_seen = Ratio(seen_matched, detections - low_vis);
  out.category_accuracy = Ratio(right, matched);
  out.right_seen = Ratio(seen_right, seen);
  out.precision_right = Ratio(right_of_seen, detections - low_vis);
  return out;
}

// A grid's levels: throws std::invalid_argument naming `flag` when there are none or one lies
// outside [lo, hi] (`unit` after the range).
template <typename T>
void RequireLevels(const char* flag, const std::vector<T>& levels, double lo, double hi,
                   const char* unit = "") {
  if (levels.empty()) throw std::invalid_argument(std::string(flag) + ": no value");
  for (const T v : levels) {
    if (!(v >= lo && v <= hi)) {
      std::ostringstream range;
      range << " is outside [" << lo << ", " << hi << "]" << unit;
      throw std::invalid_argument(std::string(flag) + ": " + std::to_string(v) + range.str());
    }
  }
}

}  // namespace

std::vector<GroupingScore> TuneGrouping(const std::vector<std::string>& val_dirs,
                                        const std::string& model,
                                        const TuneGroupingOptions& options,
                                        std::vector<GroupingScore>* shape_trials) {
  if (options.centre_thresholds.empty()) {
    throw std::invalid_argument("--centre-thresholds: at least one threshold");
  }
  for (const float t : options.centre_thresholds) {
    if (!(t > 0 && t < 1)) {
      throw std::invalid_argument("--centre-thresholds: " + std::to_string(t) +
                                  " is outside (0, 1)");
    }
  }
  if (options.min_scores.empty()) throw std::invalid_argument("--min-scores: at least one score");
  for (const double m : options.min_scores) {
    if (!(m >= 0 && m < 1)) {
      throw std::invalid_argument("--min-scores: " + std::to_string(m) + " is outside [0, 1)");
    }
  }
  RequireLevels("--class-vote-slacks", options.class_vote_slacks, 0, 100, " px");
  RequireLevels("--island-min-areas", options.island_min_areas, 0, 10000, " px");
  RequireLevels("--island-min-centres", options.island_min_centres, 0, 1);
  RequireLevels("--island-min-semantics", options.island_min_semantics, 0, 1);
  RequireLevels("--semantic-biases", options.semantic_biases, -10, 10);
  const bool tune_bias = options.semantic_biases.size() > 1 || options.semantic_biases[0] != 0;
  SetTorchThreads(options.threads);
  // The grid starts from the network's plain argmax, whatever bias the model had.
  perception::LearnedDetector detector(model);
  detector.set_symmetries(options.symmetries);
  perception::GroupingOptions unbiased = detector.grouping();
  unbiased.semantic_log_bias.clear();
  detector.set_grouping(unbiased);
  detector.set_keep_probabilities(tune_bias);
  perception::FrameDatasetOptions fo;
  fo.max_frames = options.limit;
  const std::vector<perception::LabelledFrame> frames =
      perception::LoadLabelledFrames(val_dirs, fo);
  if (frames.empty()) throw std::invalid_argument("--data: no frames to tune on");
  // The network once per frame (with the bias stage, every class's probability kept).
  std::vector<perception::SegmenterMaps> maps;
  for (const perception::LabelledFrame& f : frames) {
    detector.Detect(perception::ToRgbdFrame(f));
    maps.push_back(detector.last_maps());
  }
  const std::vector<std::string>& names = detector.model_info().categories;
  std::vector<GroupingScore> scores;
  // NMS radii of 4, 6 and 8 full-resolution pixels, in the model's head pixels.
  const int stride = detector.model_info().stride;
  for (const float threshold : options.centre_thresholds) {
    for (const int radius_px : {4, 6, 8}) {
      const int radius = radius_px / stride;
      for (int min_area : {10, 25, 50, 80}) {
        for (const double min_score : options.min_scores) {
          for (const float slack : options.class_vote_slacks) {
            for (const int island : options.island_min_areas) {
              // The islands' centre and semantic levels only where there are islands.
              const size_t centres = island > 0 ? options.island_min_centres.size() : 1;
              const size_t semantics = island > 0 ? options.island_min_semantics.size() : 1;
              for (size_t c = 0; c < centres * semantics; ++c) {
                perception::GroupingOptions g;
                g.centre_threshold = threshold;
                g.nms_radius = radius;
                g.min_area_px = min_area;
                g.min_score = min_score;
                g.class_vote_slack_px = slack;
                g.island_min_px = island;
                if (island > 0) {
                  g.island_min_centre = options.island_min_centres[c / semantics];
                  g.island_min_semantic = options.island_min_semantics[c % semantics];
                }
                scores.push_back(ScoreGrouping(g, frames, maps, names));
              }
            }
          }
        }
      }
    }
  }
  std::stable_sort(
      scores.begin(), scores.end(),
      [](const GroupingScore& a, const GroupingScore& b) { return a.score() > b.score(); });

  // Per category: the best grouping's threshold and radius, then a minimum area of each
  // category's own, then a minimum score of its own. An instance's category decides only its own
  // minimum, and a match needs mask IoU >= 0.5 (one-to-one), so each category's matched, detected
  // and mostly-hidden counts depend on its own minimum alone: coordinate ascent on the total
  // score over each level list.
  const int categories = static_cast<int>(detector.model_info().categories.size());
  int seen = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    const perception::InstanceMatch m = MatchToTruth({}, frames[k]);
    for (size_t t = 0; t < frames[k].objects.size(); ++t)
      seen += m.truth_area[t] > 0 && frames[k].objects[t].visible_fraction >= kSeen;
  }
  // One minimum (`global`, and per category `by_category`, members of GroupingOptions) over
  // `values`, from the best grouping so far; the result goes first when it scores better.
  const auto tune_minimum = [&](const auto& values, auto global, auto by_category) {
    const perception::GroupingOptions base = scores.front().grouping;
    const size_t levels = values.size();
    const size_t start = std::min<size_t>(
        std::find(values.begin(), values.end(), base.*global) - values.begin(), levels - 1);
    struct Counts {
      int matched = 0, detections = 0, low_vis = 0;
    };
    std::vector<std::vector<Counts>> counts(levels, std::vector<Counts>(categories));
    for (size_t a = 0; a < levels; ++a) {
      perception::GroupingOptions g = base;  // level a for every category
      g.*global = values[a];
      (g.*by_category).clear();
      for (size_t k = 0; k < frames.size(); ++k) {
        const perception::LabelledFrame& f = frames[k];
        const std::vector<perception::GroupedInstance> inst =
            perception::GroupInstances(maps[k], g);
        const perception::InstanceMatch m = MatchToTruth(inst, f);
        for (size_t d = 0; d < inst.size(); ++d) {
          const int c = inst[d].category_index;
          if (c < 0 || c >= categories) continue;
          Counts& n = counts[a][c];
          ++n.detections;
          const int t = m.truth_of_detection[d];
          if (t < 0) continue;
          if (f.objects[t].visible_fraction < kSeen) {
            ++n.low_vis;
          } else {
            ++n.matched;
          }
        }
      }
    }
    std::vector<size_t> choice(categories, start);
    const auto total = [&](const std::vector<size_t>& ch) {
      int matched = 0, detections = 0, low = 0;
      for (int c = 0; c < categories; ++c) {
        matched += counts[ch[c]][c].matched;
        detections += counts[ch[c]][c].detections;
        low += counts[ch[c]][c].low_vis;
      }
      GroupingScore g;
      g.recall_seen = Ratio(matched, seen);
      g.precision_seen = Ratio(matched, detections - low);
      return g;
    };
    for (int pass = 0; pass < 3; ++pass) {
      for (int c = 0; c < categories; ++c) {
        size_t best_a = choice[c];
        double best_score = total(choice).score();
        for (size_t a = 0; a < levels; ++a) {
          std::vector<size_t> trial = choice;
          trial[c] = a;
          const double sc = total(trial).score();
          if (sc > best_score + 1e-12) {
            best_score = sc;
            best_a = a;
          }
        }
        choice[c] = best_a;
      }
    }
    GroupingScore per = total(choice);
    per.grouping = base;
    (per.grouping.*by_category).clear();
    for (const size_t a : choice) (per.grouping.*by_category).push_back(values[a]);
    if (per.score() > scores.front().score() + 1e-12) scores.insert(scores.begin(), per);
  };
  tune_minimum(std::vector<int>{5, 10, 25, 50, 80, 120}, &perception::GroupingOptions::min_area_px,
               &perception::GroupingOptions::min_area_px_by_category);
  // Scores only when the grid tried more than one.
  if (options.min_scores.size() > 1) {
    tune_minimum(options.min_scores, &perception::GroupingOptions::min_score,
                 &perception::GroupingOptions::min_score_by_category);
  }

  // The semantic bias (instance_grouping.h, step 0) under the grouping chosen so far. A
  // category's bias moves pixels between it and the others, so every trial regroups every
  // frame; the score asks for the right category, which is what a bias changes.
  if (tune_bias) {
    const perception::GroupingOptions base = scores.front().grouping;
    const auto trial = [&](const std::vector<float>& bias) {
      for (perception::SegmenterMaps& m : maps) perception::ApplySemanticBias(bias, m);
      perception::GroupingOptions g = base;
      g.semantic_log_bias = bias;
      return ScoreGrouping(g, frames, maps, names);
    };
    const auto right_score = [](const GroupingScore& g) {
      return g.right_seen + g.precision_right;
    };
    std::vector<float> bias(categories, 0.0f);
    GroupingScore best = trial(bias);
    const double plain = right_score(best);
    for (int pass = 0; pass < 2; ++pass) {
      for (int c = 0; c < categories; ++c) {
        std::vector<float> t = bias;
        for (const float level : options.semantic_biases) {
          if (level == bias[c]) continue;
          t[c] = level;
          const GroupingScore g = trial(t);
          if (right_score(g) > right_score(best) + 1e-12) {
            best = g;
            bias = t;
          }
        }
      }
    }
    const bool kept = right_score(best) > plain + 1e-12;
    if (!kept) bias.assign(categories, 0.0f);
    for (perception::SegmenterMaps& m : maps) perception::ApplySemanticBias(bias, m);
    if (kept) {
      scores.insert(scores.begin(), best);
      tune_minimum(std::vector<int>{5, 10, 25, 50, 80, 120},
                   &perception::GroupingOptions::min_area_px,
                   &perception::GroupingOptions::min_area_px_by_category);
    }
  }

  // The shape prior (instance_grouping.h, step 3), under the grouping chosen so far: each
  // category's log full area and log elongation fitted to the detections matched to an object
  // of that category (their mean and standard deviation, at least 0.05), then its weight chosen
  // on the same frames by the share of seen objects detected with the right category.
  const perception::GroupingOptions chosen = scores.front().grouping;
  std::vector<std::vector<std::pair<double, double>>> features(categories);
  for (size_t k = 0; k < frames.size(); ++k) {
    const perception::LabelledFrame& f = frames[k];
    const std::vector<perception::GroupedInstance> inst =
        perception::GroupInstances(maps[k], chosen);
    const perception::InstanceMatch m = MatchToTruth(inst, f);
    for (size_t d = 0; d < inst.size(); ++d) {
      const int t = m.truth_of_detection[d];
      if (t < 0) continue;
      const int c = CategoryIndex(names, f.objects[t].category);
      if (c < categories) features[c].push_back({inst[d].log_full_area, inst[d].log_elongation});
    }
  }
  std::vector<perception::CategoryShape> shapes(categories);
  for (int c = 0; c < categories; ++c) {
    perception::CategoryShape& sh = shapes[c];
    const auto& fc = features[c];
    if (fc.size() < 3) {  // too few to fit: a flat prior
      sh.log_area_sd = sh.log_elongation_sd = 1e3;
      continue;
    }
    double sa = 0, se = 0, saa = 0, see = 0;
    for (const auto& [a, e] : fc) {
      sa += a;
      se += e;
      saa += a * a;
      see += e * e;
    }
    const double n = static_cast<double>(fc.size());
    sh.log_area_mean = sa / n;
    sh.log_elongation_mean = se / n;
    sh.log_area_sd =
        std::max(0.05, std::sqrt(std::max(0.0, saa / n - sh.log_area_mean * sh.log_area_mean)));
    sh.log_elongation_sd = std::max(
        0.05, std::sqrt(std::max(0.0, see / n - sh.log_elongation_mean * sh.log_elongation_mean)));
  }
  const auto shape_score = [&](double weight) {
    perception::GroupingOptions g = chosen;
    if (weight > 0) {
      g.category_shapes = shapes;
      g.shape_weight = weight;
    }
    return ScoreGrouping(g, frames, maps, names);
  };
  GroupingScore best_shape = shape_score(0.0);
  scores.front() = best_shape;  // the same grouping, with its category figures
  if (shape_trials != nullptr) shape_trials->assign(1, best_shape);
  for (double weight : {0.03, 0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0}) {
    GroupingScore g = shape_score(weight);
    if (shape_trials != nullptr) shape_trials->push_back(g);
    if (g.right_seen > best_shape.right_seen + 1e-12) best_shape = g;
  }
  if (best_shape.grouping.shape_weight > 0) scores.insert(scores.begin(), best_shape);
  return scores;
}

std::string FormatPerceptionReport(const PerceptionEvalReport& r) {
  std::ostringstream s;
  char buf[1024];
  std::snprintf(buf, sizeof(buf),
                "perception (%s, %d frames, model %s)\n"
                "  seen objects (visible >= 0.5): recall %.3f  precision %.3f  mask mIoU %.3f\n"
                "  all objects:                   recall %.3f  precision %.3f\n"
                "  category accuracy %.3f   visible-fraction MAE %.3f   detector %.1f ms/frame "
                "(median)\n",
                r.difficulty.c_str(), r.frames, r.model.c_str(), r.recall_seen, r.precision_seen,
                r.mask_miou, r.recall_all, r.precision_all, r.category_accuracy, r.visible_mae,
                r.net_ms_median);
  s << buf;
  s << "  category      objects  seen  recall_seen  cat_acc  mIoU   missed: merged  loose  "
       "absent  centre  own_sem  own_off\n";
  for (const auto& [name, c] : r.per_category) {
    std::snprintf(buf, sizeof(buf),
                  "  %-12s %8d %5d  %11.3f  %7.3f  %.3f  %14d  %5d  %6d  %6d  %7.3f  %7.3f\n",
                  name.c_str(), c.objects, c.seen, Ratio(c.seen_matched, c.seen),
                  Ratio(c.correct, c.matched), Ratio(c.iou_sum, c.seen_matched), c.missed_merged,
                  c.missed_loose, c.missed_absent, c.missed_with_centre,
                  Ratio(c.missed_own_semantic_sum, c.missed()),
                  Ratio(c.missed_centred_own_offset_sum, c.missed_with_centre));
    s << buf;
  }
  s << "  (missed: seen objects unmatched. One detection covers >= half of the object but "
       "spreads beyond it: merged = of another category, loose = of its own; absent = none "
       "covers half. centre: of the missed, those with a centre peak on their pixels; own_sem: "
       "their pixels' mean share labelled their own category; own_off: of the centred, their "
       "pixels' mean share whose offset points nearest to a peak on the object)\n";
  return s.str();
}

std::string PerceptionReportJson(const std::vector<PerceptionEvalReport>& reports) {
  json out = json::array();
  for (const PerceptionEvalReport& r : reports) {
    json per = json::object();
    for (const auto& [name, c] : r.per_category) {
      per[name] = {{"objects", c.objects},
                   {"seen", c.seen},
                   {"recall_seen", Ratio(c.seen_matched, c.seen)},
                   {"category_accuracy", Ratio(c.correct, c.matched)},
                   {"mask_miou", Ratio(c.iou_sum, c.seen_matched)},
                   {"missed_seen_merged", c.missed_merged},
                   {"missed_seen_loose", c.missed_loose},
                   {"missed_seen_absent", c.missed_absent},
                   {"missed_seen_with_centre", c.missed_with_centre},
                   {"missed_seen_own_semantic", Ratio(c.missed_own_semantic_sum, c.missed())},
                   {"missed_seen_centred_own_offset",
                    Ratio(c.missed_centred_own_offset_sum, c.missed_with_centre)}};
    }
    out.push_back({{"data", r.data_dir},
                   {"difficulty", r.difficulty},
                   {"model", r.model},
                   {"frames", r.frames},
                   {"truth_all", r.truth_all},
                   {"truth_seen", r.truth_seen},
                   {"detections", r.detections},
                   {"recall_all", r.recall_all},
                   {"recall_seen", r.recall_seen},
                   {"precision_all", r.precision_all},
                   {"precision_seen", r.precision_seen},
                   {"category_accuracy", r.category_accuracy},
                   {"mask_miou", r.mask_miou},
                   {"visible_mae", r.visible_mae},
                   {"per_category", per},
                   {"categories", r.categories},
                   {"confusion", r.confusion}});
  }
  return out.dump(2) + "\n";
}

}  // namespace mqa::eval
