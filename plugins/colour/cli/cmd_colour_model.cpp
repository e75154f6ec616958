// `tether colour-model`: fits face and shirt models (paper eq. 2) from images with outlined
// regions, given as a ROI list or as mask images, and writes the YAML colour_person_detector
// loads. With --append, the pair is added to (or replaces its namesake in) an existing file,
// so that interior and daylight pairs live in one file.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <opencv2/imgcodecs.hpp>

#include "tether/cli.hpp"
#include "gaussian_colour_model.hpp"
#include "model_fitting.hpp"

namespace fs = std::filesystem;

namespace tether::cli {
namespace {

struct ColourModelArgs {
  std::string rois, masks, out, pair = "interior";
  bool append = false;
  double area_d2 = 4.6;
};

// One training image with its face and shirt regions.
struct Outlined {
  std::string image;
  std::vector<cv::Rect> face, shirt;
  std::string face_mask, shirt_mask;
  std::string where;  // list file and line, for messages
};

[[noreturn]] void bad(const std::string& msg) {
  std::cerr << "error: " << msg << "\n";
  fail(2);
}

std::string resolve(const std::string& p, const fs::path& base) {
  return fs::path(p).is_absolute() ? p : (base / p).lexically_normal().string();
}

// ROI list: `IMAGE face|shirt X Y W H` per line; '#' starts a comment.
std::vector<Outlined> read_rois(const std::string& file) {
  std::ifstream in(file);
  if (!in) bad(file + ": cannot open ROI list");
  std::vector<Outlined> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (auto h = line.find('#'); h != std::string::npos) line.erase(h);
    std::istringstream ss(line);
    std::string img, cls;
    if (!(ss >> img)) continue;
    int x, y, w, h;
    const std::string where = file + ":" + std::to_string(n);
    if (!(ss >> cls >> x >> y >> w >> h) || w <= 0 || h <= 0)
      bad(where + ": expected 'IMAGE face|shirt X Y W H' with W, H > 0, got '" + line + "'");
    if (cls != "face" && cls != "shirt") bad(where + ": class '" + cls + "' is not face or shirt");
    const std::string path = resolve(img, fs::path(file).parent_path());
    auto it = std::find_if(out.begin(), out.end(), [&](const Outlined& o) { return o.image == path; });
    if (it == out.end()) {
      out.push_back({path, {}, {}, "", "", where});
      it = out.end() - 1;
    }
    (cls == "face" ? it->face : it->shirt).emplace_back(x, y, w, h);
  }
  return out;
}

// Mask list: `IMAGE FACE_MASK SHIRT_MASK` per line ('-' for none); non-zero mask pixels count.
std::vector<Outlined> read_masks(const std::string& file) {
  std::ifstream in(file);
  if (!in) bad(file + ": cannot open mask list");
  std::vector<Outlined> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (auto h = line.find('#'); h != std::string::npos) line.erase(h);
    std::istringstream ss(line);
    std::string img, fm, sm;
    if (!(ss >> img)) continue;
    const std::string where = file + ":" + std::to_string(n);
    if (!(ss >> fm >> sm)) bad(where + ": expected 'IMAGE FACE_MASK SHIRT_MASK' ('-' for none)");
    const fs::path base = fs::path(file).parent_path();
    out.push_back({resolve(img, base), {}, {}, fm == "-" ? "" : resolve(fm, base),
                   sm == "-" ? "" : resolve(sm, base), where});
  }
  return out;
}

cv::Mat read_image(const std::string& path, const std::string& where, int flags) {
  cv::Mat m = cv::imread(path, flags);
  if (m.empty()) bad(where + ": cannot read image '" + path + "'");
  return m;
}

void run(const ColourModelArgs& a) {
  if (a.rois.empty() == a.masks.empty()) bad("give exactly one of --rois LIST or --masks LIST");
  const std::vector<Outlined> items = a.rois.empty() ? read_masks(a.masks) : read_rois(a.rois);
  if (items.empty()) bad("the list names no image");
  const colour::RgLut lut;
  colour::RgStatistics face, shirt;
  std::vector<cv::Mat> images;
  std::vector<cv::Mat> face_masks, shirt_masks;
  double intensity = 0;
  for (const Outlined& o : items) {
    const cv::Mat img = read_image(o.image, o.where, cv::IMREAD_COLOR);
    cv::Mat fm(img.size(), CV_8UC1, cv::Scalar(0)), sm = fm.clone();
    const cv::Rect all(0, 0, img.cols, img.rows);
    for (const auto& r : o.face) {
      if ((r & all) != r) bad(o.where + ": face region outside the " + std::to_string(img.cols) + "x" + std::to_string(img.rows) + " image " + o.image);
      fm(r).setTo(255);
    }
    for (const auto& r : o.shirt) {
      if ((r & all) != r) bad(o.where + ": shirt region outside the " + std::to_string(img.cols) + "x" + std::to_string(img.rows) + " image " + o.image);
      sm(r).setTo(255);
    }
    auto load_mask = [&](const std::string& p, cv::Mat& m) {
      if (p.empty()) return;
      m = read_image(p, o.where, cv::IMREAD_GRAYSCALE);
      if (m.size() != img.size()) bad(o.where + ": mask '" + p + "' is not the size of its image");
    };
    load_mask(o.face_mask, fm);
    load_mask(o.shirt_mask, sm);
    colour::accumulate_rg(img, fm, all, lut, face);
    colour::accumulate_rg(img, sm, all, lut, shirt);
    intensity += cv::mean(img).dot(cv::Scalar(1, 1, 1, 0)) * 100.0 / 765.0;
    images.push_back(img);
    face_masks.push_back(fm);
    shirt_masks.push_back(sm);
  }
  if (face.n < 5) bad("fewer than 5 chromatic face pixels outlined (" + std::to_string(int(face.n)) + ")");
  if (shirt.n < 5) bad("fewer than 5 chromatic shirt pixels outlined (" + std::to_string(int(shirt.n)) + ")");
  colour::ColourModelPair pair;
  pair.name = a.pair;
  pair.face = face.model();
  pair.shirt = shirt.model();
  // Reference areas: what the models keep of the outlined regions, per image (Sec. III, VI).
  double fa = 0, sa = 0;
  for (size_t i = 0; i < images.size(); ++i) {
    const cv::Rect all(0, 0, images[i].cols, images[i].rows);
    fa += colour::count_model_pixels(images[i], face_masks[i], all, lut, pair.face, a.area_d2);
    sa += colour::count_model_pixels(images[i], shirt_masks[i], all, lut, pair.shirt, a.area_d2);
  }
  pair.reference_face_area = fa / images.size();
  pair.reference_shirt_area = sa / images.size();
  pair.scene_intensity = intensity / images.size();

  colour::ColourModelSet set;
  if (a.append && fs::exists(a.out)) {
    try {
      set = colour::ColourModelSet::load_yaml(a.out);
    } catch (const std::exception& e) {
      bad(std::string("--append: ") + e.what());
    }
  }
  if (int k = set.find(pair.name); k >= 0)
    set.pairs[k] = pair;
  else
    set.pairs.push_back(pair);
  try {
    set.save_yaml(a.out);
  } catch (const std::exception& e) {
    bad(e.what());
  }
  std::cout << "pair '" << pair.name << "' from " << images.size() << " image(s): face mu (" << pair.face.mu(0) << ", "
            << pair.face.mu(1) << ") from " << face.n << " px, shirt mu (" << pair.shirt.mu(0) << ", " << pair.shirt.mu(1)
            << ") from " << shirt.n << " px, reference face area " << pair.reference_face_area << " px\n"
            << "wrote " << a.out << " (" << set.pairs.size() << " pair(s))\n";
}

}  // namespace

TETHER_CLI_COMMAND([](CLI::App& app) {
  auto a = std::make_shared<ColourModelArgs>();
  auto* c = app.add_subcommand("colour-model", "fit face/shirt colour models from outlined images");
  c->add_option("--rois", a->rois, "ROI list: lines 'IMAGE face|shirt X Y W H' (paths relative to the list)");
  c->add_option("--masks", a->masks, "mask list: lines 'IMAGE FACE_MASK SHIRT_MASK' ('-' for none)");
  c->add_option("--out", a->out, "model YAML to write")->required();
  c->add_option("--pair", a->pair, "name of the model pair (interior, daylight ...)")->capture_default_str();
  c->add_flag("--append", a->append, "add the pair to an existing --out file (replacing its namesake)");
  c->callback([a] { run(*a); });
});

}  // namespace tether::cli
