// Sensing and motion kernels: odometry and joint readings (SensorData), and the walking engine's
// frame step (special actions started and finished, walk requests through the path planner or
// walking around the ball, the profile's limits, head joints at their speed).
#include "kernels.h"

namespace xabsl_sim {
namespace {

enum SenseColumn { kPan, kTilt, kNod, kHeadSpeed, kOdoX, kOdoY, kOdoRot, kFallen, kGrabbed,
                   kGrabZone, kSenseColumns };
const char* const kSenseColumnNames[] = {
    "SensorData.head_pan", "SensorData.head_tilt", "SensorData.head_nod", "SensorData.head_speed",
    "SensorData.odometry_x", "SensorData.odometry_y", "SensorData.odometry_rot", "SensorData.fallen",
    "SensorData.ball_grabbed", "SensorData.in_grab_zone"};
enum SenseParam { kNoiseTrans, kNoiseRot, kSGrabDistance, kSGrabAngle, kSFrameMs, kSenseParams };
const char* const kSenseParamNames[] = {"robot.odometry_noise_translation",
                                        "robot.odometry_noise_rotation", "robot.grab_distance",
                                        "robot.grab_angle", "timing.frame_ms"};

// SensorData of every robot. Odometry is the true motion since the last frame in the robot's
// frame of then, with multiplicative noise (three normals per robot and frame); a robot that was
// pushing into another robot (`contact_ms` > 0) slips: its legs walked as commanded (`walk`, the
// walk speed in the robot frame) while its body moved less, and the odometry reports the walk. A
// robot placed by the referee or the API (moved more than 300 mm) reports none. `prev` becomes
// `pose`.
void sense(Matrix matrix, CI64 cols, CF64 pose, F64 prev, CF64 head, CF64 head_speed, CBool fallen,
           CF64 walk, CF64 contact_ms, std::int64_t holder, CF64 ball, CU64 streams, CF64 params) {
  check_columns(cols, kSenseColumns, matrix);
  std::size_t n = pose.shape(0);
  if (pose.size() != 3 * n || prev.size() != 3 * n || head.size() != 3 * n ||
      head_speed.size() != n || fallen.size() != n || walk.size() != 3 * n ||
      contact_ms.size() != n || streams.size() != n || ball.size() < 2 ||
      params.size() != kSenseParams || matrix.shape(0) != n)
    throw nb::value_error("sense: array shapes do not match");
  Board b(matrix, cols);
  const double* p = params.data();
  for (std::size_t r = 0; r < n; ++r) {
    const double* t = pose.data() + 3 * r;
    double* q = prev.data() + 3 * r;
    double dx = t[0] - q[0], dy = t[1] - q[1];
    double c = std::cos(q[2]), s = std::sin(q[2]);
    double ox = c * dx + s * dy, oy = -s * dx + c * dy;
    double orot = std::fmod(t[2] - q[2] + kPi, kTwoPi);
    if (orot < 0) orot += kTwoPi;
    orot -= kPi;
    bool teleported = std::hypot(dx, dy) > 300.0;
    if (contact_ms.data()[r] > 0) {
      const double* w = walk.data() + 3 * r;
      double s_frame = p[kSFrameMs] / 1000.0;
      ox = w[0] * s_frame, oy = w[1] * s_frame, orot = w[2] * s_frame;
    }
    double z[3];
    Stream(streams.data()[r]).normals(z, 3);
    std::int64_t i = static_cast<std::int64_t>(r);
    b(i, kOdoX) = teleported ? 0.0 : ox * (1 + p[kNoiseTrans] * z[0]);
    b(i, kOdoY) = teleported ? 0.0 : oy * (1 + p[kNoiseTrans] * z[1]);
    b(i, kOdoRot) = teleported ? 0.0 : orot * (1 + p[kNoiseRot] * z[2]);
    q[0] = t[0], q[1] = t[1], q[2] = t[2];
    b(i, kPan) = head.data()[3 * r], b(i, kTilt) = head.data()[3 * r + 1], b(i, kNod) = head.data()[3 * r + 2];
    b(i, kHeadSpeed) = head_speed.data()[r];
    b(i, kFallen) = fallen.data()[r];
    b(i, kGrabbed) = i == holder;
    double bx = ball.data()[0] - t[0], by = ball.data()[1] - t[1];
    double cr = std::cos(t[2]), sr = std::sin(t[2]);
    double rx = cr * bx + sr * by, ry = -sr * bx + cr * by;
    b(i, kGrabZone) = std::hypot(rx, ry) < p[kSGrabDistance] && std::fabs(std::atan2(ry, rx)) < p[kSGrabAngle];
  }
}

// ------------------------------------------------------------------------------- motion

enum MotionColumn {
  kType, kWalkX, kWalkY, kWalkRot, kReqPan, kReqTilt, kReqNod, kTargetX, kTargetY, kTargetAngle,
  kTargetSpeed, kPlanner, kAroundDirection, kAroundDistance, kAround, kPoseX, kPoseY, kPoseAngle,
  kBallDistance, kBallAngle, kSide, kInfoType, kInfoStart, kInfoEnd, kMotionColumns
};
const char* const kMotionColumnNames[] = {
    "MotionRequest.type", "MotionRequest.walk_x", "MotionRequest.walk_y", "MotionRequest.walk_rot",
    "MotionRequest.pan", "MotionRequest.tilt", "MotionRequest.nod", "MotionRequest.target_x",
    "MotionRequest.target_y", "MotionRequest.target_angle", "MotionRequest.target_speed",
    "MotionRequest.planner", "MotionRequest.around_direction", "MotionRequest.around_distance",
    "MotionRequest.around", "RobotPose.x", "RobotPose.y", "RobotPose.angle", "BallModel.distance",
    "BallModel.angle", "GameInfo.side", "MotionInfo.type", "MotionInfo.action_start_ms",
    "MotionInfo.action_end_ms"};
enum MotionParam { kMaxForward, kMaxBackward, kMaxSideways, kMaxTurn, kMaxTurnMoving, kHeadJointSpeed,
                   kFrameMs, kMotionParams };
const char* const kMotionParamNames[] = {"robot.max_forward", "robot.max_backward",
                                         "robot.max_sideways", "robot.max_turn",
                                         "robot.max_turn_moving", "robot.head_speed",
                                         "timing.frame_ms"};
// Motion type codes the kernel needs (their values come from Python's MOTION_TYPES).
enum Code { kStand, kWalk, kBlock, kGetUp, kCodes };
const char* const kCodeNames[] = {"stand", "walk", "block", "get_up"};

struct MotionState {
  double* target;
  std::int64_t *action, *start, *end, *contact_at;
  bool* contact_done;
  double *last_request, *head, *head_speed;
};

// Walking to a field position (own frame) around the other robots (true positions: a perfect
// obstacle model), repelled within 500 mm; far away it faces the way, near it turns to the
// wanted heading.
void planner(const Board& b, std::int64_t r, const double* world_pose, const bool* removed,
             std::size_t n, double out[3]) {
  double px = b(r, kPoseX), py = b(r, kPoseY), heading = b(r, kPoseAngle), side = b(r, kSide);
  double dx = b(r, kTargetX) - px, dy = b(r, kTargetY) - py;
  double dist = std::hypot(dx, dy);
  double push_x = 0, push_y = 0;
  for (std::size_t j = 0; j < n; ++j) {
    if (static_cast<std::int64_t>(j) == r || removed[j]) continue;   // not repelled by itself
    double ox = side * world_pose[3 * j] - px, oy = side * world_pose[3 * j + 1] - py;
    double od = std::hypot(ox, oy);
    if (od > 1.0 && od < 500.0) {
      double push = (500.0 - od) / 500.0 / std::max(od, 1.0);
      push_x += push * ox, push_y += push * oy;
    }
  }
  double ux = dx / std::max(dist, 1.0) - push_x * 1.5, uy = dy / std::max(dist, 1.0) - push_y * 1.5;
  double direction = std::atan2(uy, ux);
  double speed = std::min(b(r, kTargetSpeed), std::max(dist * 1.5, 0.0));
  double rel = wrap(direction - heading);
  double face = dist > 500.0 ? direction : b(r, kTargetAngle);
  double slow = clip(1.0 - std::fabs(rel) / kPi, 0.2, 1.0);
  out[0] = speed * std::cos(rel) * slow;
  out[1] = speed * std::sin(rel) * slow;
  out[2] = clip(2.0 * wrap(face - heading), -3.0, 3.0);
}

// Walking sideways around the ball, keeping it in front, until facing the wanted direction.
void around(const Board& b, std::int64_t r, double out[3]) {
  double diff = wrap(b(r, kAroundDirection) - b(r, kPoseAngle));
  double sign = diff > 0 ? 1.0 : (diff < 0 ? -1.0 : 0.0);
  out[0] = clip((b(r, kBallDistance) - b(r, kAroundDistance)) * 1.5, -100.0, 150.0);
  out[1] = -sign * std::min(std::fabs(diff) * 300.0, 150.0);
  out[2] = clip(2.0 * b(r, kBallAngle) + 0.8 * diff, -2.0, 2.0);
}

// The motion's frame for `robots`: special actions end and start (a new request, or a repeated
// one 200 ms after the last ended; get up only when fallen or newly asked), then walk targets
// within the limits (translation inside an ellipse, turning slower the faster the robot walks;
// zero while an action runs, fallen, off the field or not walking), head joints towards the
// request at the joint speed, and MotionInfo. `actions` rows: (special, duration ms, contact ms)
// per motion code.
void motion_frame(Matrix matrix, CI64 cols, CI64 robots, F64 target, I64 action,
                  I64 start,
                  I64 end,
                  I64 contact_at, Bool contact_done,
                  F64 last_request, F64 head, F64 head_speed, CF64 world_pose, CBool removed, Bool fallen,
                  Bool blocking, CF64 actions, CI64 codes, CF64 limits, CU64 streams, std::int64_t now,
                  CF64 params) {
  check_columns(cols, kMotionColumns, matrix);
  std::size_t n = world_pose.shape(0);
  check_robots(robots, n);
  if (target.size() != 3 * n || action.size() != n || start.size() != n || end.size() != n ||
      contact_at.size() != n || contact_done.size() != n || last_request.size() != n ||
      head.size() != 3 * n || head_speed.size() != n || removed.size() != n || fallen.size() != n ||
      blocking.size() != n || streams.size() != n || actions.shape(1) != 3 ||
      codes.size() != kCodes || limits.size() != 6 || params.size() != kMotionParams)
    throw nb::value_error("motion_frame: array shapes do not match");
  Board b(matrix, cols);
  const double* p = params.data();
  const std::int64_t* code = codes.data();
  const std::int64_t kinds = static_cast<std::int64_t>(actions.shape(0));
  const double frame_s = p[kFrameMs] / 1000.0;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    std::int64_t r = robots.data()[i];
    std::int64_t& act = action.data()[r];
    std::int64_t k = static_cast<std::int64_t>(b(r, kType));
    if (k < 0 || k >= kinds) k = code[kStand];
    if (act >= 0 && now >= end.data()[r]) {          // the running action ends
      if (act == code[kBlock]) blocking.data()[r] = false;
      if (act == code[kGetUp] && fallen.data()[r] && Stream(streams.data()[r]).uniform() < 0.9)
        fallen.data()[r] = false;
      act = -1;
    }
    const double* spec = actions.data() + 3 * k;
    if (spec[0] > 0 && act < 0 && !removed.data()[r]) {
      bool repeated = last_request.data()[r] == static_cast<double>(k);
      if ((!repeated || now >= end.data()[r] + 200) && (k != code[kGetUp] || fallen.data()[r] || !repeated)) {
        act = k;
        start.data()[r] = now;
        end.data()[r] = now + static_cast<std::int64_t>(spec[1]);
        contact_done.data()[r] = false;
        contact_at.data()[r] = now + static_cast<std::int64_t>(spec[2]);
        if (k == code[kBlock]) blocking.data()[r] = true;
      }
    }
    last_request.data()[r] = static_cast<double>(k);
    // Walking.
    double w[3] = {b(r, kWalkX), b(r, kWalkY), b(r, kWalkRot)};
    bool plan = b(r, kPlanner) > 0, round = b(r, kAround) > 0;
    if (plan) planner(b, r, world_pose.data(), removed.data(), n, w);
    if (round) around(b, r, w);
    bool walking = k == code[kWalk] || plan || round;
    bool locked = act >= 0 || fallen.data()[r] || removed.data()[r] || !walking;
    double wx = w[0] >= 0 ? std::min(w[0], p[kMaxForward]) : std::max(w[0], -p[kMaxBackward]);
    double wy = clip(w[1], -p[kMaxSideways], p[kMaxSideways]);
    double frac = std::hypot(wx >= 0 ? wx / p[kMaxForward] : wx / p[kMaxBackward], wy / p[kMaxSideways]);
    double over = std::max(frac, 1.0);
    wx /= over, wy /= over;
    double turn_max = p[kMaxTurn] - (p[kMaxTurn] - p[kMaxTurnMoving]) * std::min(frac, 1.0);
    double wr = clip(w[2], -turn_max, turn_max);
    double* t = target.data() + 3 * r;
    t[0] = locked ? 0.0 : wx, t[1] = locked ? 0.0 : wy, t[2] = locked ? 0.0 : wr;
    // Head joints follow the requests at the joint speed.
    double step = p[kHeadJointSpeed] * frame_s, fastest = 0;
    const int req[3] = {kReqPan, kReqTilt, kReqNod};
    for (int j = 0; j < 3; ++j) {
      double want = clip(b(r, req[j]), limits.data()[2 * j], limits.data()[2 * j + 1]);
      double delta = clip(want - head.data()[3 * r + j], -step, step);
      head.data()[3 * r + j] += delta;
      fastest = std::max(fastest, std::fabs(delta));
    }
    head_speed.data()[r] = fastest / frame_s;
    b(r, kInfoType) = static_cast<double>(act >= 0 ? act : (locked ? code[kStand] : code[kWalk]));
    b(r, kInfoStart) = static_cast<double>(start.data()[r]);
    b(r, kInfoEnd) = static_cast<double>(end.data()[r]);
  }
}

struct Sensing {
  Matrix matrix; CI64 cols; CF64 pose; F64 prev; CF64 head, head_speed; CBool fallen;
  CF64 walk, contact_ms; CF64 ball; CU64 streams; CF64 params;
  void run(std::int64_t holder) {
    sense(matrix, cols, pose, prev, head, head_speed, fallen, walk, contact_ms, holder, ball, streams,
          params);
  }
};
struct MotionFrame {
  Matrix matrix; CI64 cols; F64 target; I64 action, start, end, contact_at; Bool contact_done;
  F64 last_request, head, head_speed; CF64 world_pose; CBool removed; Bool fallen, blocking;
  CF64 actions; CI64 codes; CF64 limits; CU64 streams; CF64 params;
  void run(CI64 robots, std::int64_t now) {
    motion_frame(matrix, cols, robots, target, action, start, end, contact_at, contact_done,
                 last_request, head, head_speed, world_pose, removed, fallen, blocking, actions, codes,
                 limits, streams, now, params);
  }
};

}  // namespace

void bind_motion(nb::module_& m) {
  m.attr("SENSE_COLUMNS") = names(kSenseColumnNames);
  m.attr("SENSE_PARAMS") = names(kSenseParamNames);
  m.attr("MOTION_COLUMNS") = names(kMotionColumnNames);
  m.attr("MOTION_PARAMS") = names(kMotionParamNames);
  m.attr("MOTION_CODES") = names(kCodeNames);
  nb::class_<Sensing>(m, "Sensing", "SensorData of every robot (odometry with noise, joints, flags)")
      .def(nb::init<Matrix, CI64, CF64, F64, CF64, CF64, CBool, CF64, CF64, CF64, CU64, CF64>())
      .def("run", &Sensing::run);
  nb::class_<MotionFrame>(m, "MotionFrame", "the motion's frame: special actions, walk targets, head")
      .def(nb::init<Matrix, CI64, F64, I64, I64, I64, I64, Bool, F64, F64, F64, CF64, CBool, Bool, Bool,
                    CF64, CI64, CF64, CU64, CF64>())
      .def("run", &MotionFrame::run);
}

}  // namespace xabsl_sim
