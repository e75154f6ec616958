#include "renderer.hpp"

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace tether::sim {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kFalloff = 0.012f;
constexpr int kNoiseRows = 67, kNoisePad = 256;  // camera noise table: rows, spare columns
constexpr double kNoiseStd = 73.6116;              // of uniform integers -127..127
constexpr float kInvPow2[8] = {1.f, 0.5f, 0.25f, 0.125f, 0.0625f, 0.03125f, 0.015625f, 0.0078125f};  // light falls off mildly with distance: 1 / (1 + k t)

// White balance fixed at 5000 K: warmer light looks yellow, daylight blue (Helland's fit of
// the Planckian locus in RGB).
std::array<float, 3> temperature_rgb(double kelvin) {
  const double T = kelvin / 100;
  const double r = T <= 66 ? 255 : 329.698727446 * std::pow(T - 60, -0.1332047592);
  const double g = T <= 66 ? 99.4708025861 * std::log(T) - 161.1195681661
                           : 288.1221695283 * std::pow(T - 60, -0.0755148492);
  const double b = T >= 66 ? 255 : T <= 19 ? 0 : 138.5177312231 * std::log(T - 10) - 305.0447927307;
  auto c = [](double v) { return static_cast<float>(std::clamp(v, 0.0, 255.0)); };
  return {c(b), c(g), c(r)};  // B G R
}

inline int ifloor(float v) {  // std::floor is a libm call without SSE4.1
  const int i = static_cast<int>(v);
  return i - (v < static_cast<float>(i));
}

inline uint64_t mix(uint64_t z) {  // splitmix64's finaliser
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

struct Rect {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // inclusive
};

// Projected bounding rectangle of world points; whole image when some are behind the camera.
Rect project(const CameraPose& cam, const Intrinsics& k, const double (*p)[3], int n) {
  Rect r{k.width, k.height, -1, -1};
  int behind = 0;
  for (int i = 0; i < n; ++i) {
    double x, y, z;
    cam.to_camera(p[i][0], p[i][1], p[i][2], &x, &y, &z);
    if (z < 0.05) {
      ++behind;
      continue;
    }
    const double u = k.fx * x / z + k.cx, v = k.fy * y / z + k.cy;
    r.x0 = std::min(r.x0, static_cast<int>(std::floor(u)) - 1);
    r.x1 = std::max(r.x1, static_cast<int>(std::ceil(u)) + 1);
    r.y0 = std::min(r.y0, static_cast<int>(std::floor(v)) - 1);
    r.y1 = std::max(r.y1, static_cast<int>(std::ceil(v)) + 1);
  }
  if (behind == n) return Rect{};
  if (behind > 0) return Rect{0, 0, k.width - 1, k.height - 1};
  r.x0 = std::max(r.x0, 0), r.y0 = std::max(r.y0, 0);
  r.x1 = std::min(r.x1, k.width - 1), r.y1 = std::min(r.y1, k.height - 1);
  return r;
}

// A solid in unit space (sphere, cube or cylinder) seen through M: unit = M (world - c).
struct Solid {
  enum Kind { Sphere, Cube, Cylinder } kind;
  float M[9];
  double c[3];
  float o[3];           // camera origin in unit space
  float mr[3];          // M r (the column direction)
  std::vector<float> mrow;  // per row: M (f + yc dn), 3 floats
  Rect rect;
  int person = -1, part = 0;  // people's ellipsoids; -1: an occluder
  float albedo[3] = {0, 0, 0};
};

// Rotation about z by yaw, then about the local y axis by pitch (positive tips +x down);
// local axes scaled by s: M = S^-1 R^T.
void make_M(double yaw, double pitch, const double s[3], float M[9]) {
  const double cy = std::cos(yaw), sy = std::sin(yaw), cp = std::cos(pitch), sp = std::sin(pitch);
  // R = Rz(yaw) Ry(pitch); columns: local x, y, z in world.
  const double R[3][3] = {{cy * cp, -sy, cy * sp}, {sy * cp, cy, sy * sp}, {-sp, 0, cp}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) M[3 * i + j] = static_cast<float>(R[j][i] / s[i]);
}

void local_box_corners(double yaw, double pitch, const double s[3], const double c[3],
                       double out[8][3]) {
  const double cy = std::cos(yaw), sy = std::sin(yaw), cp = std::cos(pitch), sp = std::sin(pitch);
  const double R[3][3] = {{cy * cp, -sy, cy * sp}, {sy * cp, cy, sy * sp}, {-sp, 0, cp}};
  for (int i = 0; i < 8; ++i) {
    const double l[3] = {(i & 1 ? 1 : -1) * s[0], (i & 2 ? 1 : -1) * s[1], (i & 4 ? 1 : -1) * s[2]};
    for (int j = 0; j < 3; ++j) out[i][j] = c[j] + R[j][0] * l[0] + R[j][1] * l[1] + R[j][2] * l[2];
  }
}

}  // namespace

std::array<double, 3> light_gains(const LightKey& light) {
  const auto tg = temperature_rgb(light.colour_temp_k), t5 = temperature_rgb(5000);
  return {light.brightness * tg[0] / t5[0], light.brightness * tg[1] / t5[1],
          light.brightness * tg[2] / t5[2]};
}

Intrinsics Intrinsics::from_hfov(int width, int height, double hfov_deg) {
  Intrinsics k;
  k.width = width, k.height = height;
  k.fx = k.fy = width / 2.0 / std::tan(hfov_deg * M_PI / 360);
  k.cx = (width - 1) / 2.0, k.cy = (height - 1) / 2.0;
  return k;
}

CameraPose CameraPose::shifted_right(double right) const {
  CameraPose c = *this;
  c.x += right * std::sin(yaw);
  c.y -= right * std::cos(yaw);
  return c;
}

void CameraPose::to_camera(double wx, double wy, double wz, double* cx, double* cy,
                           double* cz) const {
  const double dx = wx - x, dy = wy - y, dz = wz - z;
  const double cp = std::cos(yaw), sp = std::sin(yaw), ct = std::cos(tilt), st = std::sin(tilt);
  *cx = dx * sp - dy * cp;                             // r = (sin yaw, -cos yaw, 0)
  *cy = dx * cp * st + dy * sp * st - dz * ct;         // down
  *cz = dx * cp * ct + dy * sp * ct + dz * st;         // forward
}

Renderer::Renderer(const World& w, const Intrinsics& k, std::vector<std::vector<Bgr>> faces)
    : w_(w), k_(k), faces_(std::move(faces)), wall_(make_wall_texture(w)),
      floor_(make_floor_texture(w)) {
  uint64_t h = static_cast<uint64_t>(w.textures.seed) + 1;
  const float L[2] = {std::cos(0.5f), std::sin(0.5f)};
  for (const Wall& wall : w.walls) {
    h = mix(h);
    double s = static_cast<double>(h % 1024);  // each wall starts somewhere else in the texture
    const size_t n = wall.points.size();
    for (size_t i = 0; i + 1 < n + (wall.closed ? 1 : 0); ++i) {
      const auto& a = wall.points[i];
      const auto& b = wall.points[(i + 1) % n];
      Segment g;
      g.x0 = static_cast<float>(a[0]), g.y0 = static_cast<float>(a[1]);
      g.ex = static_cast<float>(b[0] - a[0]), g.ey = static_cast<float>(b[1] - a[1]);
      const float len = std::hypot(g.ex, g.ey);
      g.s0 = static_cast<float>(s);
      g.s_len = static_cast<float>(len * wall_.texels_per_m);
      g.len = len;
      g.shade = 0.75f + 0.25f * std::abs((-g.ey * L[0] + g.ex * L[1]) / len);
      segs_.push_back(g);
      s += len * wall_.texels_per_m;
    }
  }
  // Uniform integers in [-127, 127] (std 73.6), from a fixed hash: the same table every run.
  noise_stride_ = 3 * k.width + kNoisePad;
  noise_.resize(static_cast<size_t>(kNoiseRows) * noise_stride_);
  for (size_t i = 0; i < noise_.size(); ++i)
    noise_[i] = static_cast<int8_t>(static_cast<int>(mix(i + 0x9E3779B97F4A7C15ULL) % 255) - 127);
  xc_.resize(k.width);
  yc_.resize(k.height);
  for (int u = 0; u < k.width; ++u) xc_[u] = static_cast<float>((u - k.cx) / k.fx);
  for (int v = 0; v < k.height; ++v) yc_[v] = static_cast<float>((v - k.cy) / k.fy);
}

void Renderer::render(const CameraPose& cam, const std::vector<ScenePerson>& people,
                      const LightKey& light, const RenderOptions& opt, cv::Mat* bgr,
                      cv::Mat* depth, cv::Mat* ids) const {
  const int W = k_.width, H = k_.height;
  bgr->create(H, W, CV_8UC3);
  if (depth) depth->create(H, W, CV_32FC1);
  if (ids) ids->create(H, W, CV_8UC1);

  // Camera basis (world): right r, down dn, forward f.
  const double cp = std::cos(cam.yaw), sp = std::sin(cam.yaw), ct = std::cos(cam.tilt),
               st = std::sin(cam.tilt);
  const float r[3] = {float(sp), float(-cp), 0};
  const float dn[3] = {float(cp * st), float(sp * st), float(-ct)};
  const float f[3] = {float(cp * ct), float(sp * ct), float(st)};
  const float o[3] = {float(cam.x), float(cam.y), float(cam.z)};

  // Angular table of the walls: for a ray whose horizontal direction is f_h + q r_h, the wall
  // segment it meets first, at q on a fine grid; a pixel tests the segments of its bin's edges.
  const float den_top = float(ct + yc_.front() * st), den_bot = float(ct + yc_.back() * st);
  const float den_min = std::max(0.02f, std::min(den_top, den_bot));
  const float q0 = xc_.front() / den_min, q1 = xc_.back() / den_min;
  const int bins = 4 * W;
  const float dq = (q1 - q0) / bins, inv_dq = 1 / dq;
  std::vector<int> table(bins + 1);
  std::vector<float> wx(segs_.size()), wy(segs_.size());
  for (size_t i = 0; i < segs_.size(); ++i) wx[i] = segs_[i].x0 - o[0], wy[i] = segs_[i].y0 - o[1];
  auto wall_hit = [&](int i, float dx, float dy, float* t, float* s) {
    const Segment& g = segs_[i];
    const float den = dx * g.ey - dy * g.ex;
    if (den == 0) return false;
    const float inv = 1 / den;
    *t = (wx[i] * g.ey - wy[i] * g.ex) * inv;
    *s = (wx[i] * dy - wy[i] * dx) * inv;
    return *t > 0 && *s >= 0 && *s <= 1;
  };
  for (int b = 0; b <= bins; ++b) {
    const float q = q0 + b * dq;
    const float dx = float(cp) + q * r[0], dy = float(sp) + q * r[1];
    float best = kInf;
    table[b] = -1;
    for (size_t i = 0; i < segs_.size(); ++i) {
      float t, s;
      if (wall_hit(static_cast<int>(i), dx, dy, &t, &s) && t < best) best = t, table[b] = static_cast<int>(i);
    }
  }

  // Solids: occluders, and each person's body as ellipsoids.
  std::vector<Solid> solids;
  auto add_solid = [&](Solid::Kind kind, double yaw, double pitch, const double s[3],
                       const double c[3], int person, int part, const float albedo[3]) {
    Solid so;
    so.kind = kind;
    make_M(yaw, pitch, s, so.M);
    double corners[8][3];
    local_box_corners(yaw, pitch, s, c, corners);
    so.rect = project(cam, k_, corners, 8);
    if (so.rect.x1 < so.rect.x0 || so.rect.y1 < so.rect.y0) return;
    for (int j = 0; j < 3; ++j) so.c[j] = c[j];
    const double oc[3] = {cam.x - c[0], cam.y - c[1], cam.z - c[2]};
    for (int i = 0; i < 3; ++i) {
      so.o[i] = float(so.M[3 * i] * oc[0] + so.M[3 * i + 1] * oc[1] + so.M[3 * i + 2] * oc[2]);
      so.mr[i] = so.M[3 * i] * r[0] + so.M[3 * i + 1] * r[1] + so.M[3 * i + 2] * r[2];
    }
    so.person = person, so.part = part;
    std::copy(albedo, albedo + 3, so.albedo);
    solids.push_back(std::move(so));
  };
  for (const Occluder& oc : w_.occluders) {
    const double s[3] = {oc.width / 2, oc.depth / 2, oc.height / 2}, c[3] = {oc.x, oc.y, oc.height / 2};
    const float a[3] = {float(oc.rgb[2]), float(oc.rgb[1]), float(oc.rgb[0])};
    add_solid(oc.shape == Occluder::Shape::Box ? Solid::Cube : Solid::Cylinder, oc.yaw, 0, s, c, -1, 0, a);
  }
  for (size_t p = 0; p < people.size(); ++p) {
    const Person& look = *people[p].look;
    const PersonPose& ps = people[p].pose;
    const double k = look.height / 1.75, h = ps.heading, ch = std::cos(h), sh = std::sin(h);
    const float shirt[3] = {float(look.shirt[2]), float(look.shirt[1]), float(look.shirt[0])};
    const float trousers[3] = {float(look.trousers[2]), float(look.trousers[1]), float(look.trousers[0])};
    const float none[3] = {0, 0, 0};
    auto at = [&](double fwd, double left, double z, double out[3]) {
      out[0] = ps.x + fwd * ch - left * sh;
      out[1] = ps.y + fwd * sh + left * ch;
      out[2] = z;
    };
    const int id = static_cast<int>(p);
    double c[3];
    const double head[3] = {0.10 * k, 0.085 * k, 0.12 * k};
    at(0, 0, look.height - 0.12 * k, c);
    add_solid(Solid::Sphere, h, 0, head, c, id, kSkin, none);
    const double torso[3] = {0.13 * k, 0.21 * k, 0.33 * k};
    at(0, 0, 1.22 * k, c);
    add_solid(Solid::Sphere, h, 0, torso, c, id, kShirt, shirt);
    const double hips[3] = {0.12 * k, 0.18 * k, 0.13 * k};
    at(0, 0, 0.92 * k, c);
    add_solid(Solid::Sphere, h, 0, hips, c, id, kTrousers, trousers);
    // Legs and arms swing with the gait, by more the faster the person walks.
    const double A = 0.35 * std::min(1.0, ps.speed / 1.2), swing = A * std::sin(ps.gait);
    for (int side = -1; side <= 1; side += 2) {
      const double phi = side * swing, leg[3] = {0.075 * k, 0.075 * k, 0.45 * k};
      const double hip_z = 0.88 * k, half = 0.44 * k;
      at(half * std::sin(phi), side * 0.09 * k, hip_z - half * std::cos(phi), c);
      add_solid(Solid::Sphere, h, -phi, leg, c, id, kTrousers, trousers);
      const double psi = -0.6 * phi, arm[3] = {0.05 * k, 0.05 * k, 0.30 * k};
      const double sh_z = 1.45 * k, ah = 0.29 * k;
      at(ah * std::sin(psi), side * 0.235 * k, sh_z - ah * std::cos(psi), c);
      add_solid(Solid::Sphere, h, -psi, arm, c, id, kShirt, shirt);
    }
  }
  for (Solid& so : solids) {
    so.mrow.resize(3 * H);
    for (int v = so.rect.y0; v <= so.rect.y1; ++v) {
      const float d[3] = {f[0] + yc_[v] * dn[0], f[1] + yc_[v] * dn[1], f[2] + yc_[v] * dn[2]};
      for (int i = 0; i < 3; ++i)
        so.mrow[3 * v + i] = so.M[3 * i] * d[0] + so.M[3 * i + 1] * d[1] + so.M[3 * i + 2] * d[2];
    }
  }

  const auto lg = light_gains(light);
  const float gain[3] = {float(lg[0] * opt.camera_gain[0]), float(lg[1] * opt.camera_gain[1]),
                         float(lg[2] * opt.camera_gain[2])};
  const float ceil_z = float(w_.ceiling);
  const float ceil_rgb[3] = {float(w_.textures.ceiling[2]), float(w_.textures.ceiling[1]),
                             float(w_.textures.ceiling[0])};
  const float wall_k = float(wall_.texels_per_m), floor_k = float(floor_.texels_per_m);
  // Camera noise: rows of the seeded table, at a place of it drawn per frame.
  const float noise_scale = float(opt.noise / kNoiseStd);
  const uint64_t nh = mix(opt.noise_seed + 0x632BE59BD9B4E019ULL);
  const int noise_v = static_cast<int>(nh % kNoiseRows), noise_u = static_cast<int>((nh >> 32) % kNoisePad);
  const int wall_levels = static_cast<int>(wall_.levels.size()),
            floor_levels = static_cast<int>(floor_.levels.size());
  const float fx = float(k_.fx);
  const float wall_k2 = wall_k * wall_k / (fx * fx);

  cv::parallel_for_(cv::Range(0, H), [&](const cv::Range& rows) {
    std::vector<const Solid*> active;
    for (int v = rows.start; v < rows.end; ++v) {
      uchar* out = bgr->ptr<uchar>(v);
      float* dep = depth ? depth->ptr<float>(v) : nullptr;
      uchar* idr = ids ? ids->ptr<uchar>(v) : nullptr;
      const float yc = yc_[v];
      const float rv[3] = {f[0] + yc * dn[0], f[1] + yc * dn[1], f[2] + yc * dn[2]};
      const float inv_den = 1 / std::max(1e-6f, float(ct) + yc * float(st));
      // Floor and ceiling: the ray's z does not change along a row.
      float t_plane = kInf;
      bool floor_row = false;
      if (rv[2] < -1e-6f) t_plane = -o[2] / rv[2], floor_row = true;
      else if (rv[2] > 1e-6f) t_plane = (ceil_z - o[2]) / rv[2];
      active.clear();
      int ax0 = W, ax1 = -1;  // the columns any of them covers in this row
      for (const Solid& so : solids)
        if (v >= so.rect.y0 && v <= so.rect.y1) {
          active.push_back(&so);
          ax0 = std::min(ax0, so.rect.x0), ax1 = std::max(ax1, so.rect.x1);
        }
      const int8_t* noise_row =
          noise_scale > 0 ? noise_.data() + ((v + noise_v) % kNoiseRows) * noise_stride_ + noise_u
                          : nullptr;
      float hn[3] = {0, 0, 0}, hd[3] = {0, 0, 0};  // normal and direction of a solid's hit
      for (int u = 0; u < W; ++u) {
        const float xc = xc_[u];
        const float dx = rv[0] + xc * r[0], dy = rv[1] + xc * r[1];
        float t = t_plane;
        int kind = floor_row ? 1 : 2;  // 0 none, 1 floor, 2 ceiling, 3 wall, 4 solid
        int seg = -1;
        float ws = 0;
        const float qb = (xc * inv_den - q0) * inv_dq;
        float tw, sw;
        if (qb >= 0 && qb < bins) {
          const int b = static_cast<int>(qb), c0 = table[b], c1 = table[b + 1];
          if (c0 >= 0 && wall_hit(c0, dx, dy, &tw, &sw) && tw < t) t = tw, seg = c0, ws = sw;
          if (c1 >= 0 && c1 != c0 && wall_hit(c1, dx, dy, &tw, &sw) && tw < t) t = tw, seg = c1, ws = sw;
        } else {
          for (int i = 0; i < static_cast<int>(segs_.size()); ++i)
            if (wall_hit(i, dx, dy, &tw, &sw) && tw < t) t = tw, seg = i, ws = sw;
        }
        if (seg >= 0) kind = 3;
        if (t == kInf) kind = 0;
        const Solid* hit = nullptr;
        const bool near_solid = u >= ax0 && u <= ax1;
        for (size_t i = 0; near_solid && i < active.size(); ++i) {
          const Solid* so = active[i];
          if (u < so->rect.x0 || u > so->rect.x1) continue;
          const float* mr = so->mrow.data() + 3 * v;
          const float d[3] = {mr[0] + xc * so->mr[0], mr[1] + xc * so->mr[1], mr[2] + xc * so->mr[2]};
          const float* oo = so->o;
          float th = kInf, n[3] = {0, 0, 0};
          if (so->kind == Solid::Sphere) {
            const float a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            const float b = oo[0] * d[0] + oo[1] * d[1] + oo[2] * d[2];
            const float c = oo[0] * oo[0] + oo[1] * oo[1] + oo[2] * oo[2] - 1;
            const float disc = b * b - a * c;
            if (disc <= 0) continue;
            th = (-b - std::sqrt(disc)) / a;
            for (int i = 0; i < 3; ++i) n[i] = oo[i] + th * d[i];
          } else if (so->kind == Solid::Cube) {
            float tmin = 0, tmax = kInf;
            int axis = -1;
            for (int i = 0; i < 3; ++i) {
              if (d[i] == 0) {
                if (oo[i] < -1 || oo[i] > 1) tmin = kInf;
                continue;
              }
              const float inv = 1 / d[i];
              float ta = (-1 - oo[i]) * inv, tb = (1 - oo[i]) * inv;
              if (ta > tb) std::swap(ta, tb);
              if (ta > tmin) tmin = ta, axis = i;
              tmax = std::min(tmax, tb);
            }
            if (axis < 0 || tmin > tmax) continue;
            th = tmin;
            n[axis] = d[axis] > 0 ? -1.f : 1.f;
          } else {
            const float a = d[0] * d[0] + d[1] * d[1];
            const float b = oo[0] * d[0] + oo[1] * d[1];
            const float c = oo[0] * oo[0] + oo[1] * oo[1] - 1;
            const float disc = b * b - a * c;
            if (a > 0 && disc > 0) {
              const float tc = (-b - std::sqrt(disc)) / a, z = oo[2] + tc * d[2];
              if (tc > 0 && z >= -1 && z <= 1) th = tc, n[0] = oo[0] + tc * d[0], n[1] = oo[1] + tc * d[1];
            }
            if (d[2] < 0) {  // the top
              const float tt = (1 - oo[2]) / d[2], x = oo[0] + tt * d[0], y = oo[1] + tt * d[1];
              if (tt > 0 && x * x + y * y <= 1 && tt < th) th = tt, n[0] = 0, n[1] = 0, n[2] = 1;
            }
          }
          if (th > 0 && th < t) {
            t = th, hit = so, kind = 4;
            std::copy(n, n + 3, hn);
            std::copy(d, d + 3, hd);
          }
        }

        float col[3] = {40, 40, 40}, shade = 1;
        int id = 0;
        if (kind == 1 || kind == 2) {
          const float x = o[0] + t * dx, y = o[1] + t * dy;
          if (kind == 1) {
            const float tpp = 1.5f * t * floor_k / fx;
            const int ip = static_cast<int>(tpp);
            const int lvl = std::min(floor_levels - 1, ip > 0 ? 31 - __builtin_clz(ip) : 0);
            const cv::Mat& tex = floor_.levels[lvl];
            const float kk = floor_k * kInvPow2[lvl];
            const int tu = ifloor(x * kk) & (tex.cols - 1);
            const int tv = ifloor(y * kk) & (tex.rows - 1);
            const uchar* p = tex.ptr<uchar>(tv) + 3 * tu;
            col[0] = p[0], col[1] = p[1], col[2] = p[2];
          } else {
            const float px = x * (1 / 2.4f) - ifloor(x * (1 / 2.4f)), py = y * (1 / 1.2f) - ifloor(y * (1 / 1.2f));
            const float lit = (px < 0.25f && py < 0.5f) ? 1.25f : 1.0f;
            for (int c = 0; c < 3; ++c) col[c] = ceil_rgb[c] * lit;
          }
        } else if (kind == 3) {
          const Segment& g = segs_[seg];
          const float z = o[2] + t * rv[2];
          // Footprint of the pixel on the wall, longer at grazing angles (geometric mean of
          // the two axes): level = log2(t k / (fx sqrt(cos i))), from its 4th power.
          const float cross = dx * g.ey - dy * g.ex;
          const float cos2 = std::max(0.0025f, cross * cross / ((dx * dx + dy * dy) * g.len * g.len));
          const float a = t * t * wall_k2;
          const int ip = static_cast<int>(std::min(1e9f, a * a / cos2));
          const int lvl = std::min(wall_levels - 1, ip > 0 ? (31 - __builtin_clz(ip)) / 4 : 0);
          const cv::Mat& tex = wall_.levels[lvl];
          const float kk = wall_k * kInvPow2[lvl];
          const int tu = static_cast<int>((g.s0 + ws * g.s_len) * kInvPow2[lvl]) & (tex.cols - 1);
          const int tv = std::clamp(static_cast<int>((ceil_z - z) * kk), 0, tex.rows - 1);
          const uchar* p = tex.ptr<uchar>(tv) + 3 * tu;
          col[0] = p[0], col[1] = p[1], col[2] = p[2];
          shade = g.shade;
        } else if (kind == 4) {
          const float a = hd[0] * hd[0] + hd[1] * hd[1] + hd[2] * hd[2];
          const float nn = std::sqrt(hn[0] * hn[0] + hn[1] * hn[1] + hn[2] * hn[2]) + 1e-6f;
          const float facing = -(hn[0] * hd[0] + hn[1] * hd[1] + hn[2] * hd[2]) / (nn * std::sqrt(a));
          shade = 0.55f + 0.45f * std::max(0.f, facing);
          if (hit->person < 0) {
            std::copy(hit->albedo, hit->albedo + 3, col);
            shade = hn[2] > 0.5f ? 1.0f : (hn[0] != 0 ? 0.85f : 0.7f);
          } else if (hit->part == kSkin) {
            // Head: hair on top (and at the back, when asked), eyes and mouth in front.
            const Person& look = *people[hit->person].look;
            const float nx = hn[0], ny = hn[1], nz = hn[2];
            if (nz > 0.45f || (look.hair_back && nx < -0.15f && nz > -0.5f)) {
              col[0] = float(look.hair[2]), col[1] = float(look.hair[1]), col[2] = float(look.hair[0]);
              id = 1 + 4 * hit->person + kHair;
            } else {
              const auto& pal = faces_[hit->person];
              const int idx = (static_cast<int>((ny + 1) * 2.5f) + 3 * static_cast<int>((nz + 1) * 2.5f)) %
                              static_cast<int>(pal.size());
              std::copy(pal[idx].begin(), pal[idx].end(), col);
              if (nx > 0.75f && std::abs(ny) > 0.22f && std::abs(ny) < 0.5f && nz > 0.05f && nz < 0.25f)
                col[0] = 50, col[1] = 40, col[2] = 40;  // eyes
              else if (nx > 0.8f && std::abs(ny) < 0.25f && nz > -0.5f && nz < -0.38f)
                col[0] *= 0.7f, col[1] *= 0.6f;  // mouth
              id = 1 + 4 * hit->person + kSkin;
            }
          } else {
            std::copy(hit->albedo, hit->albedo + 3, col);
            id = 1 + 4 * hit->person + hit->part;
          }
        }
        const float light_f = kind == 0 ? 1.f : shade / (1 + kFalloff * t);
        for (int c = 0; c < 3; ++c) {
          float val = col[c] * light_f * gain[c];
          if (noise_row) val += noise_scale * float(noise_row[3 * u + c]);
          out[3 * u + c] = cv::saturate_cast<uchar>(val);
        }
        if (dep) dep[u] = kind == 0 ? 0.f : t;
        if (idr) idr[u] = static_cast<uchar>(id);
      }
    }
  }, std::max(1, H / 16));
}

}  // namespace tether::sim
