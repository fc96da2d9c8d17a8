#include "components/perception/core/instance_grouping.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mqa::perception {

namespace {

void RequireSize(const char* name, size_t got, size_t want) {
  if (got != want) {
    throw std::invalid_argument(std::string("segmenter maps: ") + name + " has " +
                                std::to_string(got) + " values, expected " + std::to_string(want));
  }
}

// Pixel moments of one instance's mask, for its shape features.
struct Moments {
  double n = 0, su = 0, sv = 0, suu = 0, svv = 0, suv = 0;
  void Add(int u, int v) {
    n += 1;
    su += u;
    sv += v;
    suu += double(u) * u;
    svv += double(v) * v;
    suv += double(u) * v;
  }
  // sqrt(largest / smallest eigenvalue) of the covariance, a pixel's own spread (1/12 per
  // axis) added so that a one-pixel-wide line stays finite.
  double Elongation() const {
    if (n < 1) return 1;
    const double mu = su / n, mv = sv / n;
    const double cuu = suu / n - mu * mu + 1.0 / 12, cvv = svv / n - mv * mv + 1.0 / 12;
    const double cuv = suv / n - mu * mv;
    const double tr = cuu + cvv, det = cuu * cvv - cuv * cuv;
    const double disc = std::sqrt(std::max(0.0, tr * tr / 4 - det));
    const double l1 = tr / 2 + disc, l2 = std::max(tr / 2 - disc, 1e-9);
    return std::sqrt(l1 / l2);
  }
};

// Step 2c of GroupInstances (the header): relabels `owner` in place, appending the new
// instances' centres and peaks.
void AddClassIslands(const SegmenterMaps& maps, const GroupingOptions& options, size_t classes,
                     const std::vector<CentrePeak>& peaks, std::vector<int>& owner,
                     std::vector<float>& cu, std::vector<float>& cv,
                     std::vector<float>& peak_value) {
  const int w = maps.width, h = maps.height, s = maps.stride;
  const int hw = maps.head_width(), hh = maps.head_height();
  const size_t n = owner.size(), centres = peak_value.size();
  const int r = options.island_join_px;
  // Each centre's majority class over the pixels that voted for it (0: none).
  std::vector<int> votes(centres * classes, 0);
  for (size_t i = 0; i < n; ++i) {
    if (owner[i] >= 0) ++votes[static_cast<size_t>(owner[i]) * classes + maps.semantic[i]];
  }
  std::vector<int> majority(centres, 0);
  for (size_t k = 0; k < centres; ++k) {
    int best = 0;
    for (size_t c = 1; c < classes; ++c) {
      if (votes[k * classes + c] > best) {
        best = votes[k * classes + c];
        majority[k] = static_cast<int>(c);
      }
    }
  }
  // Stray: foreground, and not of the class of the centre it voted for, or voting for none
  // (before any relabelling). A pixel of an instance whose majority is its class is a target.
  std::vector<uint8_t> is_stray(n, 0);
  for (size_t i = 0; i < n; ++i) {
    is_stray[i] = maps.semantic[i] != 0 && (owner[i] < 0 || majority[owner[i]] != maps.semantic[i]);
  }
  const auto target = [&](size_t j, uint8_t cls) {
    return maps.semantic[j] == cls && !is_stray[j] && owner[j] >= 0;
  };
  // Calls visit(j) for every pixel j in the square window of island_join_px around pixel i.
  const auto for_window = [&](size_t i, const auto& visit) {
    const int u = static_cast<int>(i % w), v = static_cast<int>(i / w);
    for (int vv = std::max(0, v - r); vv <= std::min(h - 1, v + r); ++vv) {
      for (int uu = std::max(0, u - r); uu <= std::min(w - 1, u + r); ++uu) {
        visit(static_cast<size_t>(vv) * w + uu);
      }
    }
  };
  const auto on_border = [&](size_t i, const std::vector<int>& label) {
    const int u = static_cast<int>(i % w), v = static_cast<int>(i / w);
    return u == 0 || u == w - 1 || v == 0 || v == h - 1 || label[i - 1] != label[i] ||
           label[i + 1] != label[i] || label[i - w] != label[i] || label[i + w] != label[i];
  };

  // 1. Each 4-connected region of stray pixels of one class joins the instance of its class
  // with the most distinct pixels touching it, or, touching none, within the square window of
  // island_join_px around its border. The others are kept as islands.
  std::vector<int> region_of(n, -1), stamp(n, -1);
  std::vector<int> touches(centres, 0);
  std::vector<std::vector<size_t>> islands;  // their pixels
  std::vector<uint8_t> island_class;
  std::vector<size_t> region, stack;
  int id = 0;
  for (size_t start = 0; start < n; ++start, region.clear()) {
    if (region_of[start] >= 0 || !is_stray[start]) continue;
    const uint8_t cls = maps.semantic[start];
    stack.assign(1, start);
    region_of[start] = id;
    std::fill(touches.begin(), touches.end(), 0);
    const auto count = [&](size_t j) {
      if (stamp[j] == id || !target(j, cls)) return;
      stamp[j] = id;
      ++touches[owner[j]];
    };
    while (!stack.empty()) {
      const size_t i = stack.back();
      stack.pop_back();
      region.push_back(i);
      const int u = static_cast<int>(i % w), v = static_cast<int>(i / w);
      const int nu[4] = {u - 1, u + 1, u, u}, nv[4] = {v, v, v - 1, v + 1};
      for (int d = 0; d < 4; ++d) {
        if (nu[d] < 0 || nu[d] >= w || nv[d] < 0 || nv[d] >= h) continue;
        const size_t j = static_cast<size_t>(nv[d]) * w + nu[d];
        if (is_stray[j] && maps.semantic[j] == cls && region_of[j] < 0) {
          region_of[j] = id;
          stack.push_back(j);
        } else {
          count(j);
        }
      }
    }
    const bool touching = std::any_of(touches.begin(), touches.end(), [](int t) { return t > 0; });
    if (!touching && r > 0) {
      for (const size_t i : region) {
        if (on_border(i, region_of)) for_window(i, count);
      }
    }
    ++id;
    const auto most = std::max_element(touches.begin(), touches.end());
    if (most != touches.end() && *most > 0) {
      for (const size_t i : region) owner[i] = static_cast<int>(most - touches.begin());
    } else {
      islands.push_back(region);
      island_class.push_back(cls);
    }
  }

  // 2. Islands of one class within island_join_px of each other are one (union-find): the two
  // ends of a pen whose centre was missed, cut by a thin object across it.
  std::vector<int> island_of(n, -1), parent(islands.size());
  for (size_t a = 0; a < islands.size(); ++a) {
    parent[a] = static_cast<int>(a);
    for (const size_t i : islands[a]) island_of[i] = static_cast<int>(a);
  }
  const auto find = [&](int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (size_t a = 0; a < islands.size() && r > 0; ++a) {
    for (const size_t i : islands[a]) {
      if (!on_border(i, island_of)) continue;
      for_window(i, [&](size_t j) {
        const int b = island_of[j];
        if (b >= 0 && island_class[b] == island_class[a])
          parent[find(b)] = find(static_cast<int>(a));
      });
    }
  }
  std::vector<std::vector<size_t>> merged(islands.size());
  for (size_t a = 0; a < islands.size(); ++a) {
    std::vector<size_t>& to = merged[find(static_cast<int>(a))];
    to.insert(to.end(), islands[a].begin(), islands[a].end());
  }

  // Whether an island's pixels pass the checks of an instance of class `cls` (its category's
  // minimum area, and at least `min_px`) and of sure semantics.
  const auto sure = [&](const std::vector<size_t>& px, int cls, int min_px) {
    if (static_cast<int>(px.size()) < std::max(min_px, options.MinAreaOf(cls - 1))) return false;
    double semantic_sum = 0;
    for (const size_t i : px) semantic_sum += maps.semantic_score[i];
    // A patch of a large object that its classifier doubts is no object.
    return semantic_sum >= options.island_min_semantic * static_cast<double>(px.size());
  };

  // 3. An island with a pixel in the head cell of a found peak that no pixel voted for is that
  // peak's instance (step 2 gave its pixels to a neighbour), if it passes the checks of
  // `sure`. The head cells within the NMS window of a peak that has pixels now: their centre
  // values are that peak's, not an island's.
  std::vector<uint8_t> has_pixels(centres, 0);
  for (size_t k = 0; k < centres; ++k) {
    has_pixels[k] = majority[k] != 0;
    if (has_pixels[k]) continue;
    for (int v = peaks[k].v * s; v < (peaks[k].v + 1) * s && !has_pixels[k]; ++v) {
      for (int u = peaks[k].u * s; u < (peaks[k].u + 1) * s; ++u) {
        const int a = island_of[static_cast<size_t>(v) * w + u];
        if (a < 0) continue;
        const int root = find(a);
        std::vector<size_t>& px = merged[root];
        if (px.empty() || !sure(px, island_class[root], 0)) continue;
        for (const size_t i : px) owner[i] = static_cast<int>(k);
        px.clear();
        has_pixels[k] = 1;
        break;
      }
    }
  }
  std::vector<uint8_t> near_peak(static_cast<size_t>(hw) * hh, 0);
  const int nr = options.nms_radius;
  for (size_t k = 0; k < centres; ++k) {
    if (!has_pixels[k]) continue;
    const CentrePeak& p = peaks[k];
    for (int v = std::max(0, p.v - nr); v <= std::min(hh - 1, p.v + nr); ++v) {
      for (int u = std::max(0, p.u - nr); u <= std::min(hw - 1, p.u + nr); ++u) {
        near_peak[static_cast<size_t>(v) * hw + u] = 1;
      }
    }
  }

  // 4. An island large enough for its category, with a centre value of its own and sure
  // semantics, becomes an instance; the largest first, up to max_instances centres in all.
  struct Candidate {
    size_t island;
    float peak;
  };
  std::vector<Candidate> candidates;
  for (size_t a = 0; a < merged.size(); ++a) {
    const std::vector<size_t>& px = merged[a];
    if (px.empty() || !sure(px, island_class[a], options.island_min_px)) continue;
    float peak = 0;
    for (const size_t i : px) {
      const size_t j = static_cast<size_t>(i / w / s) * hw + (i % w) / s;
      if (!near_peak[j]) peak = std::max(peak, maps.centre[j]);
    }
    if (peak < options.island_min_centre) continue;  // no sign of an object's centre
    candidates.push_back({a, peak});
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [&](const Candidate& x, const Candidate& y) {
                     return merged[x.island].size() > merged[y.island].size();
                   });
  const size_t room = static_cast<size_t>(std::max(0, options.max_instances)) -
                      std::min(centres, static_cast<size_t>(std::max(0, options.max_instances)));
  if (candidates.size() > room) candidates.resize(room);
  for (const Candidate& c : candidates) {
    double su = 0, sv = 0;
    const int k = static_cast<int>(peak_value.size());
    for (const size_t i : merged[c.island]) {
      su += static_cast<double>(i % w);
      sv += static_cast<double>(i / w);
      owner[i] = k;
    }
    const double count = static_cast<double>(merged[c.island].size());
    cu.push_back(static_cast<float>(su / count));
    cv.push_back(static_cast<float>(sv / count));
    peak_value.push_back(c.peak);
  }
}

}  // namespace

double ShapeLogLikelihood(const CategoryShape& shape, double log_full_area, double log_elongation) {
  const double za = (log_full_area - shape.log_area_mean) / shape.log_area_sd;
  const double ze = (log_elongation - shape.log_elongation_mean) / shape.log_elongation_sd;
  return -0.5 * (za * za + ze * ze) - std::log(shape.log_area_sd) -
         std::log(shape.log_elongation_sd);
}

float CalcFramePosition(int index, int stride) {
  return (static_cast<float>(index) + 0.5f) * static_cast<float>(stride) - 0.5f;
}

std::pair<int, int> CalcFramePixel(const CentrePeak& peak, int stride, int width, int height) {
  const auto at = [stride](int index, int size) {
    return std::clamp(static_cast<int>(std::lround(CalcFramePosition(index, stride))), 0, size - 1);
  };
  return {at(peak.u, width), at(peak.v, height)};
}

void ApplySemanticBias(const std::vector<float>& log_bias, SegmenterMaps& maps) {
  const size_t n = static_cast<size_t>(maps.width) * maps.height;
  if (n == 0 || maps.semantic_prob.size() % n != 0 || maps.semantic_prob.size() / n < 2) {
    throw std::invalid_argument("segmenter maps: semantic_prob has " +
                                std::to_string(maps.semantic_prob.size()) +
                                " values, expected (classes + 1) planes of " + std::to_string(n));
  }
  const size_t classes = maps.semantic_prob.size() / n;  // background included
  if (log_bias.size() > classes - 1 || classes > 256) {
    throw std::invalid_argument("semantic bias: " + std::to_string(log_bias.size()) +
                                " categories for maps of " + std::to_string(classes - 1));
  }
  maps.semantic.assign(n, 0);
  maps.semantic_score.resize(n);
  // The background's plane first (bias 0), then each class weighted by exp(bias): the
  // running best weighted probability per pixel in semantic_score, then its unbiased one.
  const float* p = maps.semantic_prob.data();
  std::copy(p, p + n, maps.semantic_score.begin());
  for (size_t c = 1; c < classes; ++c) {
    const float b = c - 1 < log_bias.size() ? log_bias[c - 1] : 0.0f;
    const float weight = std::exp(b);
    const float* pc = p + c * n;
    for (size_t i = 0; i < n; ++i) {
      const float weighted = pc[i] * weight;
      if (weighted > maps.semantic_score[i]) {
        maps.semantic_score[i] = weighted;
        maps.semantic[i] = static_cast<uint8_t>(c);
      }
    }
  }
  for (size_t i = 0; i < n; ++i) maps.semantic_score[i] = p[maps.semantic[i] * n + i];
}

std::vector<CentrePeak> FindCentres(const std::vector<float>& centre, int width, int height,
                                    const GroupingOptions& options) {
  std::vector<CentrePeak> peaks;
  const int r = options.nms_radius;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const float c = centre[static_cast<size_t>(v) * width + u];
      if (c < options.centre_threshold) continue;
      // A peak is the maximum of its window; ties go to the first pixel in raster order.
      bool is_max = true;
      for (int dv = -r; dv <= r && is_max; ++dv) {
        const int vv = v + dv;
        if (vv < 0 || vv >= height) continue;
        for (int du = -r; du <= r; ++du) {
          const int uu = u + du;
          if (uu < 0 || uu >= width || (du == 0 && dv == 0)) continue;
          const float o = centre[static_cast<size_t>(vv) * width + uu];
          const bool earlier = dv < 0 || (dv == 0 && du < 0);
          if (o > c || (o == c && earlier)) {
            is_max = false;
            break;
          }
        }
      }
      if (is_max) peaks.push_back({u, v, c});
    }
  }
  std::stable_sort(peaks.begin(), peaks.end(),
                   [](const CentrePeak& a, const CentrePeak& b) { return a.value > b.value; });
  if (static_cast<int>(peaks.size()) > options.max_instances) peaks.resize(options.max_instances);
  return peaks;
}

std::vector<GroupedInstance> GroupInstances(const SegmenterMaps& maps,
                                            const GroupingOptions& options) {
  if (maps.width <= 0 || maps.height <= 0) {
    throw std::invalid_argument("segmenter maps: empty size");
  }
  if (maps.stride < 1 || maps.width % maps.stride != 0 || maps.height % maps.stride != 0) {
    throw std::invalid_argument("segmenter maps: stride " + std::to_string(maps.stride) +
                                " does not divide the size");
  }
  const int w = maps.width, h = maps.height, s = maps.stride;
  const int hw = maps.head_width(), hh = maps.head_height();
  const size_t n = static_cast<size_t>(w) * h, hn = static_cast<size_t>(hw) * hh;
  RequireSize("semantic", maps.semantic.size(), n);
  RequireSize("semantic_score", maps.semantic_score.size(), n);
  RequireSize("centre", maps.centre.size(), hn);
  RequireSize("offset_u", maps.offset_u.size(), hn);
  RequireSize("offset_v", maps.offset_v.size(), hn);
  RequireSize("visible", maps.visible.size(), hn);

  // 1. Centres, in full-resolution pixels (the centre of their head cell).
  const std::vector<CentrePeak> peaks = FindCentres(maps.centre, hw, hh, options);
  if (peaks.empty() && options.island_min_px <= 0) return {};  // (islands need no peak)
  std::vector<float> cu(peaks.size()), cv(peaks.size());
  for (size_t k = 0; k < peaks.size(); ++k) {
    cu[k] = CalcFramePosition(peaks[k].u, s);
    cv[k] = CalcFramePosition(peaks[k].v, s);
  }

  int max_class = 0;
  for (uint8_t c : maps.semantic) max_class = std::max<int>(max_class, c);
  const size_t classes = static_cast<size_t>(max_class) + 1;

  // 2a. With the class-aware vote: each centre's class, the majority of the 5 x 5 pixels
  // around its peak (0: background only).
  const bool class_aware = options.class_vote_slack_px > 0;
  std::vector<int> centre_class(peaks.size(), 0);
  if (class_aware) {
    std::vector<int> count(classes);
    for (size_t k = 0; k < peaks.size(); ++k) {
      std::fill(count.begin(), count.end(), 0);
      const auto [pu, pv] = CalcFramePixel(peaks[k], s, w, h);
      for (int v = std::max(0, pv - 2); v <= std::min(h - 1, pv + 2); ++v) {
        for (int u = std::max(0, pu - 2); u <= std::min(w - 1, pu + 2); ++u) {
          ++count[maps.semantic[static_cast<size_t>(v) * w + u]];
        }
      }
      int best = 0;
      for (size_t c = 1; c < classes; ++c) {
        if (count[c] > best) {
          best = count[c];
          centre_class[k] = static_cast<int>(c);
        }
      }
    }
  }

  // 2b. Each foreground pixel votes for the centre nearest to where its offset points (or the
  // nearest of its own class, within the slack).
  const float max_d2 = options.max_vote_distance_px * options.max_vote_distance_px;
  std::vector<int> owner(n, -1);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      if (maps.semantic[i] == 0) continue;
      const size_t j = static_cast<size_t>(v / s) * hw + u / s;
      const float pu = static_cast<float>(u) + maps.offset_u[j];
      const float pv = static_cast<float>(v) + maps.offset_v[j];
      float best = max_d2, best_same = max_d2;
      int best_k = -1, best_same_k = -1;
      for (size_t k = 0; k < peaks.size(); ++k) {
        const float du = pu - cu[k], dv = pv - cv[k];
        const float d2 = du * du + dv * dv;
        if (d2 < best) {
          best = d2;
          best_k = static_cast<int>(k);
        }
        if (class_aware && centre_class[k] == maps.semantic[i] && d2 < best_same) {
          best_same = d2;
          best_same_k = static_cast<int>(k);
        }
      }
      if (best_same_k >= 0 && best_same_k != best_k &&
          std::sqrt(best_same) <= std::sqrt(best) + options.class_vote_slack_px) {
        best_k = best_same_k;
      }
      owner[i] = best_k;
    }
  }

  // 2c. Class islands (see the header): regions of one class inside an instance of another
  // join an instance of their own class that they touch, or become instances of their own.
  std::vector<float> peak_value(peaks.size());
  for (size_t k = 0; k < peaks.size(); ++k) peak_value[k] = peaks[k].value;
  if (options.island_min_px > 0) {
    AddClassIslands(maps, options, classes, peaks, owner, cu, cv, peak_value);
  }
  const size_t centres = peak_value.size();

  // 3. Per centre: class votes, then the instance.
  std::vector<int> votes(centres * classes, 0);
  std::vector<Moments> moments(centres);
  std::vector<double> visible_sums(centres, 0.0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      if (owner[i] < 0) continue;
      const size_t k = static_cast<size_t>(owner[i]);
      ++votes[k * classes + maps.semantic[i]];
      moments[k].Add(u, v);
      visible_sums[k] += maps.visible[static_cast<size_t>(v / s) * hw + u / s];
    }
  }
  const bool use_shape = options.shape_weight > 0 && !options.category_shapes.empty();
  std::vector<GroupedInstance> out;
  for (size_t k = 0; k < centres; ++k) {
    int area = 0, best_class = 0, best_votes = 0;
    for (size_t c = 1; c < classes; ++c) {
      const int nv = votes[k * classes + c];
      area += nv;
      if (nv > best_votes) {
        best_votes = nv;
        best_class = static_cast<int>(c);
      }
    }
    if (best_class == 0) continue;
    const double visible = std::clamp(visible_sums[k] / area, 0.0, 1.0);
    const double log_full_area = std::log(area / std::max(visible, 0.2));
    const double log_elongation = std::log(moments[k].Elongation());
    if (use_shape) {
      // The votes as a smoothed distribution over the classes, times the shape prior.
      double best_score = -std::numeric_limits<double>::infinity();
      const size_t shaped = std::min(classes - 1, options.category_shapes.size());
      for (size_t c = 1; c <= shaped; ++c) {
        const double sc = std::log((votes[k * classes + c] + 1.0) / (area + double(classes - 1))) +
                          options.shape_weight * ShapeLogLikelihood(options.category_shapes[c - 1],
                                                                    log_full_area, log_elongation);
        if (sc > best_score) {
          best_score = sc;
          best_class = static_cast<int>(c);
        }
      }
    }
    if (area < options.MinAreaOf(best_class - 1)) continue;
    GroupedInstance g;
    g.category_index = best_class - 1;
    g.log_full_area = log_full_area;
    g.log_elongation = log_elongation;
    g.centre_u = cu[k];
    g.centre_v = cv[k];
    g.mask.width = w;
    g.mask.height = h;
    g.mask.data.assign(n, 0);
    int umin = w, vmin = h, umax = -1, vmax = -1;
    double score_sum = 0;
    int score_count = 0;
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const size_t i = static_cast<size_t>(v) * w + u;
        if (owner[i] != static_cast<int>(k)) continue;
        g.mask.data[i] = 1;
        umin = std::min(umin, u);
        umax = std::max(umax, u);
        vmin = std::min(vmin, v);
        vmax = std::max(vmax, v);
        if (maps.semantic[i] == best_class) {
          score_sum += maps.semantic_score[i];
          ++score_count;
        }
      }
    }
    g.bbox = {static_cast<double>(umin), static_cast<double>(vmin),
              static_cast<double>(umax - umin + 1), static_cast<double>(vmax - vmin + 1)};
    g.score = peak_value[k] > 1.0f ? 1.0 : peak_value[k];
    g.score *= score_count > 0 ? score_sum / score_count : 0.0;
    g.visible_fraction = visible;
    if (g.score < options.MinScoreOf(g.category_index)) continue;
    out.push_back(std::move(g));
  }
  std::stable_sort(out.begin(), out.end(), [](const GroupedInstance& a, const GroupedInstance& b) {
    return a.score > b.score;
  });
  return out;
}

}  // namespace mqa::perception
