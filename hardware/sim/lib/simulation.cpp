#include "simulation.hpp"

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

void Simulation::step() {
  ++k_;
  base_.advance(time());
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
