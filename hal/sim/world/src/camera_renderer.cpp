#include "zeus/sim_world/camera_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "splitmix.hpp"

namespace zeus::sim_world {
namespace {

constexpr double kNear = 0.05;
constexpr int kEdgeSteps = 8;  // each polygon edge is bent by the distortion: sample it
constexpr double kGroundTile = 4.0;
constexpr double kGroundReach = 80.0;
const cv::Scalar kSky{235, 206, 170};

using Polygon = std::vector<Vec3>;
struct Painted {
  Polygon polygon;  // world frame
  cv::Scalar colour;
};
struct Object {
  double depth = 0;  // for far-to-near order
  std::vector<Painted> faces;
};

cv::Scalar shaded(const Material& m, Vec3 normal) {
  // A fixed sun high in the south-east, plus ambient light, so faces of a box differ.
  const Vec3 sun{0.4, -0.5, 0.77};
  const double light = 0.55 + 0.45 * std::max(0.0, dot(normal, sun));
  return {m.bgr[0] * light, m.bgr[1] * light, m.bgr[2] * light};
}
cv::Scalar flat(const Material& m) {
  return {double(m.bgr[0]), double(m.bgr[1]), double(m.bgr[2])};
}

// Sutherland-Hodgman against the plane n . p + c >= 0.
Polygon clip(const Polygon& in, Vec3 n, double c) {
  Polygon out;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const Vec3 a = in[i], b = in[(i + 1) % in.size()];
    const double da = dot(n, a) + c, db = dot(n, b) + c;
    if (da >= 0) out.push_back(a);
    if ((da >= 0) != (db >= 0)) out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

void box_faces(const Box& b, const Vec3& eye, Object& object) {
  const Vec3 h = b.half_extent;
  for (int axis = 0; axis < 3; ++axis)
    for (const double sign : {-1.0, 1.0}) {
      Vec3 n{};
      (axis == 0 ? n.x : axis == 1 ? n.y : n.z) = sign;
      const Vec3 wn = b.pose.rotate(n);
      const Vec3 face_centre = b.pose.apply({n.x * h.x, n.y * h.y, n.z * h.z});
      if (dot(wn, eye - face_centre) <= 0) continue;  // facing away
      // Two in-face axes.
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      Polygon poly;
      for (const auto& [su, sv] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        double q[3] = {n.x * h.x, n.y * h.y, n.z * h.z};
        const double hh[3] = {h.x, h.y, h.z};
        q[u] = su * hh[u];
        q[v] = sv * hh[v];
        poly.push_back(b.pose.apply({q[0], q[1], q[2]}));
      }
      object.faces.push_back({poly, shaded(b.material, wn)});
    }
}

void cylinder_faces(const Cylinder& c, const Vec3& eye, Object& object) {
  constexpr int kSides = 16;
  for (int i = 0; i < kSides; ++i) {
    const double a0 = 2 * M_PI * i / kSides, a1 = 2 * M_PI * (i + 1) / kSides;
    const double am = (a0 + a1) / 2;
    const Vec3 n{std::cos(am), std::sin(am), 0};
    const Vec3 mid{c.centre.x + c.radius * n.x, c.centre.y + c.radius * n.y, (c.z0 + c.z1) / 2};
    if (dot(n, eye - mid) <= 0) continue;
    auto rim = [&](double a, double z) {
      return Vec3{c.centre.x + c.radius * std::cos(a), c.centre.y + c.radius * std::sin(a), z};
    };
    object.faces.push_back(
        {{rim(a0, c.z0), rim(a1, c.z0), rim(a1, c.z1), rim(a0, c.z1)}, shaded(c.material, n)});
  }
  if (eye.z > c.z1) {
    Polygon top;
    for (int i = 0; i < kSides; ++i) {
      const double a = 2 * M_PI * i / kSides;
      top.push_back(
          {c.centre.x + c.radius * std::cos(a), c.centre.y + c.radius * std::sin(a), c.z1});
    }
    object.faces.push_back({top, shaded(c.material, {0, 0, 1})});
  }
}

void board_faces(const Checkerboard& b, const Vec3& eye, Object& object) {
  const Vec3 face_normal = b.pose.rotate({0, 0, -1});
  if (dot(face_normal, eye - b.pose.t) <= 0) return;  // seen from behind: skip the pattern
  const double w = b.columns * b.square_m, h = b.rows * b.square_m, m = b.margin_m;
  object.faces.push_back({{b.pose.apply({-m, -m, 0}), b.pose.apply({w + m, -m, 0}),
                           b.pose.apply({w + m, h + m, 0}), b.pose.apply({-m, h + m, 0})},
                          flat(materials::kBoardWhite)});
  for (int r = 0; r < b.rows; ++r)
    for (int c = 0; c < b.columns; ++c) {
      if ((r + c) % 2 != 0) continue;
      const double x0 = c * b.square_m, y0 = r * b.square_m;
      object.faces.push_back({{b.pose.apply({x0, y0, 0}), b.pose.apply({x0 + b.square_m, y0, 0}),
                               b.pose.apply({x0 + b.square_m, y0 + b.square_m, 0}),
                               b.pose.apply({x0, y0 + b.square_m, 0})},
                              flat(materials::kBoardBlack)});
    }
}

}  // namespace

Pose forward_camera_mount(Vec3 position) {
  Pose p;
  p.r = {{{0, 0, 1}, {-1, 0, 0}, {0, -1, 0}}};  // optical x -> -y, y -> -z, z -> x
  p.t = position;
  return p;
}

std::vector<cv::Point2d> project(const CameraIntrinsics& in, const std::vector<Vec3>& points) {
  std::vector<cv::Point2d> pixels;
  if (points.empty()) return pixels;
  std::vector<cv::Point3d> object;
  object.reserve(points.size());
  for (const Vec3& p : points) object.emplace_back(p.x, p.y, p.z);
  const cv::Matx33d k(in.fx, 0, in.cx, 0, in.fy, in.cy, 0, 0, 1);
  const cv::Vec3d zero(0, 0, 0);
  std::vector<double> d = in.distortion;
  if (in.model == DistortionModel::kFisheye) {
    d.resize(4, 0.0);
    cv::fisheye::projectPoints(object, pixels, zero, zero, k, d);
  } else {
    d.resize(in.model == DistortionModel::kRational ? 8 : 5, 0.0);
    cv::projectPoints(object, zero, zero, k, d, pixels);
  }
  return pixels;
}

CameraRenderer::CameraRenderer(CameraRig rig) : rig_(std::move(rig)) {
  // How far off-axis the view reaches: undistort points along the image border, plus margin,
  // so clipped polygons never reach where a distortion polynomial folds back.
  const CameraIntrinsics& in = rig_.intrinsics;
  std::vector<cv::Point2d> border;
  for (int i = 0; i <= 16; ++i) {
    const double fx = in.width * i / 16.0, fy = in.height * i / 16.0;
    border.insert(border.end(),
                  {{fx, 0}, {fx, double(in.height)}, {0, fy}, {double(in.width), fy}});
  }
  std::vector<cv::Point2d> normalised;
  const cv::Matx33d k(in.fx, 0, in.cx, 0, in.fy, in.cy, 0, 0, 1);
  std::vector<double> d = in.distortion;
  if (in.model == DistortionModel::kFisheye) {
    d.resize(4, 0.0);
    cv::fisheye::undistortPoints(border, normalised, k, d);
  } else {
    d.resize(in.model == DistortionModel::kRational ? 8 : 5, 0.0);
    cv::undistortPoints(border, normalised, k, d);
  }
  x_bound_ = y_bound_ = 0;
  for (const cv::Point2d& p : normalised) {
    x_bound_ = std::max(x_bound_, std::fabs(p.x));
    y_bound_ = std::max(y_bound_, std::fabs(p.y));
  }
  x_bound_ = std::min(x_bound_ * 1.15 + 0.02, 6.0);
  y_bound_ = std::min(y_bound_ * 1.15 + 0.02, 6.0);
  if (rig_.noise_sigma > 0) make_noise_tile();
}

cv::Mat CameraRenderer::render(const Scene& scene, const Pose& world_from_vehicle,
                               std::uint64_t frame_index) const {
  const CameraIntrinsics& in = rig_.intrinsics;
  // Painted at kSupersample times the resolution and averaged down, which anti-aliases edges
  // without the direction-dependent bias of cv::LINE_AA fills. Output pixel u covers
  // supersampled pixels k*u .. k*u + k-1, whose centre is k*u + (k-1)/2.
  constexpr int kSupersample = 2;
  // The sky: one row filled, then copied down (filling a 3-channel colour pixel by pixel over
  // the whole supersampled frame cost as much as painting every polygon of it).
  cv::Mat image(in.height * kSupersample, in.width * kSupersample, CV_8UC3);
  image.row(0).setTo(kSky);
  for (int y = 1; y < image.rows; ++y) image.row(0).copyTo(image.row(y));
  const Pose world_from_camera = world_from_vehicle * rig_.vehicle_from_camera;
  const Pose camera_from_world = world_from_camera.inverse();
  const Vec3 eye = world_from_camera.t;

  // Every polygon is clipped and its edges sampled first, then all the samples are projected in
  // one call (per call, cv::projectPoints costs more than the 32 points of a ground tile), then
  // the polygons are filled in the order they were painted.
  struct Queued {
    std::size_t first, count;
    cv::Scalar colour;
  };
  std::vector<Queued> queued;
  std::vector<Vec3> samples;
  auto paint = [&](const Polygon& world_polygon, const cv::Scalar& colour) {
    Polygon p;
    p.reserve(world_polygon.size());
    for (const Vec3& v : world_polygon) p.push_back(camera_from_world.apply(v));
    p = clip(p, {0, 0, 1}, -kNear);
    for (const auto& [n, c] : {std::pair{Vec3{-1, 0, x_bound_}, 0.0},
                               {Vec3{1, 0, x_bound_}, 0.0},
                               {Vec3{0, -1, y_bound_}, 0.0},
                               {Vec3{0, 1, y_bound_}, 0.0}})
      if (p.size() >= 3) p = clip(p, n, c);
    if (p.size() < 3) return;
    queued.push_back({samples.size(), p.size() * kEdgeSteps, colour});
    for (std::size_t i = 0; i < p.size(); ++i)
      for (int s = 0; s < kEdgeSteps; ++s)
        samples.push_back(p[i] + (p[(i + 1) % p.size()] - p[i]) * (double(s) / kEdgeSteps));
  };
  auto fill_painted = [&] {
    const std::vector<cv::Point2d> pixels = project(in, samples);
    constexpr int kShift = 4;  // sub-pixel vertices (1/16 px)
    constexpr double kCentre = (kSupersample - 1) / 2.0;
    std::vector<std::vector<cv::Point>> polys(1);
    std::vector<cv::Point>& fixed = polys.front();
    for (const Queued& q : queued) {
      fixed.clear();
      for (std::size_t i = q.first; i < q.first + q.count; ++i)
        fixed.emplace_back(
            static_cast<int>(std::lround((pixels[i].x * kSupersample + kCentre) * (1 << kShift))),
            static_cast<int>(std::lround((pixels[i].y * kSupersample + kCentre) * (1 << kShift))));
      cv::fillPoly(image, polys, q.colour, cv::LINE_8, kShift);
    }
  };

  // Ground tiles around the camera, then the markings on them.
  const double gx = std::floor(eye.x / kGroundTile) * kGroundTile;
  const double gy = std::floor(eye.y / kGroundTile) * kGroundTile;
  const cv::Scalar ground = flat(scene.ground);
  for (double x = gx - kGroundReach; x < gx + kGroundReach; x += kGroundTile)
    for (double y = gy - kGroundReach; y < gy + kGroundReach; y += kGroundTile)
      paint({{x, y, 0},
             {x + kGroundTile, y, 0},
             {x + kGroundTile, y + kGroundTile, 0},
             {x, y + kGroundTile, 0}},
            ground);
  for (const Marking& m : scene.markings) {
    const Vec2 c = (m.corners[0] + m.corners[2]) * 0.5;
    if (norm(c - Vec2{eye.x, eye.y}) > kGroundReach) continue;
    Polygon poly;
    for (const Vec2& v : m.corners) poly.push_back({v.x, v.y, 0.005});
    paint(poly, flat(m.material));
  }
  // Solids far to near (each convex, so its own visible faces never overlap).
  std::vector<Object> objects;
  for (const Box& b : scene.boxes) {
    Object o{norm(b.pose.t - eye), {}};
    box_faces(b, eye, o);
    objects.push_back(std::move(o));
  }
  for (const Cylinder& c : scene.cylinders) {
    Object o{norm(Vec3{c.centre.x, c.centre.y, (c.z0 + c.z1) / 2} - eye), {}};
    cylinder_faces(c, eye, o);
    objects.push_back(std::move(o));
  }
  for (const Checkerboard& b : scene.boards) {
    Object o{norm(b.pose.t - eye), {}};
    board_faces(b, eye, o);
    objects.push_back(std::move(o));
  }
  std::sort(objects.begin(), objects.end(),
            [](const Object& a, const Object& b) { return a.depth > b.depth; });
  for (const Object& o : objects)
    for (const Painted& f : o.faces) paint(f.polygon, f.colour);
  fill_painted();

  cv::resize(image, image, {in.width, in.height}, 0, 0, cv::INTER_AREA);
  // Exposure: gain, then sensor noise (seeded per frame, so frames are reproducible).
  if (rig_.exposure_gain != 1.0) image.convertTo(image, CV_8UC3, rig_.exposure_gain);
  if (!noise_tile_.empty()) add_noise(image, frame_index);
  return image;
}

// Drawing 3 normal values per pixel for every frame was half of a frame's cost. The tile is
// drawn once, a little larger than the image, and each frame takes the image-sized window at
// an offset hashed from its index: every pixel's noise is still N(0, sigma) rounded to a grey
// level and independent of its neighbours', and it changes from frame to frame (two frames
// share a window one time in kNoiseMargin^2).
void CameraRenderer::make_noise_tile() {
  const CameraIntrinsics& in = rig_.intrinsics;
  noise_tile_.create(in.height + kNoiseMargin, in.width + kNoiseMargin, CV_16SC3);
  cv::RNG rng(splitmix(rig_.seed));
  rng.fill(noise_tile_, cv::RNG::NORMAL, 0, rig_.noise_sigma);
}

void CameraRenderer::add_noise(cv::Mat& image, std::uint64_t frame_index) const {
  const std::uint64_t h = splitmix(rig_.seed ^ splitmix(frame_index));
  const int dx = static_cast<int>(h % kNoiseMargin);
  const int dy = static_cast<int>((h >> 32) % kNoiseMargin);
  const int values = image.cols * image.channels();
  for (int y = 0; y < image.rows; ++y) {
    std::uint8_t* pixel = image.ptr<std::uint8_t>(y);
    const std::int16_t* noise = noise_tile_.ptr<std::int16_t>(y + dy) + dx * image.channels();
    for (int i = 0; i < values; ++i)
      pixel[i] = cv::saturate_cast<std::uint8_t>(pixel[i] + noise[i]);
  }
}

}  // namespace zeus::sim_world
