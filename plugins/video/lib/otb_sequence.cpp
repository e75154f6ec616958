#include "otb_sequence.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace tether::video {
namespace {

bool is_image_name(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".bmp";
}

// One number of a ground-truth line; "NaN" (used by OTB for absent targets) is accepted.
bool parse_number(const std::string& tok, double& v) {
  if (tok == "NaN" || tok == "nan" || tok == "NAN") {
    v = std::nan("");
    return true;
  }
  char* end = nullptr;
  v = std::strtod(tok.c_str(), &end);
  return end != tok.c_str() && *end == '\0';
}

}  // namespace

cv::Rect2d from_otb(const cv::Rect2d& b) { return {b.x - 1, b.y - 1, b.width, b.height}; }
cv::Rect2d to_otb(const cv::Rect2d& b) { return {b.x + 1, b.y + 1, b.width, b.height}; }

std::vector<cv::Rect2d> OtbSequence::parse_ground_truth(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open ground truth file");
  std::vector<cv::Rect2d> boxes;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    // Comma, tab and space all separate; runs of them count as one.
    std::string norm = line;
    std::replace_if(norm.begin(), norm.end(), [](char c) { return c == ',' || c == '\t' || c == ';'; }, ' ');
    std::istringstream ss(norm);
    std::vector<std::string> toks;
    for (std::string t; ss >> t;) toks.push_back(t);
    if (toks.empty()) {
      // Trailing blank lines are fine; a blank line before more boxes would shift frames.
      continue;
    }
    double v[4];
    bool ok = toks.size() == 4;
    for (size_t k = 0; ok && k < 4; ++k) ok = parse_number(toks[k], v[k]);
    if (!ok)
      throw std::runtime_error(path + ":" + std::to_string(lineno) +
                               ": malformed ground-truth box '" + line +
                               "': expected 4 numbers x,y,w,h separated by commas, tabs or spaces");
    if ((std::isfinite(v[2]) && v[2] < 0) || (std::isfinite(v[3]) && v[3] < 0))
      throw std::runtime_error(path + ":" + std::to_string(lineno) + ": negative box size in '" +
                               line + "'");
    boxes.push_back(from_otb(cv::Rect2d(v[0], v[1], v[2], v[3])));
  }
  return boxes;
}

OtbSequence OtbSequence::load(const std::string& dir) {
  OtbSequence s;
  s.dir = dir;
  fs::path root(dir);
  if (!fs::is_directory(root))
    throw std::runtime_error(dir + ": not a directory (expected an OTB sequence with img/ and "
                                   "groundtruth_rect.txt)");
  fs::path img = root / "img";
  if (!fs::is_directory(img))
    throw std::runtime_error(dir + ": no img/ folder (OTB layout: img/0001.jpg ...)");
  for (const auto& e : fs::directory_iterator(img))
    if (e.is_regular_file() && is_image_name(e.path())) s.frames.push_back(e.path().string());
  // Zero-padded names sort numerically; compare by length first for unpadded ones too.
  std::sort(s.frames.begin(), s.frames.end(), [](const std::string& a, const std::string& b) {
    std::string fa = fs::path(a).filename().string(), fb = fs::path(b).filename().string();
    return fa.size() != fb.size() ? fa.size() < fb.size() : fa < fb;
  });
  if (s.frames.empty()) throw std::runtime_error(img.string() + ": no .jpg/.png images");
  fs::path gt = root / "groundtruth_rect.txt";
  if (fs::exists(gt)) {
    s.truth = parse_ground_truth(gt.string());
    if (s.truth.size() > s.frames.size())
      throw std::runtime_error(gt.string() + ": " + std::to_string(s.truth.size()) +
                               " boxes but only " + std::to_string(s.frames.size()) +
                               " images in " + img.string());
  }
  return s;
}

std::string OtbSequence::name() const {
  fs::path p(dir);
  while (!p.empty() && p.filename().empty()) p = p.parent_path();  // "seq/" names "seq"
  return p.filename().string();
}

bool OtbSequence::has_truth(size_t frame) const {
  if (frame >= truth.size()) return false;
  const cv::Rect2d& b = truth[frame];
  return std::isfinite(b.x) && std::isfinite(b.y) && std::isfinite(b.width) &&
         std::isfinite(b.height) && b.width > 0 && b.height > 0;
}

cv::Mat OtbSequence::read_frame(size_t i) const {
  if (i >= frames.size())
    throw std::out_of_range(dir + ": frame " + std::to_string(i) + " of " +
                            std::to_string(frames.size()));
  cv::Mat m = cv::imread(frames[i], cv::IMREAD_COLOR);
  if (m.empty())
    throw std::runtime_error(frames[i] + ": cannot read image (missing, truncated or not an image)");
  return m;
}

}  // namespace tether::video
