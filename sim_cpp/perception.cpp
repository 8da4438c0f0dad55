// Perception kernels: the ball, landmarks and other robots in every robot's image, with the
// camera model of the simulation design (section 4): window, occlusion by robots, distance and
// bearing noise, missed detections, motion blur, false positives, jersey aspect. Each observer
// draws from its own stream, and only for what is in its view (a detection draw, then the noise
// of what it detected), so one robot's noise never depends on what the others saw.
#include "kernels.h"

namespace xabsl_sim {
namespace {

// Published parameter lists: Python builds the `params` arrays from the profile by these names.
enum CameraParam {
  kCamHeight, kHfov, kVfov, kBallMax, kLandmarkMax, kRobotMax, kBallRadius, kBodyWidth, kBearingSd,
  kPixelAngle, kDistFloor, kPDetect, kPDetectFar, kBlurSpeed, kBlurFactor, kFalsePositive,
  kFlankWeight, kCameraParams
};
const char* const kCameraParamNames[] = {
    "camera.height", "camera.hfov", "camera.vfov", "camera.ball_max_distance",
    "camera.landmark_max_distance", "camera.robot_max_distance", "ball.radius", "robot.body_width",
    "noise.bearing_sd", "noise.pixel_angle", "noise.relative_distance_floor", "noise.p_detect",
    "noise.p_detect_far", "noise.blur_speed", "noise.blur_factor", "noise.false_positive_rate",
    "noise.jersey_flank_weight"};

enum BallColumn {
  kHeadSpeed, kSeen, kFalsePos, kDistance, kBearing, kX, kY, kDistanceSd, kBearingSdOut, kBallColumns
};
const char* const kBallColumnNames[] = {
    "SensorData.head_speed", "BallPercept.seen", "BallPercept.false_positive", "BallPercept.distance",
    "BallPercept.bearing", "BallPercept.x", "BallPercept.y", "BallPercept.distance_sd",
    "BallPercept.bearing_sd"};

// Every robot's camera this frame: where it is and where it looks.
struct Cameras {
  const double* pose;   // (n, 3) world truth
  const double* head;   // (n, 3) pan, tilt, nod
  const bool* removed;  // (n,) robots off the field neither see nor hide anything
  const double* p;
  std::size_t n;

  double x(std::size_t r) const { return pose[3 * r]; }
  double y(std::size_t r) const { return pose[3 * r + 1]; }
  double heading(std::size_t r) const { return pose[3 * r + 2]; }
  double pan(std::size_t r) const { return head[3 * r]; }
  bool active(std::size_t r) const { return !removed[r]; }
  double pitch(std::size_t r) const { return -head[3 * r + 1] - head[3 * r + 2]; }  // positive down

  void relative(std::size_t r, double tx, double ty, double& dist, double& bearing) const {
    double dx = tx - x(r), dy = ty - y(r);
    dist = std::hypot(dx, dy);
    bearing = wrap(std::atan2(dy, dx) - heading(r));
  }
  // Inside the horizontal field of view and the vertical image window, and near enough.
  bool in_window(std::size_t r, double dist, double bearing, double height, double max_dist) const {
    if (!active(r) || dist >= max_dist) return false;
    if (!(std::fabs(wrap(bearing - pan(r))) < p[kHfov] / 2)) return false;
    double depression = std::atan2(p[kCamHeight] - height, std::max(dist, 1.0));
    return depression <= pitch(r) + p[kVfov] / 2 && depression >= pitch(r) - p[kVfov] / 2;
  }
  // Another robot's body on the ray to the target's centre, before the target. `exclude` is
  // the target itself (a robot does not hide itself), or -1.
  bool occluded(std::size_t r, double tx, double ty, double dist, std::int64_t exclude) const {
    double half = p[kBodyWidth] / 2, d = std::max(dist, 1.0);
    double ux = (tx - x(r)) / d, uy = (ty - y(r)) / d;
    for (std::size_t k = 0; k < n; ++k) {
      if (k == r || !active(k) || static_cast<std::int64_t>(k) == exclude) continue;
      double rx = x(k) - x(r), ry = y(k) - y(r);
      double along = ux * rx + uy * ry;
      if (along > 0 && along < dist && std::fabs(ux * ry - uy * rx) < half) return true;
    }
    return false;
  }
  // sd_d = d^2 / h * sd_theta (the angle of declination), with a relative floor.
  double distance_sd(double dist) const {
    return std::max(dist * dist / p[kCamHeight] * p[kPixelAngle], p[kDistFloor] * dist);
  }
  // 0.95 inside the window, falling linearly to 0.5 towards the far limit; less when the head
  // turns fast (motion blur).
  double detection(double dist, double max_dist, double head_speed) const {
    double start = 0.7 * max_dist;
    double far = clip((dist - start) / (max_dist - start), 0.0, 1.0);
    double pd = p[kPDetect] + (p[kPDetectFar] - p[kPDetect]) * far;
    return pd * (head_speed > p[kBlurSpeed] ? p[kBlurFactor] : 1.0);
  }
};

Cameras cameras(const CF64& pose, const CF64& head, const CBool& removed, const CF64& params) {
  if (params.shape(0) != kCameraParams) throw nb::value_error("camera kernels: wrong parameter count");
  std::size_t n = pose.shape(0);
  if (pose.size() != 3 * n || head.size() != 3 * n || removed.size() != n)
    throw nb::value_error("camera kernels: pose, head and removed must have a row per robot");
  return Cameras{pose.data(), head.data(), removed.data(), params.data(), n};
}

void ball_percepts(Matrix matrix, CI64 cols, CI64 robots, CF64 pose, CF64 head, CBool removed,
                   CF64 ball, CU64 streams, CF64 params, bool noisy) {
  Cameras cam = cameras(pose, head, removed, params);
  check_columns(cols, kBallColumns, matrix);
  check_robots(robots, cam.n);
  if (streams.size() != cam.n) throw nb::value_error("ball_percepts: a stream per robot");
  Board b(matrix, cols);
  const double* p = cam.p;
  double bx = ball.data()[0], by = ball.data()[1];
  for (std::size_t i = 0; i < robots.size(); ++i) {
    std::int64_t r = robots.data()[i];
    std::size_t ru = static_cast<std::size_t>(r);
    double dist, bearing;
    cam.relative(ru, bx, by, dist, bearing);
    // The ball under the own chin is hidden unless the head looks down at it (the window test
    // decides); robots between camera and ball hide it.
    bool visible = cam.in_window(ru, dist, bearing, p[kBallRadius], p[kBallMax]);
    bool found, fp = false;
    double m_dist = dist, m_bear = bearing, sd_b = p[kBearingSd];
    if (noisy) {
      Stream s(streams.data()[ru]);
      visible = visible && !cam.occluded(ru, bx, by, dist, -1);
      bool seen = visible && s.uniform() < cam.detection(dist, p[kBallMax], b(r, kHeadSpeed));
      if (seen) {
        double z0, z1;
        s.normal_pair(z0, z1);
        m_dist = std::max(dist + cam.distance_sd(dist) * z0, 1.0);
        m_bear = wrap(bearing + sd_b * z1);
      } else if (cam.active(ru) && s.uniform() < p[kFalsePositive]) {
        // A false positive: somewhere in view, when nothing real was seen.
        fp = true;
        m_bear = wrap(cam.pan(ru) + (s.uniform() - 0.5) * p[kHfov]);
        m_dist = 300.0 + s.uniform() * 2500.0;
      }
      found = seen || fp;
    } else {
      found = visible;
      sd_b = 0.001;
    }
    b(r, kSeen) = found;
    b(r, kFalsePos) = fp;
    b(r, kDistance) = found ? m_dist : 0.0;
    b(r, kBearing) = found ? m_bear : 0.0;
    b(r, kX) = found ? m_dist * std::cos(m_bear) : 0.0;
    b(r, kY) = found ? m_dist * std::sin(m_bear) : 0.0;
    b(r, kDistanceSd) = found ? (noisy ? cam.distance_sd(m_dist) : 1.0) : 0.0;
    b(r, kBearingSdOut) = sd_b;
  }
}

// Goals and beacons are tall: only the horizontal field of view and the distance matter, and
// the camera must not look at the ground only. Robots do not hide them.
void landmark_percepts(CI64 robots, CF64 pose, CF64 head, CBool removed, CF64 landmarks,
                       CU64 streams, CF64 params, F64 seen, F64 distance, F64 bearing) {
  Cameras cam = cameras(pose, head, removed, params);
  check_robots(robots, cam.n);
  std::size_t k = landmarks.shape(0);
  if (landmarks.size() != 2 * k || seen.size() != cam.n * k || distance.size() != cam.n * k ||
      bearing.size() != cam.n * k || streams.size() != cam.n)
    throw nb::value_error("landmark_percepts: array shapes do not match");
  const double* p = cam.p;
  const double* lm = landmarks.data();
  for (std::size_t i = 0; i < robots.size(); ++i) {
    std::size_t r = static_cast<std::size_t>(robots.data()[i]);
    Stream s(streams.data()[r]);
    bool up = cam.pitch(r) - p[kVfov] / 2 < 10.0 * kPi / 180.0;
    for (std::size_t j = 0; j < k; ++j) {
      double d, a;
      cam.relative(r, lm[2 * j], lm[2 * j + 1], d, a);
      bool visible = up && cam.active(r) && d < p[kLandmarkMax] &&
                     std::fabs(wrap(a - cam.pan(r))) < p[kHfov] / 2;
      bool ok = visible && s.uniform() < p[kPDetect];
      double z0 = 0, z1 = 0;
      if (ok) s.normal_pair(z0, z1);
      seen.data()[r * k + j] = ok;
      distance.data()[r * k + j] = ok ? d * (1 + 0.05 * z0) : 0.0;
      bearing.data()[r * k + j] = ok ? wrap(a + p[kBearingSd] * z1) : 0.0;
    }
  }
}

// Other robots by their waist jersey: the detection probability grows with |sin| of the angle
// between the target's heading and the line of sight (flank best, head-on and behind worst);
// occlusion, noise, misses and a 2 % chance of the wrong team colour.
void robot_percepts(Matrix matrix, CI64 cols, CI64 robots, CF64 pose, CF64 head, CBool removed,
                    CI64 team, CU64 streams, CF64 params, F64 seen, F64 distance, F64 bearing,
                    F64 colour) {
  Cameras cam = cameras(pose, head, removed, params);
  check_columns(cols, 1, matrix);   // SensorData.head_speed
  check_robots(robots, cam.n);
  std::size_t n = cam.n;
  if (team.size() != n || streams.size() != n || seen.size() != n * n || distance.size() != n * n ||
      bearing.size() != n * n || colour.size() != n * n)
    throw nb::value_error("robot_percepts: array shapes do not match");
  Board b(matrix, cols);
  const double* p = cam.p;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    std::int64_t ri = robots.data()[i];
    std::size_t r = static_cast<std::size_t>(ri);
    Stream s(streams.data()[r]);
    double head_speed = b(ri, 0);
    for (std::size_t j = 0; j < n; ++j) {
      std::size_t o = r * n + j;
      seen.data()[o] = 0.0, distance.data()[o] = 0.0, bearing.data()[o] = 0.0, colour.data()[o] = -1.0;
      double d, a;
      cam.relative(r, cam.x(j), cam.y(j), d, a);
      if (j == r || !cam.active(j) || !cam.in_window(r, d, a, 0.0, p[kRobotMax]) ||
          cam.occluded(r, cam.x(j), cam.y(j), d, static_cast<std::int64_t>(j)))
        continue;
      double sight = std::atan2(cam.y(r) - cam.y(j), cam.x(r) - cam.x(j));
      double aspect = std::fabs(std::sin(sight - cam.heading(j)));
      double w = p[kFlankWeight];
      if (!(s.uniform() < cam.detection(d, p[kRobotMax], head_speed) * (1 - w + w * aspect))) continue;
      double z0, z1, t = static_cast<double>(team.data()[j]);
      s.normal_pair(z0, z1);
      seen.data()[o] = 1.0;
      distance.data()[o] = std::max(d + cam.distance_sd(d) * z0, 1.0);
      bearing.data()[o] = wrap(a + p[kBearingSd] * z1);
      colour.data()[o] = s.uniform() < 0.02 ? 1.0 - t : t;
    }
  }
}

struct BallPercepts {
  Matrix matrix; CI64 cols; CF64 pose, head; CBool removed; CF64 ball; CU64 streams; CF64 params;
  bool noisy;
  void run(CI64 robots) {
    ball_percepts(matrix, cols, robots, pose, head, removed, ball, streams, params, noisy);
  }
};
struct LandmarkPercepts {
  CF64 pose, head; CBool removed; CF64 landmarks; CU64 streams; CF64 params; F64 seen, distance, bearing;
  void run(CI64 robots) {
    landmark_percepts(robots, pose, head, removed, landmarks, streams, params, seen, distance, bearing);
  }
};
struct RobotPercepts {
  Matrix matrix; CI64 cols; CF64 pose, head; CBool removed; CI64 team; CU64 streams; CF64 params;
  F64 seen, distance, bearing, colour;
  void run(CI64 robots) {
    robot_percepts(matrix, cols, robots, pose, head, removed, team, streams, params, seen, distance,
                   bearing, colour);
  }
};

}  // namespace

void bind_perception(nb::module_& m) {
  m.attr("CAMERA_PARAMS") = names(kCameraParamNames);
  m.attr("BALL_PERCEPT_COLUMNS") = names(kBallColumnNames);
  nb::class_<BallPercepts>(m, "BallPercepts",
                           "BallPercept rows (camera model when `noisy`, else every ball in view)")
      .def(nb::init<Matrix, CI64, CF64, CF64, CBool, CF64, CU64, CF64, bool>())
      .def("run", &BallPercepts::run);
  nb::class_<LandmarkPercepts>(m, "LandmarkPercepts", "LandmarkPercept rows")
      .def(nb::init<CF64, CF64, CBool, CF64, CU64, CF64, F64, F64, F64>())
      .def("run", &LandmarkPercepts::run);
  nb::class_<RobotPercepts>(m, "RobotPercepts", "RobotPercept rows (jersey aspect model)")
      .def(nb::init<Matrix, CI64, CF64, CF64, CBool, CI64, CU64, CF64, F64, F64, F64, F64>())
      .def("run", &RobotPercepts::run);
}

}  // namespace xabsl_sim
