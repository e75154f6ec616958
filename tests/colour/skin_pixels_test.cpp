// The face model as a skin classifier on the UCI Skin Segmentation pixels (B G R label): fitted
// on four fifths of the skin pixels, tested on the remaining fifth of all pixels (every fifth
// line), through the same rg tables and achromatic criterion the detector uses.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "gaussian_colour_model.hpp"
#include "probability_table.hpp"
#include "rg_lut.hpp"

using namespace tether::colour;

namespace {

struct Pixel {
  int b, g, r;
  bool skin;
};

std::vector<Pixel> load() {
  std::ifstream in(TETHER_SHARED_DATA "/skin/Skin_NonSkin.txt");
  std::vector<Pixel> v;
  Pixel p;
  int label;
  while (in >> p.b >> p.g >> p.r >> label) {
    p.skin = label == 1;
    v.push_back(p);
  }
  return v;
}

}  // namespace

TEST(SkinPixels, FaceModelSeparatesSkinFromNonSkin) {
  const std::vector<Pixel> pixels = load();
  ASSERT_EQ(pixels.size(), 244962u) << "Skin_NonSkin.txt missing or changed";
  const RgLut lut;
  RgStatistics st;
  for (size_t i = 0; i < pixels.size(); ++i) {
    const Pixel& p = pixels[i];
    if (i % 5 == 0 || !p.skin || !lut.chromatic(lut.cell(p.b, p.g, p.r))) continue;  // train
    const double s = p.b + p.g + p.r;
    st.add(p.r / s, p.g / s);
  }
  const GaussianColourModel face = st.model();
  ProbabilityTable table;
  table.build(face, lut);
  const uint8_t level = ProbabilityTable::level(0.1);  // the detector's default threshold
  int tp = 0, fn = 0, fp = 0, tn = 0;
  for (size_t i = 0; i < pixels.size(); i += 5) {
    const Pixel& p = pixels[i];
    const bool said_skin = table[lut.cell(p.b, p.g, p.r)] >= level;
    if (p.skin) (said_skin ? tp : fn)++;
    else (said_skin ? fp : tn)++;
  }
  const double tpr = static_cast<double>(tp) / (tp + fn), fpr = static_cast<double>(fp) / (fp + tn);
  std::cout << "skin model mu (" << face.mu(0) << ", " << face.mu(1) << "), " << st.n
            << " training pixels; test TPR " << tpr << ", FPR " << fpr << " (" << tp + fn
            << " skin, " << fp + tn << " non-skin)\n";
  EXPECT_NEAR(face.mu(0), 0.45, 0.05);  // skin chromaticity: reddish, moderate green
  EXPECT_NEAR(face.mu(1), 0.31, 0.04);
  EXPECT_GT(tpr, 0.88);
  EXPECT_LT(fpr, 0.02);
}
