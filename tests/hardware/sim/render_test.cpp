// Rendering geometry: where a known point lands in the image and at what depth, walls and the
// floor at their distances, the stereo pair's disparity, and the target's true box and face.
#include <gtest/gtest.h>
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <set>

#include "renderer.hpp"
#include "simulation.hpp"

using namespace tether::sim;

namespace {

// A 20 m x 20 m room, a 0.2 m cube standing on a thin post-less box at a known place.
World room(double cube_x, double cube_y, double cube_z) {
  World w;
  w.file = "test";
  w.ceiling = 3.0;
  w.walls.push_back({{{10, -10}, {10, 10}, {-10, 10}, {-10, -10}}, true});
  Occluder o;
  o.shape = Occluder::Shape::Box;
  o.x = cube_x, o.y = cube_y, o.width = o.depth = 0.2, o.height = cube_z + 0.1;
  o.rgb = {20, 200, 20};
  w.occluders.push_back(o);
  w.target.start_x = -9, w.target.start_y = 9;  // out of the way
  return w;
}

// The test's own pinhole: world -> camera (x right, y down, z forward) for yaw, tilt.
void project(const CameraPose& c, const Intrinsics& k, double X, double Y, double Z, double* u,
             double* v, double* z) {
  const double dx = X - c.x, dy = Y - c.y, dz = Z - c.z;
  // Undo the yaw (about z), then the tilt (about the camera's right axis).
  const double fwd = std::cos(c.yaw) * dx + std::sin(c.yaw) * dy;
  const double left = -std::sin(c.yaw) * dx + std::cos(c.yaw) * dy;
  const double zc = std::cos(c.tilt) * fwd + std::sin(c.tilt) * dz;
  const double up = -std::sin(c.tilt) * fwd + std::cos(c.tilt) * dz;
  *u = k.cx + k.fx * (-left) / zc;
  *v = k.cy + k.fy * (-up) / zc;
  *z = zc;
}

struct View {
  cv::Mat bgr, depth, ids;
};

View render(const World& w, const Intrinsics& k, const CameraPose& cam) {
  Renderer r(w, k, {SkinPalette::builtin().face(1)});
  std::vector<ScenePerson> people;  // none
  View v;
  r.render(cam, people, LightKey{}, RenderOptions{}, &v.bgr, &v.depth, &v.ids);
  return v;
}

}  // namespace

TEST(SimRender, WallAndFloorDepthsStraightAhead) {
  const World w = room(-5, -5, 1);  // cube behind the camera
  const Intrinsics k = Intrinsics::from_hfov(320, 240, 60);
  CameraPose cam;
  cam.x = 2, cam.y = 0, cam.z = 1.2;
  const View v = render(w, k, cam);
  // The wall at x = 10 is 8 m ahead: every pixel of it has z = 8 whatever its column.
  for (int u : {0, 80, 160, 240, 319}) EXPECT_NEAR(v.depth.at<float>(110, u), 8.0f, 1e-4f) << u;
  // A floor pixel in row v: z = height * fy / (v - cy).
  for (int row : {200, 239}) {
    const double z = cam.z * k.fy / (row - k.cy);
    if (z < 8) {
      EXPECT_NEAR(v.depth.at<float>(row, 160), z, 1e-4 * z) << row;
    }
  }
  // Ceiling above: z = (3.0 - 1.2) fy / (cy - v).
  EXPECT_NEAR(v.depth.at<float>(0, 160), (3.0 - 1.2) * k.fy / k.cy, 1e-3);
}

TEST(SimRender, KnownPointProjectsToItsPixelAndDepth) {
  const Intrinsics k = Intrinsics::from_hfov(640, 480, 48.8);
  for (const auto& c : std::vector<std::array<double, 5>>{
           {0, 0, 1.1, 0, 0}, {1, 0.5, 1.0, 0.35, 0.15}, {-2, 1, 1.3, -0.4, -0.2}}) {
    CameraPose cam;
    cam.x = c[0], cam.y = c[1], cam.z = c[2], cam.yaw = c[3], cam.tilt = c[4];
    SCOPED_TRACE(c[3]);
    // A 0.2 m square post 1.4 m high, about 4 m ahead; P is on its face towards -x.
    const double X = cam.x + 4 * std::cos(cam.yaw) - 0.6 * std::sin(cam.yaw);
    const double Y = cam.y + 4 * std::sin(cam.yaw) + 0.6 * std::cos(cam.yaw);
    const View v = render(room(X, Y, 1.3), k, cam);
    double u, vv, z;
    project(cam, k, X - 0.1, Y, 1.0, &u, &vv, &z);
    const int pu = static_cast<int>(std::lround(u)), pv = static_cast<int>(std::lround(vv));
    const cv::Vec3b px = v.bgr.at<cv::Vec3b>(pv, pu);
    EXPECT_GT(px[1], 2 * px[2]);  // the post's green
    // Depth at that pixel: P's z, up to the face's slope over the half pixel of rounding.
    EXPECT_NEAR(v.depth.at<float>(pv, pu), z, 0.01);
    // The post's top front edge (z = 1.4, above every camera here) where it projects.
    double ut, vt, zt;
    project(cam, k, X - 0.1, Y, 1.4, &ut, &vt, &zt);
    int top = -1;
    for (int row = 0; row < k.height && top < 0; ++row) {
      const cv::Vec3b p = v.bgr.at<cv::Vec3b>(row, static_cast<int>(std::lround(ut)));
      if (p[1] > 2 * p[2]) top = row;
    }
    EXPECT_NEAR(top, vt, 1.0);
  }
}

TEST(SimRender, StereoDisparityIsFocalTimesBaselineOverDepth) {
  const Intrinsics k = Intrinsics::from_hfov(640, 480, 60);
  CameraPose cam;
  cam.z = 1.1;
  const World w = room(3.1, 0.5, 1.3);  // front face at x = 3.0, left edge at y = 0.6
  Renderer r(w, k, {SkinPalette::builtin().face(1)});
  cv::Mat left, right, depth;
  r.render(cam, {}, LightKey{}, RenderOptions{}, &left, &depth, nullptr);
  r.render(cam.shifted_right(0.12), {}, LightKey{}, RenderOptions{}, &right, nullptr, nullptr);
  auto left_edge = [](const cv::Mat& img, int row) {
    for (int u = 0; u < img.cols; ++u) {
      const cv::Vec3b p = img.at<cv::Vec3b>(row, u);
      if (p[1] > 2 * p[2]) return u;
    }
    return -1;
  };
  for (int row : {200, 240, 280}) {  // rectified: the same rows, shifted by f B / z
    const int ul = left_edge(left, row), ur = left_edge(right, row);
    ASSERT_GE(ul, 0);
    EXPECT_NEAR(ul - ur, k.fx * 0.12 / 3.0, 1.0) << row;
    EXPECT_NEAR(ul, k.cx - k.fx * 0.6 / 3.0, 1.0);
    EXPECT_NEAR(depth.at<float>(row, ul + 2), 3.0f, 1e-4f);
  }
}

TEST(SimRender, TargetTruthBoxFaceAndVisibility) {
  World w = room(-9, -9, 1);
  w.target.start_x = 5, w.target.start_y = 0, w.target.start_heading = 0;  // back to the camera
  w.target.height = 1.75;
  SimConfig c;
  c.width = 320, c.height = 240, c.noise = 0, c.camera_height = 1.1;
  w.robot_x = 0;
  Simulation sim(w, c);
  const SimFrame f = sim.frame();
  ASSERT_TRUE(f.truth.present);
  EXPECT_TRUE(f.state.people[0].visible);
  const Intrinsics& k = sim.intrinsics();
  // The person stands 5 - 0.1 m ahead of the camera: centred, head near 1.63 m, feet at 0.
  EXPECT_NEAR(f.truth.box.x + f.truth.box.width / 2, k.cx, 2.0);
  const double z = 4.9, head_v = k.cy + k.fy * (1.1 - 1.63) / (z - 0.1);
  EXPECT_NEAR(f.truth.center.x, k.cx, 2.0);
  EXPECT_NEAR(f.truth.center.y, head_v, 4.0);
  EXPECT_GT(f.truth.area, 20);
  const double feet_v = k.cy + k.fy * 1.1 / z;
  EXPECT_NEAR(f.truth.box.y + f.truth.box.height, feet_v, 4.0);
  // The face's pixels are skin-coloured (red above blue in BGR).
  const cv::Vec3b px = f.image.at<cv::Vec3b>(static_cast<int>(f.truth.center.y), static_cast<int>(f.truth.center.x));
  EXPECT_GT(px[2], px[0]);

  // Turned away by 180 degrees the robot sees nothing of them.
  World behind = w;
  behind.robot_theta = M_PI;
  Simulation sim2(behind, c);
  const SimFrame g = sim2.frame();
  EXPECT_FALSE(g.truth.present);
  EXPECT_FALSE(g.state.people[0].visible);
}

TEST(SimRender, PillarHidesThePerson) {
  World w = room(-9, -9, 1);
  w.occluders[0] = Occluder{Occluder::Shape::Cylinder, 1.5, 0, 0.8, 0.8, 2.6, 0, {90, 90, 90}};
  w.target.start_x = 4, w.target.start_y = 0;
  SimConfig c;
  c.width = 160, c.height = 120;
  Simulation sim(w, c);
  const SimFrame f = sim.frame();
  EXPECT_FALSE(f.truth.present);  // wholly behind it
  EXPECT_FALSE(f.state.people[0].visible);
  w.target.start_y = 1.2;         // beside it: seen
  Simulation sim2(w, c);
  const SimFrame g = sim2.frame();
  EXPECT_TRUE(g.truth.present);
  EXPECT_GT(g.truth.box.height, 30);
}

TEST(SimRender, LightChangesTheColours) {
  World w = room(-9, -9, 1);
  w.lighting = {{0, 0.8, 3200}, {10, 1.3, 6500}};
  SimConfig c;
  c.width = 160, c.height = 120, c.noise = 0;
  Simulation sim(w, c);
  const cv::Scalar warm = cv::mean(sim.frame().image);
  for (int i = 0; i < 150; ++i) sim.step();
  const cv::Scalar day = cv::mean(sim.frame().image);
  EXPECT_GT(day[0] + day[1] + day[2], 1.3 * (warm[0] + warm[1] + warm[2]));
  EXPECT_GT(warm[2] / warm[0], 1.2 * day[2] / day[0]);  // interior light is redder
}

TEST(SimSkin, FacesDrawnFromTheSkinSamples) {
  const std::string path = std::string(TETHER_SHARED_DATA) + "/skin/Skin_NonSkin.txt";
  const SkinPalette p = SkinPalette::from_file(path);
  EXPECT_EQ(p.size(), 50822u);  // the file's label-1 rows
  const auto a = p.face(1), a2 = p.face(1), b = p.face(2);
  ASSERT_EQ(a.size(), 8u);
  EXPECT_EQ(a, a2);  // seeded
  EXPECT_NE(a[0], b[0]);
  // Every colour of a face is one of the file's skin samples (B G R, label 1).
  std::ifstream in(path);
  std::set<std::array<float, 3>> skin;
  float bb, g, r, label;
  while (in >> bb >> g >> r >> label)
    if (label == 1) skin.insert({bb, g, r});
  for (const Bgr& c : a) EXPECT_TRUE(skin.count(c)) << c[0] << " " << c[1] << " " << c[2];

  const std::string bad = ::testing::TempDir() + "bad_skin.txt";
  std::ofstream(bad) << "81\t89\t129\t1\n81\t89\tred\t1\n";
  try {
    SkinPalette::from_file(bad);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad + ":2: expected 'B G R label'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(SkinPalette::from_file("no/skin.txt"), std::runtime_error);
}

TEST(SimRender, SameImageWhateverTheNumberOfThreads) {
  const World w = load_world(std::string(TETHER_SOURCE_DIR) + "/graphs/sim/worlds/occlusion.yaml");
  SimConfig c;
  c.width = 320, c.height = 240, c.stereo = true;
  Simulation sim(w, c);
  for (int i = 0; i < 180; ++i) sim.step();  // 12 s: the crossing person is in view
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const SimFrame one = sim.frame();
  cv::setNumThreads(4);
  const SimFrame four = sim.frame();
  cv::setNumThreads(threads);
  EXPECT_EQ(cv::norm(one.image, four.image, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(one.right, four.right, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(one.depth, four.depth, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(one.ids, four.ids, cv::NORM_INF), 0);
  EXPECT_TRUE(one.state.people[1].visible);
}

TEST(SimRender, AutoExposureFollowsTheLightWithItsLag) {
  World w = room(-9, -9, 1);
  w.lighting = {{0, 0.8, 3200}, {1, 1.3, 6500}};
  SimConfig c;
  c.width = 160, c.height = 120, c.noise = 0, c.auto_exposure_s = 1.0;
  Simulation sim(w, c);
  const cv::Scalar start = cv::mean(sim.frame().image);
  for (int i = 0; i < 22; ++i) sim.step();  // 1.5 s: the light has changed, the camera lags
  const cv::Scalar changing = cv::mean(sim.frame().image);
  for (int i = 0; i < 150; ++i) sim.step();  // 11.5 s: adapted
  const cv::Scalar adapted = cv::mean(sim.frame().image);
  // Adapted under either light, the channels keep their balance (unlike a fixed camera's).
  EXPECT_NEAR(adapted[2] / adapted[0], start[2] / start[0], 0.02 * start[2] / start[0]);
  // Meanwhile daylight showed blue-ish, and brighter.
  EXPECT_LT(changing[2] / changing[0], 0.9 * start[2] / start[0]);
  // 30% of the brightness change stays (exposure_compensation 0.7).
  const double b0 = start[0] + start[1] + start[2], b1 = adapted[0] + adapted[1] + adapted[2];
  EXPECT_GT(b1, 1.05 * b0);
  EXPECT_LT(b1, 1.3 * b0);
}

TEST(SimWorlds, CornersHideTheTargetFromARobotOnTheirPathBehind) {
  // A robot exactly on the target's path, 1.5 m of it behind, looking along the path: the
  // target goes out of its view round each of the two corners, and is seen again after.
  const World w = load_world(std::string(TETHER_SOURCE_DIR) + "/graphs/sim/worlds/corners.yaml");
  SimConfig c;
  c.width = 160, c.height = 120;
  Simulation sim(w, c);
  PersonMotion m(w.target);
  std::vector<PersonPose> trail;  // the target's poses every 10 ms
  for (double t = 0; t <= m.end_time(); t += 0.01) trail.push_back(m.at(t));
  std::vector<double> hidden;
  for (size_t k = 0; !sim.done(); ++k, sim.step()) {
    const PersonPose now = m.at(sim.time());
    if (now.done || now.walked < 2) continue;
    size_t j = 0;  // where the target was 1.5 m of path ago
    while (j + 1 < trail.size() && trail[j + 1].walked <= now.walked - 1.5) ++j;
    sim.base().place({trail[j].x, trail[j].y, trail[j].heading});
    if (!sim.frame().truth.present) hidden.push_back(sim.time());
  }
  ASSERT_FALSE(hidden.empty());
  // Two spells out of view: round the first corner (x 18) and round the second (y 13).
  const auto gap = std::adjacent_find(hidden.begin(), hidden.end(),
                                      [](double a, double b) { return b - a > 2.0; });
  ASSERT_NE(gap, hidden.end()) << "one spell only, from " << hidden.front();
  EXPECT_EQ(std::adjacent_find(gap + 1, hidden.end(), [](double a, double b) { return b - a > 2.0; }),
            hidden.end());
  std::cout << "out of view " << hidden.front() << "-" << *gap << " s and " << *(gap + 1) << "-"
            << hidden.back() << " s\n";
  EXPECT_GE(gap - hidden.begin() + 1, 3);   // at least 0.2 s each
  EXPECT_GE(hidden.end() - gap - 1, 3);
}
