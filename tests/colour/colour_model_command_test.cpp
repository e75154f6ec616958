// `tether colour-model`: fits a pair from a ROI list or mask images, appends a second pair, and
// rejects bad lists with the file and line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "gaussian_colour_model.hpp"
#include "scratch.hpp"
#include "synthetic_scene.hpp"

namespace fs = std::filesystem;
using namespace tether::colour;

namespace {

const std::string kTether = TETHER_BINARY_DIR "/bin/tether";

int run_tether(const std::string& args, const fs::path& log) {
  return WEXITSTATUS(std::system((kTether + " " + args + " > " + log.string() + " 2>&1").c_str()));
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

struct Dir {
  fs::path path = tether_test::scratch_dir() / "colour_model";
  Dir() {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Dir() { fs::remove_all(path); }
};

}  // namespace

TEST(ColourModelCommand, FitsFromRoisAndAppendsAPair) {
  Dir d;
  ttest::SceneColours c;
  cv::imwrite((d.path / "a.png").string(), ttest::person_frame({160, 120}, {80, 40}, 6, c));
  std::ofstream(d.path / "rois.txt") << "# image class x y w h\na.png face 77 37 6 6\na.png shirt 70 50 20 25\n";
  const fs::path out = d.path / "models.yaml";
  ASSERT_EQ(run_tether("colour-model --rois " + (d.path / "rois.txt").string() + " --out " + out.string(),
                   d.path / "log1"), 0) << read(d.path / "log1");
  // A second, daylight pair from mask images.
  ttest::SceneColours day;
  day.shirt = {60, 170, 60};
  cv::imwrite((d.path / "b.png").string(), ttest::person_frame({160, 120}, {80, 40}, 6, day));
  cv::Mat fm(120, 160, CV_8UC1, cv::Scalar(0)), sm = fm.clone();
  cv::circle(fm, {80, 40}, 4, 255, cv::FILLED);
  sm(cv::Rect(70, 50, 20, 25)).setTo(255);
  cv::imwrite((d.path / "b_face.png").string(), fm);
  cv::imwrite((d.path / "b_shirt.png").string(), sm);
  std::ofstream(d.path / "masks.txt") << "b.png b_face.png b_shirt.png\n";
  ASSERT_EQ(run_tether("colour-model --masks " + (d.path / "masks.txt").string() + " --pair daylight --append --out " +
                       out.string(), d.path / "log2"), 0) << read(d.path / "log2");
  const ColourModelSet set = ColourModelSet::load_yaml(out.string());
  ASSERT_EQ(set.pairs.size(), 2u);
  EXPECT_EQ(set.pairs[0].name, "interior");
  EXPECT_EQ(set.pairs[1].name, "daylight");
  EXPECT_NEAR(set.pairs[0].face.mu(0), 170.0 / 360, 0.01);
  EXPECT_NEAR(set.pairs[0].shirt.mu(0), 40.0 / 270, 0.01);
  EXPECT_NEAR(set.pairs[1].shirt.mu(1), 170.0 / 290, 0.01);
  EXPECT_NEAR(set.pairs[0].reference_face_area, 36, 6);
  EXPECT_GT(set.pairs[1].scene_intensity, 1);
}

TEST(ColourModelCommand, BadListsNameTheLine) {
  Dir d;
  cv::imwrite((d.path / "a.png").string(), ttest::person_frame({160, 120}, {80, 40}, 6));
  const std::string out = (d.path / "m.yaml").string();
  std::ofstream(d.path / "bad.txt") << "a.png face 77 37 6 6\na.png hat 1 2 3 4\n";
  EXPECT_EQ(run_tether("colour-model --rois " + (d.path / "bad.txt").string() + " --out " + out, d.path / "log"), 2);
  EXPECT_NE(read(d.path / "log").find("bad.txt:2"), std::string::npos) << read(d.path / "log");
  std::ofstream(d.path / "missing.txt") << "nothere.png face 1 1 4 4\n";
  EXPECT_EQ(run_tether("colour-model --rois " + (d.path / "missing.txt").string() + " --out " + out, d.path / "log"), 2);
  EXPECT_NE(read(d.path / "log").find("nothere.png"), std::string::npos) << read(d.path / "log");
  std::ofstream(d.path / "outside.txt") << "a.png face 150 100 40 40\na.png shirt 1 1 4 4\n";
  EXPECT_EQ(run_tether("colour-model --rois " + (d.path / "outside.txt").string() + " --out " + out, d.path / "log"), 2);
  EXPECT_NE(read(d.path / "log").find("outside"), std::string::npos) << read(d.path / "log");
  EXPECT_FALSE(fs::exists(out));
}
