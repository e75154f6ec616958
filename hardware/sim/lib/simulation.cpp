#include "simulation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "skin_palette.hpp"

namespace tether::sim {

CameraInfo camera_info(const Intrinsics& k, const std::string& frame_id) {
  CameraInfo c;
  c.width = k.width, c.height = k.height;
  c.fx = k.fx, c.fy = k.fy, c.cx = k.cx, c.cy = k.cy;
  c.frame_id = frame_id;
  return c;
}

Simulation::Simulation(World world, SimConfig config)
    : world_(std::move(world)),
      c_(std::move(config)),
      period_ns_(static_cast<int64_t>(std::llround(1e9 / c_.fps))),
      k_in_(Intrinsics::from_hfov(c_.width, c_.height, c_.hfov_deg)),
      base_(c_.base, c_.odom, {world_.robot_x, world_.robot_y, world_.robot_theta}),
      head_(c_.head) {
  motion_.emplace_back(world_.target);
  for (const Person& p : world_.others) motion_.emplace_back(p);
  const SkinPalette skin =
      c_.skin_file.empty() ? SkinPalette::builtin() : SkinPalette::from_file(c_.skin_file);
  std::vector<std::vector<Bgr>> faces;
  for (size_t i = 0; i < motion_.size(); ++i) faces.push_back(skin.face(c_.seed * 1000003 + i));
  renderer_ = std::make_unique<Renderer>(world_, k_in_, std::move(faces));
  if (c_.auto_exposure_s > 0) camera_gain_ = adapted_gain(0);  // adapted at the start
  for (const Wall& w : world_.walls)
    for (size_t i = 0; i + 1 < w.points.size() + (w.closed ? 1 : 0); ++i) {
      const auto& a = w.points[i];
      const auto& b = w.points[(i + 1) % w.points.size()];
      obstacles_.push_back({a[0], a[1], b[0], b[1]});
    }
  for (const Occluder& o : world_.occluders) {
    if (o.shape == Occluder::Shape::Cylinder) {
      obstacles_.push_back({o.x, o.y, o.x, o.y, std::max(o.width, o.depth) / 2});
      continue;
    }
    const double c = std::cos(o.yaw), s = std::sin(o.yaw), hw = o.width / 2, hd = o.depth / 2;
    double px[4], py[4];
    for (int i = 0; i < 4; ++i) {
      const double lx = (i == 1 || i == 2) ? hw : -hw, ly = i >= 2 ? hd : -hd;
      px[i] = o.x + c * lx - s * ly, py[i] = o.y + s * lx + c * ly;
    }
    for (int i = 0; i < 4; ++i)
      obstacles_.push_back({px[i], py[i], px[(i + 1) % 4], py[(i + 1) % 4]});
  }
}

// The base cannot drive through walls or occluders: pushed back out to its radius (it slides
// along them). A frame's motion (under 0.1 m) is far less than the radius, so it cannot tunnel.
void Simulation::collide() {
  bumped_ = false;
  if (c_.robot_radius <= 0) return;
  double x = base_.pose().x, y = base_.pose().y;
  for (int pass = 0; pass < 2; ++pass)  // a corner pushes from two sides
    for (const Obstacle& o : obstacles_) {
      double qx = o.x0, qy = o.y0, r = c_.robot_radius;
      if (o.radius > 0) {
        r += o.radius;
      } else {
        const double ex = o.x1 - o.x0, ey = o.y1 - o.y0, L2 = ex * ex + ey * ey;
        const double u = L2 > 0 ? std::clamp(((x - o.x0) * ex + (y - o.y0) * ey) / L2, 0.0, 1.0) : 0;
        qx = o.x0 + u * ex, qy = o.y0 + u * ey;
      }
      const double dx = x - qx, dy = y - qy, d = std::hypot(dx, dy);
      if (d >= r || d < 1e-12) continue;
      x = qx + dx / d * r, y = qy + dy / d * r;
      bumped_ = true;
    }
  if (bumped_) base_.place(x, y);
}

double Simulation::time() const { return static_cast<double>(k_ * period_ns_) * 1e-9; }

double Simulation::end_time() const {
  return c_.duration_s > 0 ? c_.duration_s : motion_[0].end_time() + c_.tail_s;
}

void Simulation::command_base(double linear, double angular) {
  base_.command(time(), linear, angular);
}

void Simulation::command_head(double pan, double tilt, bool rates) {
  head_.command(time(), pan, tilt, rates);
}

// The gains the camera settles at under the light at t: channels balanced, and a share of the
// light's brightness undone.
std::array<double, 3> Simulation::adapted_gain(double t) const {
  const auto g = light_gains(light_at(world_, t));
  const double mean = (g[0] + g[1] + g[2]) / 3;
  const double exposure = std::pow(mean, -c_.exposure_compensation);
  return {mean / g[0] * exposure, mean / g[1] * exposure, mean / g[2] * exposure};
}

void Simulation::step() {
  ++k_;
  if (c_.auto_exposure_s > 0) {  // first-order lag towards the adapted gains, per frame
    const auto target = adapted_gain(time());
    const double a = 1 - std::exp(-1.0 / (c_.fps * c_.auto_exposure_s));
    for (int i = 0; i < 3; ++i) camera_gain_[i] += a * (target[i] - camera_gain_[i]);
  }
  base_.advance(time());
  collide();
  head_.advance(time());
}

std::vector<ScenePerson> Simulation::people_at(double t) const {
  std::vector<ScenePerson> out;
  out.push_back({&world_.target, motion_[0].at(t)});
  for (size_t i = 0; i < world_.others.size(); ++i) out.push_back({&world_.others[i], motion_[i + 1].at(t)});
  return out;
}

CameraPose Simulation::camera_pose() const {
  const Pose2& p = base_.pose();
  CameraPose cam;
  cam.x = p.x + c_.camera_forward * std::cos(p.theta);
  cam.y = p.y + c_.camera_forward * std::sin(p.theta);
  cam.z = c_.camera_height;
  cam.yaw = p.theta + head_.pan();
  cam.tilt = head_.tilt();
  return cam;
}

SimFrame Simulation::frame() const {
  SimFrame f;
  f.index = k_;
  f.t = time();
  const std::vector<ScenePerson> people = people_at(f.t);
  const CameraPose cam = camera_pose();
  const LightKey light = light_at(world_, f.t);
  RenderOptions opt;
  opt.noise = c_.noise;
  opt.camera_gain = camera_gain_;
  opt.noise_seed = c_.seed * 0x9E3779B97F4A7C15ULL + static_cast<uint64_t>(k_) * 2;
  renderer_->render(cam, people, light, opt, &f.image, &f.depth, &f.ids);
  if (c_.stereo) {
    opt.noise_seed += 1;
    renderer_->render(cam.shifted_right(c_.baseline), people, light, opt, &f.right, nullptr, nullptr);
  }

  // Truth from the pixel ids: who is visible, the target's box, face centre and area.
  const size_t n = people.size();
  std::vector<int64_t> count(n, 0);
  int x0 = f.ids.cols, y0 = f.ids.rows, x1 = -1, y1 = -1;
  double fx = 0, fy = 0;
  int64_t face = 0;
  for (int v = 0; v < f.ids.rows; ++v) {
    const uchar* row = f.ids.ptr<uchar>(v);
    for (int u = 0; u < f.ids.cols; ++u) {
      const int id = row[u];
      if (id == 0) continue;
      const size_t p = static_cast<size_t>((id - 1) / 4);
      if (p < n) ++count[p];
      if (p != 0) continue;
      x0 = std::min(x0, u), x1 = std::max(x1, u), y0 = std::min(y0, v), y1 = std::max(y1, v);
      if ((id - 1) % 4 == kSkin) fx += u, fy += v, ++face;
    }
  }
  f.truth.frame = static_cast<int>(k_ + 1);
  f.truth.present = count[0] > 0;
  if (f.truth.present) {
    f.truth.box = cv::Rect2d(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
    f.truth.area = static_cast<double>(face);
    if (face > 0) {
      f.truth.center = {fx / face, fy / face};
    } else {  // face hidden: where the head's centre projects
      double cx, cy, cz;
      const PersonPose& tp = people[0].pose;
      cam.to_camera(tp.x, tp.y, world_.target.height - 0.12 * world_.target.height / 1.75, &cx, &cy, &cz);
      f.truth.center = cz > 0.05 ? cv::Point2d(k_in_.fx * cx / cz + k_in_.cx, k_in_.fy * cy / cz + k_in_.cy)
                                 : cv::Point2d(-1, -1);
    }
  }

  f.odom.x = base_.odom().x, f.odom.y = base_.odom().y, f.odom.theta = base_.odom().theta;
  f.odom.linear = base_.odom_linear(), f.odom.angular = base_.odom_angular();
  f.head.pan = head_.measured_pan(), f.head.tilt = head_.measured_tilt();
  f.head.pan_rate = head_.pan_rate(), f.head.tilt_rate = head_.tilt_rate();
  f.head.rates = false;

  SimState& s = f.state;
  s.t_s = f.t;
  s.robot_x = base_.pose().x, s.robot_y = base_.pose().y, s.robot_theta = base_.pose().theta;
  s.robot_linear = base_.linear(), s.robot_angular = base_.angular();
  s.robot_bumped = bumped_;
  s.head_pan = head_.pan(), s.head_tilt = head_.tilt();
  for (size_t i = 0; i < n; ++i) {
    SimPerson sp;
    sp.x = people[i].pose.x, sp.y = people[i].pose.y;
    sp.heading = people[i].pose.heading, sp.speed = people[i].pose.speed;
    sp.visible = count[i] > 0;
    sp.target = i == 0;
    s.people.push_back(sp);
  }
  s.target_walked_m = people[0].pose.walked;
  s.target_done = people[0].pose.done;
  s.scenario = world_.name;
  return f;
}

}  // namespace tether::sim
