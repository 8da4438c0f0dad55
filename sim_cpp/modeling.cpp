// Modeling kernels: the self-locator (noisy oracle), the Kalman ball model and the outputs every
// ball model publishes, team communication and the team model.
#include <limits>

#include "kernels.h"

namespace xabsl_sim {
namespace {

// ------------------------------------------------------------------------------- self-locator

enum PoseColumn { kSide, kPoseX, kPoseY, kPoseAngle, kValidity, kPoseColumns };
const char* const kPoseColumnNames[] = {"GameInfo.side", "RobotPose.x", "RobotPose.y",
                                        "RobotPose.angle", "RobotPose.validity"};
enum PoseParam { kRho, kSdXy, kSdAngle, kPoseParams };
const char* const kPoseParamNames[] = {"noise.pose_correlation", "noise.pose_sd_xy",
                                       "noise.pose_sd_angle"};

// The true pose in the team's own frame (a half turn for side -1) plus `error`; with streams,
// the error first moves on as an AR(1) process (three normals per robot and frame).
void self_locate(Matrix matrix, CI64 cols, CI64 robots, CF64 pose, F64 error, CU64 streams,
                 CF64 params) {
  check_columns(cols, kPoseColumns, matrix);
  std::size_t n = pose.shape(0);
  check_robots(robots, n);
  if (error.size() != 3 * n || params.size() != kPoseParams || (streams.size() && streams.size() != n))
    throw nb::value_error("self_locate: array shapes do not match");
  Board b(matrix, cols);
  const double* p = params.data();
  double k = std::sqrt(1 - p[kRho] * p[kRho]);
  const double sd[3] = {p[kSdXy], p[kSdXy], p[kSdAngle]};
  for (std::size_t i = 0; i < robots.size(); ++i) {
    std::int64_t r = robots.data()[i];
    double* e = error.data() + 3 * r;
    if (streams.size()) {
      double z[3];
      Stream(streams.data()[r]).normals(z, 3);
      for (int a = 0; a < 3; ++a) e[a] = p[kRho] * e[a] + k * sd[a] * z[a];
    }
    const double* t = pose.data() + 3 * r;
    double side = b(r, kSide);
    b(r, kPoseX) = side * t[0] + e[0];
    b(r, kPoseY) = side * t[1] + e[1];
    b(r, kPoseAngle) = wrap(wrap(t[2] + (side > 0 ? 0.0 : kPi)) + e[2]);
    double q = std::hypot(e[0], e[1]) / (3 * p[kSdXy]);
    b(r, kValidity) = std::exp(-0.5 * q * q);
  }
}

// ------------------------------------------------------------------------------- ball model

enum BallColumn {
  kPerceptSeen, kGrabbed, kRobotX, kRobotY, kRobotAngle, kBX, kBY, kBVx, kBVy, kBDistance, kBAngle,
  kBSpeed, kBSeen, kBSince, kBLastSeen, kBMode, kBRestX, kBRestY, kBFieldX, kBFieldY, kBVariance,
  kBGrabZone, kBValid,
  // The Kalman filter's inputs.
  kOdoX, kOdoY, kOdoRot, kPX, kPY, kPDistance, kPBearing, kPDistanceSd, kPBearingSd, kBallColumns
};
const char* const kBallColumnNames[] = {
    "BallPercept.seen", "SensorData.ball_grabbed", "RobotPose.x", "RobotPose.y", "RobotPose.angle",
    "BallModel.x", "BallModel.y", "BallModel.vx", "BallModel.vy", "BallModel.distance",
    "BallModel.angle", "BallModel.speed", "BallModel.seen", "BallModel.time_since_last_seen",
    "BallModel.last_seen_ms", "BallModel.mode", "BallModel.rest_x", "BallModel.rest_y",
    "BallModel.field_x", "BallModel.field_y", "BallModel.variance", "BallModel.in_grab_zone",
    "BallModel.valid", "SensorData.odometry_x", "SensorData.odometry_y", "SensorData.odometry_rot",
    "BallPercept.x", "BallPercept.y", "BallPercept.distance", "BallPercept.bearing",
    "BallPercept.distance_sd", "BallPercept.bearing_sd"};
enum BallParam { kDecel, kGrabDistance, kGrabAngle, kBallParams };
const char* const kBallParamNames[] = {"ball.deceleration", "robot.grab_distance",
                                       "robot.grab_angle"};
enum BallMode { kModeNone = 0, kModeGrabbed = 1, kModeKicked = 2 };   // BALL_MODES order

}  // namespace

// What the behavior reads of one robot's estimate (robot-relative x, y, vx, vy): distance,
// angle, speed, where the ball comes to rest, the field position, the grab zone, the mode.
// mode < 0: a filter without modes (grabbed from the chin, kicked in the frame of own kick).
// seen_flag < 0: seen when there is a percept; 0 or 1 from a filter that may leave a percept
// out, so that seen, time_since_last_seen and valid are of the estimate.
void publish_ball(const Board& b, std::int64_t r, double x, double y, double vx, double vy,
                  double variance, double mode, bool kicked, double now, const double* p, int seen_flag) {
  bool seen = seen_flag < 0 ? b(r, kPerceptSeen) > 0 : seen_flag > 0;
  if (seen) b(r, kBLastSeen) = now;
  b(r, kBSeen) = seen;
  double since = std::min(now - b(r, kBLastSeen), 1e7);
  b(r, kBSince) = since;
  b(r, kBX) = x, b(r, kBY) = y, b(r, kBVx) = vx, b(r, kBVy) = vy;
  double dist = std::hypot(x, y), speed = std::hypot(vx, vy), angle = std::atan2(y, x);
  b(r, kBDistance) = dist;
  b(r, kBAngle) = angle;
  b(r, kBSpeed) = speed;
  double travel = speed * speed / (2 * p[kDecel]);
  double unit = speed > 1e-6 ? 1.0 / speed : 0.0;
  b(r, kBRestX) = x + vx * unit * travel;
  b(r, kBRestY) = y + vy * unit * travel;
  double c = std::cos(b(r, kRobotAngle)), s = std::sin(b(r, kRobotAngle));
  b(r, kBFieldX) = b(r, kRobotX) + c * x - s * y;
  b(r, kBFieldY) = b(r, kRobotY) + s * x + c * y;
  b(r, kBVariance) = variance;
  b(r, kBGrabZone) = dist < p[kGrabDistance] && std::fabs(angle) < p[kGrabAngle];
  if (mode < 0) mode = b(r, kGrabbed) > 0 ? kModeGrabbed : (kicked ? kModeKicked : kModeNone);
  b(r, kBMode) = mode;
  b(r, kBValid) = since < 5000;
}

void check_ball(const Matrix& matrix, const CI64& cols, const CF64& params) {
  if (cols.size() != kBallColumns || params.size() != kBallParams)
    throw nb::value_error("ball model: wrong column or parameter count");
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (cols.data()[i] < 0 || static_cast<std::size_t>(cols.data()[i]) >= matrix.shape(1))
      throw nb::value_error("ball model: column out of range");
}

namespace {

// Publishes estimates computed elsewhere (a Python filter): rows of `estimate` are
// (x, y, vx, vy, variance, mode) for `robots` in order; mode < 0 as in publish_ball.
void ball_publish(Matrix matrix, CI64 cols, CI64 robots, CF64 estimate, CBool kicked, double now,
                  CF64 params) {
  check_ball(matrix, cols, params);
  check_robots(robots, matrix.shape(0));
  if (estimate.size() != 6 * robots.size() || kicked.size() != matrix.shape(0))
    throw nb::value_error("ball_publish: an estimate row (6 values) per robot");
  Board b(matrix, cols);
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const double* e = estimate.data() + 6 * i;
    std::int64_t r = robots.data()[i];
    publish_ball(b, r, e[0], e[1], e[2], e[3], e[4], e[5], kicked.data()[r], now, params.data());
  }
}

// Which percepts the Kalman filter takes. It explains a percept when it has not lost the ball
// (position standard deviation at most 700 mm per axis), the squared Mahalanobis distance is within
// kGate and the update would change the velocity by at most kSpeedJump. A percept it cannot
// explain waits: it is taken only when the next such percept, within kConfirmMs, lies near it
// (the chi-square bound of 2 degrees of freedom at 0.999 over both percepts' noise plus
// kConfirmSpeed times the time between them); the filter then restarts from the two. A kicked or
// moved ball is seen again in the next frames, a false positive (uniform in view, one frame in
// 200) almost never. Before, a single false positive after a second or so unseen was explained
// by the grown uncertainty and became a ball rolling off at over 1 m/s, valid for seconds.
constexpr double kGate = 60.0;
constexpr double kLostVariance = 2 * 700.0 * 700.0;  // P00 + P11
constexpr double kSpeedJump = 1000.0;                 // mm/s
constexpr double kConfirmGate = 13.8;
constexpr double kConfirmMs = 300.0;
constexpr double kConfirmSpeed = 1000.0;    // mm/s
constexpr double kRestartSpeedSd = 500.0;   // mm/s, the velocity prior of a restart

// d^T S^-1 d for the symmetric 2 x 2 matrix S = (s00 s01; s01 s11).
double mahalanobis2(double dx, double dy, double s00, double s01, double s11) {
  return (dx * (s11 * dx - s01 * dy) + dy * (s00 * dy - s01 * dx)) / (s00 * s11 - s01 * s01);
}

// One constant-velocity Kalman filter per robot with the rolling deceleration, in robot
// coordinates: odometry, prediction, update with the percept it takes (above); then the published
// outputs, seen only when the percept was taken. `last_z` (n, 2, robot frame) and `last_z_ms` (n)
// hold the percept waiting for confirmation (-1e9: none).
void kalman_ball_model(Matrix matrix, CI64 cols, CI64 robots, F64 mean, F64 cov, F64 last_z,
                       F64 last_z_ms, CBool kicked, double now, double dt, CF64 params) {
  check_ball(matrix, cols, params);
  std::size_t n = matrix.shape(0);
  check_robots(robots, n);
  if (mean.size() != 4 * n || cov.size() != 16 * n || last_z.size() != 2 * n || last_z_ms.size() != n ||
      kicked.size() != n)
    throw nb::value_error("kalman_ball_model: mean (n, 4), cov (n, 4, 4), last_z (n, 2), last_z_ms (n)");
  Board b(matrix, cols);
  const double a = params.data()[kDecel];
  for (std::size_t i = 0; i < robots.size(); ++i) {
    std::int64_t r = robots.data()[i];
    double* m = mean.data() + 4 * r;
    double(*P)[4] = reinterpret_cast<double(*)[4]>(cov.data() + 16 * r);
    double* lz = last_z.data() + 2 * r;
    // 1. Odometry: the robot moved by (ox, oy) and turned by orot since the last frame.
    double ox = b(r, kOdoX), oy = b(r, kOdoY), orot = b(r, kOdoRot);
    double c = std::cos(-orot), s = std::sin(-orot);
    double px = m[0] - ox, py = m[1] - oy;
    double qx = lz[0] - ox, qy = lz[1] - oy;
    lz[0] = c * qx - s * qy, lz[1] = s * qx + c * qy;
    double R[4][4] = {{c, -s, 0, 0}, {s, c, 0, 0}, {0, 0, c, -s}, {0, 0, s, c}};
    double v[4] = {px, py, m[2], m[3]};
    for (int k = 0; k < 4; ++k) m[k] = R[k][0] * v[0] + R[k][1] * v[1] + R[k][2] * v[2] + R[k][3] * v[3];
    double T[4][4];
    for (int x = 0; x < 4; ++x)
      for (int y = 0; y < 4; ++y) {
        double sum = 0;
        for (int k = 0; k < 4; ++k) sum += R[x][k] * P[k][y];
        T[x][y] = sum;
      }
    for (int x = 0; x < 4; ++x)
      for (int y = 0; y < 4; ++y) {
        double sum = 0;
        for (int k = 0; k < 4; ++k) sum += T[x][k] * R[y][k];
        P[x][y] = sum;
      }
    double walked = std::hypot(ox, oy);
    P[0][0] += (0.1 * walked) * (0.1 * walked) + 1.0;
    P[1][1] += (0.1 * walked) * (0.1 * walked) + 1.0;
    // 2. Prediction: constant velocity slowed by the rolling deceleration.
    double speed = std::hypot(m[2], m[3]);
    double new_speed = std::max(speed - a * dt, 0.0);
    double t_move = speed > 0 ? std::min(dt, speed / a) : 0.0;
    double ratio = speed > 1e-6 ? 1.0 / speed : 0.0;
    double travel = speed * t_move - 0.5 * a * t_move * t_move;
    m[0] += m[2] * ratio * travel;
    m[1] += m[3] * ratio * travel;
    m[2] *= new_speed * ratio;
    m[3] *= new_speed * ratio;
    // P = F P F^T with F = I + dt (x <- vx, y <- vy).
    for (int y = 0; y < 4; ++y) P[0][y] += dt * P[2][y], P[1][y] += dt * P[3][y];
    for (int x = 0; x < 4; ++x) P[x][0] += dt * P[x][2], P[x][1] += dt * P[x][3];
    P[0][0] += 4.0;
    P[1][1] += 4.0;
    P[2][2] += 40.0 * 40.0;
    P[3][3] += 40.0 * 40.0;
    // 3. Update with the percept, if any.
    bool took = false;
    if (b(r, kPerceptSeen) > 0) {
      double zx = b(r, kPX), zy = b(r, kPY);
      double d = std::max(b(r, kPDistance), 1.0), bear = b(r, kPBearing);
      double sr = b(r, kPDistanceSd), st = d * b(r, kPBearingSd);
      double cb = std::cos(bear), sb = std::sin(bear);
      double R00 = cb * cb * sr * sr + sb * sb * st * st, R11 = sb * sb * sr * sr + cb * cb * st * st;
      double R01 = cb * sb * (sr * sr - st * st);
      // The gain and the innovation for the current P and m.
      double K[4][2], nx = 0, ny = 0, maha = 0;
      auto gain = [&] {
        double S00 = P[0][0] + R00, S01 = P[0][1] + R01, S11 = P[1][1] + R11;
        double det = S00 * S11 - S01 * S01;
        double I00 = S11 / det, I01 = -S01 / det, I11 = S00 / det;
        for (int x = 0; x < 4; ++x) {
          K[x][0] = P[x][0] * I00 + P[x][1] * I01;
          K[x][1] = P[x][0] * I01 + P[x][1] * I11;
        }
        nx = zx - m[0], ny = zy - m[1];
        maha = mahalanobis2(nx, ny, S00, S01, S11);
      };
      gain();
      bool lost = P[0][0] + P[1][1] > kLostVariance;
      took = !lost && maha <= kGate &&
             std::hypot(K[2][0] * nx + K[2][1] * ny, K[3][0] * nx + K[3][1] * ny) <= kSpeedJump;
      double since = now - last_z_ms.data()[r];
      double q = kConfirmSpeed * since / 1000.0;
      if (!took && since <= kConfirmMs &&
          mahalanobis2(zx - lz[0], zy - lz[1], 2 * R00 + q * q, 2 * R01, 2 * R11 + q * q) <= kConfirmGate) {
        // Restart at the previous percept, the ball at rest there with a velocity prior of
        // kRestartSpeedSd, moved on by the time between the two; the update adds this one.
        double t = since / 1000.0, pv = kRestartSpeedSd * kRestartSpeedSd;
        m[0] = lz[0], m[1] = lz[1], m[2] = 0, m[3] = 0;
        for (int x = 0; x < 4; ++x)
          for (int y = 0; y < 4; ++y) P[x][y] = 0;
        P[0][0] = R00 + t * t * pv, P[1][1] = R11 + t * t * pv, P[0][1] = P[1][0] = R01;
        P[0][2] = P[2][0] = P[1][3] = P[3][1] = t * pv;
        P[2][2] = P[3][3] = pv;
        gain();
        took = true;
      } else if (!took && lost) {
        m[0] = zx, m[1] = zy, m[2] = 0, m[3] = 0;  // where to look; still lost until confirmed
      }
      if (took) {
        for (int x = 0; x < 4; ++x) m[x] += K[x][0] * nx + K[x][1] * ny;
        double top[2][4];
        for (int y = 0; y < 4; ++y) top[0][y] = P[0][y], top[1][y] = P[1][y];
        for (int x = 0; x < 4; ++x)
          for (int y = 0; y < 4; ++y) P[x][y] -= K[x][0] * top[0][y] + K[x][1] * top[1][y];
      }
      // Only a percept the filter could not explain waits for confirmation.
      lz[0] = zx, lz[1] = zy;
      last_z_ms.data()[r] = took ? -1e9 : now;
    }
    publish_ball(b, r, m[0], m[1], m[2], m[3], P[0][0] + P[1][1], -1.0, kicked.data()[r], now,
                 params.data(), took);
  }
}

// ------------------------------------------------------------------------------- team

// Message layout, as team_model.py's M_* constants.
enum Message { kSent, kMX, kMY, kMAngle, kMBallX, kMBallY, kMBallAge, kMBallVar, kMRole, kMTtb,
               kMPassing, kMTarget, kMessageFields };

// Delivers messages sent `latency` frames ago: each (receiver, sender) pair of mates draws one
// uniform from the world's communication stream (all pairs, in row order, as numpy's
// random((n, n))); a message is lost below `loss` or when the sender is off the field.
void deliver(F64 inbox, CF64 sent, CBool mates, CBool removed, double loss, std::uint64_t stream,
             Bool arrived) {
  std::size_t n = removed.size();
  if (inbox.size() != n * n * kMessageFields || sent.size() != n * kMessageFields ||
      mates.size() != n * n || arrived.size() != n * n)
    throw nb::value_error("deliver: array shapes do not match");
  Stream s(stream);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      bool ok = s.uniform() >= loss && mates.data()[i * n + j] && !removed.data()[j];
      arrived.data()[i * n + j] = ok;
      if (ok)
        for (int f = 0; f < kMessageFields; ++f)
          inbox.data()[(i * n + j) * kMessageFields + f] = sent.data()[j * kMessageFields + f];
    }
}

enum TeamColumn { kTPoseX, kTSeeing, kTBestTtb, kTBehind, kTIncoming, kTeamColumns };
const char* const kTeamColumnNames[] = {"RobotPose.x", "TeamInfo.mates_seeing_ball",
                                        "TeamInfo.best_mate_time_to_ball", "TeamInfo.mates_behind_me",
                                        "TeamInfo.pass_incoming"};

// Team inputs from the mates' last messages (fresh: under 2 s old): how many mates see the
// ball, the best field-player mate's time to the ball, field-player mates behind, and whether a
// mate announces a pass to this robot. (The team ball and the pass partners are modules of
// their own.)
void team_model(Matrix matrix, CI64 cols, CI64 robots, CF64 inbox, CBool mates, CI64 numbers, double now) {
  check_columns(cols, kTeamColumns, matrix);
  std::size_t n = numbers.size();
  check_robots(robots, n);
  if (inbox.size() != n * n * kMessageFields || mates.size() != n * n)
    throw nb::value_error("team_model: array shapes do not match");
  Board b(matrix, cols);
  const double inf = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < robots.size(); ++i) {
    std::int64_t r = robots.data()[i];
    const double* box = inbox.data() + r * n * kMessageFields;
    double px = b(r, kTPoseX), ttb = inf;
    int seeing_ball = 0, behind = 0, incoming = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const double* msg = box + j * kMessageFields;
      if (!mates.data()[r * n + j] || now - msg[kSent] >= 2000) continue;
      if (msg[kMBallAge] < 1000) ++seeing_ball;
      if (numbers.data()[j] != 1) {   // field players: not the goalie
        ttb = std::min(ttb, msg[kMTtb]);
        if (msg[kMX] < px) ++behind;
      }
      if (msg[kMPassing] > 0 && msg[kMTarget] == static_cast<double>(r)) incoming = 1;
    }
    b(r, kTSeeing) = seeing_ball;
    b(r, kTBestTtb) = ttb < inf ? ttb : 100000.0;
    b(r, kTBehind) = behind;
    b(r, kTIncoming) = incoming;
  }
}

struct SelfLocator {
  Matrix matrix; CI64 cols; CF64 pose; F64 error; CU64 streams; CF64 params;
  void run(CI64 robots) { self_locate(matrix, cols, robots, pose, error, streams, params); }
};
struct KalmanBallModel {
  Matrix matrix; CI64 cols; F64 mean, cov, last_z, last_z_ms; CBool kicked; double dt; CF64 params;
  void run(CI64 robots, double now) {
    kalman_ball_model(matrix, cols, robots, mean, cov, last_z, last_z_ms, kicked, now, dt, params);
  }
};
struct TeamModel {
  Matrix matrix; CI64 cols; CF64 inbox; CBool mates; CI64 numbers;
  void run(CI64 robots, double now) { team_model(matrix, cols, robots, inbox, mates, numbers, now); }
};

}  // namespace

void bind_modeling(nb::module_& m) {
  m.attr("POSE_COLUMNS") = names(kPoseColumnNames);
  m.attr("POSE_PARAMS") = names(kPoseParamNames);
  m.attr("BALL_MODEL_COLUMNS") = names(kBallColumnNames);
  m.attr("BALL_MODEL_PARAMS") = names(kBallParamNames);
  m.attr("TEAM_COLUMNS") = names(kTeamColumnNames);
  nb::class_<SelfLocator>(m, "SelfLocator", "RobotPose rows: truth in the own frame plus error")
      .def(nb::init<Matrix, CI64, CF64, F64, CU64, CF64>())
      .def("run", &SelfLocator::run);
  nb::class_<KalmanBallModel>(m, "KalmanBallModel", "a Kalman filter step per robot, then BallModel")
      .def(nb::init<Matrix, CI64, F64, F64, F64, F64, CBool, double, CF64>())
      .def("run", &KalmanBallModel::run);
  nb::class_<TeamModel>(m, "TeamModel", "TeamInfo rows from the robots' inboxes")
      .def(nb::init<Matrix, CI64, CF64, CBool, CI64>())
      .def("run", &TeamModel::run);
  m.def("ball_publish", &ball_publish, "BallModel rows from estimates (x, y, vx, vy, variance, mode)");
  m.def("deliver", &deliver, "team messages of `latency` frames ago into the inbox, with loss");
}

}  // namespace xabsl_sim
