// The selection rule of paper Sec. II and IV: a person is a face candidate lying above a shirt
// candidate and bordering it, with areas plausible against the reference area. One person is
// chosen per frame.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "connected_components.hpp"

namespace tether::colour {

struct SelectionRule {
  double min_face_area = 4;           ///< px; smaller face candidates are noise
  double face_area_min_ratio = 0.1;   ///< face area / reference face area, when known
  double face_area_max_ratio = 10.0;
  double shirt_area_min_ratio = 0.2;  ///< shirt area / reference shirt area, when known
  /// A box-fitted reference counts the torso part of the box, about a third of the shirt, so
  /// the bound leaves room for a person who walks up to the robot (area ~ 1/distance^2).
  double shirt_area_max_ratio = 10.0;
  double shirt_face_min_ratio = 0.5;  ///< shirt area / face area
  double shirt_face_max_ratio = 60.0;
  /// Horizontal alignment: |face.cx - shirt.cx| <= this * (shirt box width / 2 + face box
  /// width / 2).
  double max_horizontal_offset = 1.0;
};

/// The chosen face/shirt pair.
struct Person {
  bool found = false;
  int face = -1, shirt = -1;  ///< component indices
  Component face_region, shirt_region;
  cv::Rect2d box;             ///< face box union shirt box
  double confidence = 0;      ///< 0..1: area plausibility times closeness to the prior
  int candidates = 0;         ///< pairs that passed the rule
};

/// Face/shirt component pairs that share a pixel. Both labellings must come from masks of one
/// size and offset (the dilated masks).
std::vector<std::pair<int, int>> touching_pairs(const ConnectedComponents& face,
                                                const ConnectedComponents& shirt);

/// Whether a pair passes the rule (face above and aligned with shirt, plausible areas).
bool plausible_pair(const Component& face, const Component& shirt, double reference_face_area,
                    const SelectionRule& rule, double reference_shirt_area = 0);

/// Applies the rule to the touching pairs and keeps the best: the face area closest to the
/// reference (log ratio) and, when `prior` is given, the face closest to it (Gaussian of
/// scale `prior_sigma` px). Components hold the measured (closed-mask) areas.
Person select_person(const ConnectedComponents& face, const ConnectedComponents& shirt,
                     const std::vector<std::pair<int, int>>& pairs, double reference_face_area,
                     const SelectionRule& rule, std::optional<cv::Point2d> prior = std::nullopt,
                     double prior_sigma = 0, double reference_shirt_area = 0);

}  // namespace tether::colour
