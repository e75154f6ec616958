#include "protocols.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace tether::eval {

Protocol parse_protocol(const std::string& name) {
  if (name == "ope") return Protocol::kOpe;
  if (name == "tre") return Protocol::kTre;
  if (name == "sre") return Protocol::kSre;
  throw std::invalid_argument("unknown protocol '" + name + "'; choose from ope, tre, sre");
}

std::string protocol_name(Protocol p) {
  switch (p) {
    case Protocol::kTre:
      return "tre";
    case Protocol::kSre:
      return "sre";
    default:
      return "ope";
  }
}

std::vector<size_t> tre_start_frames(const std::vector<cv::Rect2d>& truth,
                                     const std::vector<bool>& has_truth, size_t frames,
                                     int segments, size_t min_length) {
  // Idx in splitSeqTRE.m: annotated frames whose box starts inside the image (1-based x, y > 0,
  // so 0-based x, y > -1).
  std::vector<size_t> idx;
  for (size_t i = 0; i < frames && i < truth.size() && i < has_truth.size(); ++i)
    if (has_truth[i] && truth[i].x > -1 && truth[i].y > -1) idx.push_back(i);
  if (idx.empty()) return {};
  // E: the last candidate with at least min_length frames to the end (1-based position).
  size_t E = 0;
  for (size_t k = idx.size(); k > 0; --k)
    if (frames - idx[k - 1] >= min_length) {
      E = k;
      break;
    }
  if (E == 0) return {idx[0]};
  // [floor(1 : E/(S-1) : E), E]: element k is 1 + k E/(S-1), exactly floor(1 + k E / (S-1)) in
  // integers; k runs while 1 + k E/(S-1) <= E.
  const size_t S1 = static_cast<size_t>(std::max(1, segments - 1));
  std::vector<size_t> starts;
  for (size_t k = 0; k * E <= S1 * (E - 1); ++k) starts.push_back(idx[(k * E) / S1]);
  starts.push_back(idx[E - 1]);
  return starts;
}

std::vector<SreBox> sre_boxes(const cv::Rect2d& r, cv::Size image) {
  // shiftInitBB.m: shifts by a tenth of the box size, rounded (MATLAB rounds halves away from
  // zero, as std::round does); scalings about the centre, rounded.
  const double dx = std::round(0.1 * r.width), dy = std::round(0.1 * r.height);
  auto shifted = [&](double sx, double sy) {
    return cv::Rect2d(r.x + sx * dx, r.y + sy * dy, r.width, r.height);
  };
  auto scaled = [&](double ratio) {
    const double cx = r.x + r.width / 2, cy = r.y + r.height / 2;
    const double w = ratio * r.width, h = ratio * r.height;
    return cv::Rect2d(std::round(cx - w / 2), std::round(cy - h / 2), std::round(w), std::round(h));
  };
  std::vector<SreBox> boxes{
      {"left", shifted(-1, 0)},       {"right", shifted(1, 0)},       {"up", shifted(0, -1)},
      {"down", shifted(0, 1)},        {"topLeft", shifted(-1, -1)},   {"topRight", shifted(1, -1)},
      {"bottomLeft", shifted(-1, 1)}, {"bottomRight", shifted(1, 1)}, {"scale_8", scaled(0.8)},
      {"scale_9", scaled(0.9)},       {"scale_11", scaled(1.1)},      {"scale_12", scaled(1.2)}};
  for (auto& b : boxes) {
    cv::Rect2d& x = b.box;
    if (x.x + x.width > image.width) x.x = image.width - x.width;
    if (x.y + x.height > image.height) x.y = image.height - x.height;
    x.x = std::max(0.0, x.x);
    x.y = std::max(0.0, x.y);
  }
  return boxes;
}

std::vector<RunPlan> plan_runs(Protocol protocol, const std::vector<cv::Rect2d>& truth,
                               const std::vector<bool>& has_truth, size_t frames, cv::Size image) {
  const bool first = frames > 0 && !truth.empty() && !has_truth.empty() && has_truth[0];
  if (protocol != Protocol::kTre && !first)
    throw std::invalid_argument("the first frame has no ground-truth box to initialise from");
  std::vector<RunPlan> runs;
  if (protocol == Protocol::kOpe) {
    runs.push_back({"ope", 0, truth[0]});
  } else if (protocol == Protocol::kTre) {
    for (size_t s : tre_start_frames(truth, has_truth, frames)) {
      char name[32];
      std::snprintf(name, sizeof name, "tre-from-%04zu", s + 1);
      runs.push_back({name, s, truth[s]});
    }
    if (runs.empty())
      throw std::invalid_argument(
          "no frame with a ground-truth box inside the image to start "
          "a TRE run from");
  } else {
    for (const auto& b : sre_boxes(truth[0], image)) runs.push_back({"sre-" + b.name, 0, b.box});
  }
  return runs;
}

}  // namespace tether::eval
