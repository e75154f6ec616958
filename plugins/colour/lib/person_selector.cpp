#include "person_selector.hpp"

#include <algorithm>
#include <cmath>

namespace tether::colour {

std::vector<std::pair<int, int>> touching_pairs(const ConnectedComponents& face,
                                                const ConnectedComponents& shirt) {
  std::vector<std::pair<int, int>> pairs;
  const auto& fr = face.runs();
  const auto& sr = shirt.runs();
  // Both run lists are sorted by row, then x: merge them row by row.
  size_t i = 0, j = 0;
  while (i < fr.size() && j < sr.size()) {
    if (fr[i].y != sr[j].y) {
      (fr[i].y < sr[j].y ? i : j)++;
      continue;
    }
    const int y = fr[i].y;
    size_t i_end = i, j_end = j;
    while (i_end < fr.size() && fr[i_end].y == y) ++i_end;
    while (j_end < sr.size() && sr[j_end].y == y) ++j_end;
    for (size_t a = i, b = j; a < i_end && b < j_end;) {
      if (fr[a].x1 >= sr[b].x0 && sr[b].x1 >= fr[a].x0) {
        const std::pair<int, int> p{fr[a].component, sr[b].component};
        if (std::find(pairs.begin(), pairs.end(), p) == pairs.end()) pairs.push_back(p);
      }
      (fr[a].x1 < sr[b].x1 ? a : b)++;
    }
    i = i_end;
    j = j_end;
  }
  return pairs;
}

bool plausible_pair(const Component& f, const Component& s, double reference_face_area,
                    const SelectionRule& rule, double reference_shirt_area) {
  if (f.area < rule.min_face_area || s.area <= 0) return false;
  if (reference_face_area > 0) {
    const double ratio = f.area / reference_face_area;
    if (ratio < rule.face_area_min_ratio || ratio > rule.face_area_max_ratio) return false;
  }
  if (reference_shirt_area > 0) {
    const double ratio = s.area / reference_shirt_area;
    if (ratio < rule.shirt_area_min_ratio || ratio > rule.shirt_area_max_ratio) return false;
  }
  const double shirt_ratio = static_cast<double>(s.area) / f.area;
  if (shirt_ratio < rule.shirt_face_min_ratio || shirt_ratio > rule.shirt_face_max_ratio)
    return false;
  // Face above shirt: its centre higher and its top not below the shirt's top.
  if (!(f.cy < s.cy) || f.box.y > s.box.y) return false;
  const double reach = rule.max_horizontal_offset * 0.5 * (s.box.width + f.box.width);
  return std::abs(f.cx - s.cx) <= reach;
}

Person select_person(const ConnectedComponents& face, const ConnectedComponents& shirt,
                     const std::vector<std::pair<int, int>>& pairs, double reference_face_area,
                     const SelectionRule& rule, std::optional<cv::Point2d> prior,
                     double prior_sigma, double reference_shirt_area) {
  Person best;
  double best_total = 0;
  for (const auto& [fi, si] : pairs) {
    const Component& f = face.components()[fi];
    const Component& s = shirt.components()[si];
    if (!plausible_pair(f, s, reference_face_area, rule, reference_shirt_area)) continue;
    ++best.candidates;
    double score = 1;
    if (reference_face_area > 0) score *= std::exp(-std::abs(std::log(f.area / reference_face_area)));
    if (prior && prior_sigma > 0) {
      const double dx = f.cx - prior->x, dy = f.cy - prior->y;
      score *= std::exp(-0.5 * (dx * dx + dy * dy) / (prior_sigma * prior_sigma));
    }
    const double total = f.area + s.area;
    // Equal scores (no reference, no prior): the larger person, i.e. the nearest one.
    if (!best.found || score > best.confidence + 1e-12 ||
        (std::abs(score - best.confidence) <= 1e-12 && total > best_total)) {
      best.found = true;
      best.face = fi;
      best.shirt = si;
      best.face_region = f;
      best.shirt_region = s;
      best.confidence = score;
      best_total = total;
    }
  }
  if (best.found) {
    const cv::Rect u = best.face_region.box | best.shirt_region.box;
    best.box = cv::Rect2d(u.x, u.y, u.width, u.height);
  }
  return best;
}

}  // namespace tether::colour
