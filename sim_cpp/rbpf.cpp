// The Rao-Blackwellised particle filter ball model (solution `rbpf`, docs/ball-model.md): a
// particle is a motion mode, a Kalman filter over the ball (x, y, vx, vy) relative to the robot
// and a weight. Each frame, per robot:
//
//  1. odometry moves every mean and covariance, with noise in proportion to what was walked;
//  2. every particle has up to three children, one per mode it can go to, with the probabilities
//     of the design's matrices chosen by the action the robot executed last frame and by
//     geometry (enumerated, not sampled: resampling prunes them);
//  3. each child is predicted by its mode's motion model, and the chin sensor weighs its mode;
//  4. with a percept: a Kalman update of every child, weights times the innovation likelihood,
//     new particles at the percept and the re-inserted lost mass; without one (the reduced
//     model): stopped and manipulated children go to the lost mass `p_lost`, and particles the
//     camera should see but does not lose weight (negative information);
//  5. low-variance resampling when N_eff < N/2 (one uniform from the robot's `ball_model`
//     stream), the cap of N, merging of agreeing particles of one mode;
//  6. the best cluster and the mode of the largest summed weight are published.
//
// The state lives in the solution's numpy arrays (snapshots), packed heaviest first; weight 0
// marks an empty slot, and empty slots are kept zero.
#include <algorithm>
#include <limits>
#include <vector>

#include "kernels.h"

namespace xabsl_sim {
namespace {

enum Mode { kNone = 0, kGrabbed = 1, kKicked = 2, kStopped = 3, kManipulated = 4, kModes };  // BALL_MODES

enum Column {
  kOdoX, kOdoY, kOdoRot, kChin, kPan, kTilt, kNod, kSeen, kZX, kZY, kZDistance, kZBearing,
  kZDistanceSd, kZBearingSd, kAction, kActionStart, kColumns
};
const char* const kColumnNames[] = {
    "SensorData.odometry_x", "SensorData.odometry_y", "SensorData.odometry_rot", "SensorData.ball_grabbed",
    "SensorData.head_pan", "SensorData.head_tilt", "SensorData.head_nod", "BallPercept.seen",
    "BallPercept.x", "BallPercept.y", "BallPercept.distance", "BallPercept.bearing",
    "BallPercept.distance_sd", "BallPercept.bearing_sd", "MotionInfo.type", "MotionInfo.action_start_ms"};

// Profile figures, by dotted name.
enum Param {
  kDecel, kBallRadius, kMaxSpeed, kDiscRadius, kBodyWidth, kTorsoFront, kGrabDistance, kGrabAngle,
  kHoldDistance, kOdoTranslation, kOdoRotation, kCamHeight, kHfov, kVfov, kBallMax, kPDetect,
  kPDetectFar, kFalsePositive, kFrameMs, kStepMs, kParams
};
const char* const kParamNames[] = {
    "ball.deceleration", "ball.radius", "ball.max_speed", "robot.disc_radius", "robot.body_width",
    "robot.torso_front", "robot.grab_distance", "robot.grab_angle", "robot.grab_hold_distance",
    "robot.odometry_noise_translation", "robot.odometry_noise_rotation", "camera.height", "camera.hfov",
    "camera.vfov", "camera.ball_max_distance", "noise.p_detect", "noise.p_detect_far",
    "noise.false_positive_rate", "timing.frame_ms", "timing.physics_step_ms"};

// The filter's own figures: the fields of RbpfParameters (rbpf.py), by name.
enum Tuning {
  kParticles, kToStopped, kToManipulated, kToStoppedNear, kObstacleMargin, kGrabTakes, kKickHits,
  kKeepGrabbed, kChinAgrees, kPositionNoise, kVelocityNoise, kStoppedSd, kManipulatedSd, kUnknownSpeedSd,
  kGrabbedSd, kKickSpread, kSpawnWeight, kRollingSpawnMs, kRollingSpeedSd, kMergeDistance, kMergeSpeed,
  kClusterRadius, kClutterArea, kTunings
};
const char* const kTuningNames[] = {
    "particles", "to_stopped", "to_manipulated", "to_stopped_near_obstacle", "obstacle_margin",
    "grab_takes", "kick_hits", "keep_grabbed", "chin_agrees", "position_noise", "velocity_noise",
    "stopped_position_sd", "manipulated_position_sd", "unknown_speed_sd", "grabbed_sd", "kick_spread",
    "spawn_weight", "rolling_spawn_ms", "rolling_spawn_speed_sd", "merge_distance", "merge_speed",
    "cluster_radius", "clutter_area"};

// A row per motion.type code: what the action does to the ball.
enum ActionField {
  kContactMs, kIsKick, kIsGrab, kZoneX, kZoneHalfX, kZoneHalfY, kDirection, kSpeed, kSpeedSd,
  kDirectionSd, kActionFields
};
const char* const kActionFieldNames[] = {
    "contact_ms", "kick", "grab", "zone_x", "zone_half_length", "zone_half_width", "direction",
    "speed", "speed_sd", "direction_sd"};

template <std::size_t N>
constexpr std::size_t count(const char* const (&)[N]) { return N; }
static_assert(count(kColumnNames) == kColumns && count(kParamNames) == kParams &&
              count(kTuningNames) == kTunings && count(kActionFieldNames) == kActionFields,
              "a name for every index");

struct Particle {
  int mode;
  double m[4];
  double c[4][4];
  double w;
};

// A ball state after `dt` seconds of rolling with constant deceleration; a ball that would
// reverse stops.
void roll(double* m, double dt, double a) {
  double speed = std::hypot(m[2], m[3]);
  double t_move = std::min(dt, speed / a);
  double unit = speed > 1e-6 ? 1.0 / speed : 0.0;
  double travel = speed * t_move - 0.5 * a * t_move * t_move;
  m[0] += m[2] * unit * travel;
  m[1] += m[3] * unit * travel;
  double scale = std::max(speed - a * dt, 0.0) * unit;
  m[2] *= scale;
  m[3] *= scale;
}

// The velocity rows and columns of a covariance replaced by an isotropic variance.
void reset_velocity(double (*c)[4], double variance) {
  for (int i = 0; i < 4; ++i)
    for (int j = 2; j < 4; ++j) c[i][j] = c[j][i] = 0.0;
  c[2][2] = c[3][3] = variance;
}

class RbpfBallModel {
 public:
  RbpfBallModel(Matrix matrix, CI64 ball_cols, CI64 cols, I64 mode, F64 mean, F64 cov, F64 weight,
                F64 p_lost, F64 last_z, I64 last_z_ms, CF64 robot_seen, CF64 robot_distance,
                CF64 robot_bearing, CBool kicked, CU64 streams, CF64 ball_params, CF64 params,
                CF64 tuning, CF64 actions)
      : matrix_(matrix), ball_cols_(ball_cols), cols_(cols), in_(matrix_, cols_), out_(matrix_, ball_cols_),
        mode_(mode), mean_(mean), cov_(cov), weight_(weight), p_lost_(p_lost), last_z_(last_z),
        last_z_ms_(last_z_ms),
        robot_seen_(robot_seen), robot_distance_(robot_distance), robot_bearing_(robot_bearing),
        kicked_(kicked), streams_(streams), ball_params_(ball_params), params_(params), tuning_(tuning),
        actions_(actions) {
    check_ball(matrix, ball_cols, ball_params);
    check_columns(cols, kColumns, matrix);
    n_ = matrix.shape(0);
    if (weight.ndim() != 2 || weight.shape(0) != n_)
      throw nb::value_error("RbpfBallModel: weight must be (robots, particles)");
    slots_ = weight.shape(1);
    if (mode.size() != n_ * slots_ || mean.size() != 4 * n_ * slots_ || cov.size() != 16 * n_ * slots_ ||
        p_lost.size() != n_ || last_z.size() != 2 * n_ || last_z_ms.size() != n_ ||
        robot_seen.size() != n_ * n_ || robot_distance.size() != n_ * n_ ||
        robot_bearing.size() != n_ * n_ || kicked.size() != n_ || streams.size() != n_)
      throw nb::value_error("RbpfBallModel: state and percept arrays must have a row per robot");
    if (params.size() != kParams || tuning.size() != kTunings)
      throw nb::value_error("RbpfBallModel: wrong parameter count");
    if (tuning.data()[kParticles] != static_cast<double>(slots_))
      throw nb::value_error("RbpfBallModel: the state arrays must have a slot per particle");
    if (actions.ndim() != 2 || actions.shape(1) != kActionFields)
      throw nb::value_error("RbpfBallModel: an action row per motion type");
    codes_ = actions.shape(0);
    std::size_t most = 3 * slots_ + kSpawns;
    particles_.reserve(most);
    parents_.reserve(slots_);
    drawn_.reserve(most);
    leader_.reserve(slots_);
    joined_.reserve(slots_);
  }

  void run(CI64 robots, double now) {
    check_robots(robots, n_);
    for (std::size_t i = 0; i < robots.size(); ++i) step(robots.data()[i], now);
  }

 private:
  static constexpr int kSpawns = 5;   // lying, rolling, unknown speed, re-inserted lost mass, grabbed

  void step(std::int64_t r, double now);
  void move(std::int64_t r, double ox, double oy, double orot);
  void children(std::int64_t r, const double* action, bool kick_now, bool grab_now);
  void predict(Particle& q, const double* action, double ox, double oy, double since) const;
  bool near_obstacle(std::int64_t r, double x, double y) const;
  double not_seen_factor(std::int64_t r, const double* m) const;
  double reduced_model(std::int64_t r, double p_lost);
  void percept(std::int64_t r, double now, double p_lost, double spawn_factor, Particle* spawn);
  double update(Particle& q, double zx, double zy, const double (*R)[2]) const;
  void resample(std::int64_t r);
  void pack();
  void merge();
  void store(std::int64_t r);
  void publish(std::int64_t r, double now) const;

  void drop_empty() {
    auto empty = [](const Particle& q) { return !(q.w > 0); };
    particles_.erase(std::remove_if(particles_.begin(), particles_.end(), empty), particles_.end());
  }
  double p(int k) const { return params_.data()[k]; }
  double t(int k) const { return tuning_.data()[k]; }
  Particle grabbed(double ox, double oy) const {
    double s = t(kGrabbedSd), dt = p(kFrameMs) / 1000.0;
    Particle g{kGrabbed, {p(kHoldDistance), 0.0, ox / dt, oy / dt}, {}, 0.0};
    g.c[0][0] = g.c[1][1] = s * s;
    g.c[2][2] = g.c[3][3] = 4 * s * s;
    return g;
  }

  Matrix matrix_;
  CI64 ball_cols_, cols_;
  Board in_, out_;     // this kernel's inputs; the BallModel outputs
  I64 mode_;
  F64 mean_, cov_, weight_, p_lost_, last_z_;
  I64 last_z_ms_;
  CF64 robot_seen_, robot_distance_, robot_bearing_;
  CBool kicked_;
  CU64 streams_;
  CF64 ball_params_, params_, tuning_, actions_;
  std::size_t n_ = 0, slots_ = 0, codes_ = 0;
  // Scratch of one robot's frame (reused: no allocation per frame).
  std::vector<Particle> parents_, particles_;
  std::vector<std::size_t> drawn_, leader_, joined_;
};

void RbpfBallModel::step(std::int64_t r, double now) {
  const Board& in = in_;
  double ox = in(r, kOdoX), oy = in(r, kOdoY), orot = in(r, kOdoRot);
  bool chin = in(r, kChin) > 0, seen = in(r, kSeen) > 0;
  move(r, ox, oy, orot);

  // The action executed last frame touched the ball's place when its contact time, rounded up
  // to a physics step, fell in that frame.
  static const double kNoAction[kActionFields] = {-1, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  double code = in(r, kAction);
  const double* action = code >= 0 && code < static_cast<double>(codes_)
                             ? actions_.data() + static_cast<std::size_t>(code) * kActionFields
                             : kNoAction;
  double step_ms = p(kStepMs), contact = action[kContactMs];
  double fired = std::ceil((in(r, kActionStart) + contact) / step_ms) * step_ms;
  bool happened = contact >= 0 && fired >= now - p(kFrameMs) && fired < now;
  bool kick_now = happened && action[kIsKick] > 0, grab_now = happened && action[kIsGrab] > 0;

  // Children, each predicted by its mode.
  children(r, action, kick_now, grab_now);
  for (Particle& q : particles_) predict(q, action, ox, oy, (now - fired) / 1000.0);

  // The chin sensor measures the mode in every frame (relative likelihoods); the lost ball is
  // a free one.
  double disagree = (1.0 - t(kChinAgrees)) / t(kChinAgrees);
  double kept = 0;
  for (Particle& q : particles_) {
    if ((q.mode == kGrabbed) != chin) q.w *= disagree;
    kept += q.w;
  }
  double p_lost = p_lost_.data()[r];
  double lost_mass = p_lost * (chin ? disagree : 1.0);
  if (kept + lost_mass > 0) p_lost = lost_mass / std::max(lost_mass + (1 - p_lost) * kept, 1e-300);
  for (Particle& q : particles_) q.w /= std::max(kept, 1e-300);

  Particle spawn[kSpawns] = {};
  if (seen) {
    percept(r, now, p_lost, chin ? disagree : 1.0, spawn);
    p_lost = 0;
  } else {
    p_lost = reduced_model(r, p_lost);
  }
  // The chin feels a ball no particle holds: a grabbed particle.
  if (chin && std::none_of(particles_.begin(), particles_.end(),
                           [](const Particle& q) { return q.mode == kGrabbed && q.w > 0; })) {
    double best = 0;
    for (const Particle& q : particles_) best = std::max(best, q.w);
    spawn[4] = grabbed(ox, oy);
    spawn[4].w = std::max(best, 1e-6);
  }
  for (const Particle& s : spawn)
    if (s.w > 0) particles_.push_back(s);
  double total = 0;
  for (const Particle& q : particles_) total += q.w;
  for (Particle& q : particles_) q.w = total > 0 ? q.w / total : 0.0;
  drop_empty();

  resample(r);
  pack();
  merge();
  pack();
  store(r);
  p_lost_.data()[r] = p_lost;
  publish(r, now);
}

// The particles back into the robot's slots, heaviest first; the rest empty.
void RbpfBallModel::store(std::int64_t r) {
  static const Particle kEmpty = {};
  for (std::size_t k = 0; k < slots_; ++k) {
    const Particle& q = k < particles_.size() ? particles_[k] : kEmpty;
    std::size_t slot = r * slots_ + k;
    mode_.data()[slot] = q.mode;
    weight_.data()[slot] = q.w;
    std::copy(q.m, q.m + 4, mean_.data() + 4 * slot);
    std::copy(&q.c[0][0], &q.c[0][0] + 16, cov_.data() + 16 * slot);
  }
}

// Step 4 without a percept (the reduced model): only a percept could confirm stopped and
// manipulated children, so their mass goes to the lost mass; where the camera looks and sees
// nothing, the ball is less likely (not under the chin, though). Returns the new p_lost.
double RbpfBallModel::reduced_model(std::int64_t r, double p_lost) {
  double discarded = 0, sum = 0;
  for (Particle& q : particles_) {
    if (q.mode == kStopped || q.mode == kManipulated) {
      discarded += q.w;
      q.w = 0;
    } else if (q.mode != kGrabbed) {
      q.w *= not_seen_factor(r, q.m);
    }
    sum += q.w;
  }
  for (Particle& q : particles_) q.w /= std::max(sum, 1e-300);
  double held = (1.0 - p_lost) * sum, lost = p_lost + (1.0 - p_lost) * discarded;
  return held + lost > 0 ? lost / std::max(held + lost, 1e-300) : p_lost;
}

// Step 4 with a percept: every child's Kalman update and posterior weight, and the spawns at the
// percept (lying, rolling, unknown speed, the re-inserted lost mass `p_lost`), their weights
// times `spawn_factor` (the chin's word on free balls). Posterior weights are formed in logs:
// the children share 1 - p_lost and are weighed by the percept's likelihood; the spawns (0.1 of
// the best child's prior, 1 when there is none) and the re-inserted mass have the likelihood of
// a ball that could be anywhere in view.
void RbpfBallModel::percept(std::int64_t r, double now, double p_lost, double spawn_factor, Particle* spawn) {
  const Board& in = in_;
  double zx = in(r, kZX), zy = in(r, kZY);
  double d = std::max(in(r, kZDistance), 1.0), b = in(r, kZBearing);
  double sr = in(r, kZDistanceSd), st = d * in(r, kZBearingSd);
  double cb = std::cos(b), sb = std::sin(b);
  double R[2][2];
  R[0][0] = cb * cb * sr * sr + sb * sb * st * st;
  R[1][1] = sb * sb * sr * sr + cb * cb * st * st;
  R[0][1] = R[1][0] = cb * sb * (sr * sr - st * st);
  const double none = -std::numeric_limits<double>::infinity();
  double best = 0;
  for (const Particle& q : particles_) best = std::max(best, q.w);
  double top = none;
  for (Particle& q : particles_) {
    double loglik = update(q, zx, zy, R);
    q.w = q.w > 0 ? std::log(std::max(q.w * (1.0 - p_lost), 1e-300)) + loglik : none;
    top = std::max(top, q.w);
  }
  double* lz = last_z_.data() + 2 * r;
  double since_ms = now - static_cast<double>(last_z_ms_.data()[r]);
  double age = std::max(since_ms / 1000.0, 1e-3);
  double vx = (zx - lz[0]) / age, vy = (zy - lz[1]) / age;
  // Two percepts that imply a speed no ball has (one was false) give no rolling spawn.
  bool rolling = since_ms < t(kRollingSpawnMs) && std::hypot(vx, vy) <= p(kMaxSpeed);
  const int modes[4] = {kNone, kNone, kManipulated, kNone};
  for (int k = 0; k < 4; ++k) {
    Particle& s = spawn[k];
    s.mode = modes[k];
    s.m[0] = zx, s.m[1] = zy;
    s.c[0][0] = R[0][0], s.c[0][1] = R[0][1], s.c[1][0] = R[1][0], s.c[1][1] = R[1][1];
    double v_sd = k == 0 ? t(kVelocityNoise) : t(kUnknownSpeedSd);
    s.c[2][2] = s.c[3][3] = v_sd * v_sd;
  }
  spawn[1].m[2] = vx, spawn[1].m[3] = vy;
  double sd = t(kRollingSpeedSd);
  spawn[1].c[2][2] = 2 * R[0][0] / (age * age) + sd * sd;
  spawn[1].c[3][3] = 2 * R[1][1] / (age * age) + sd * sd;
  double log_area = -std::log(t(kClutterArea));
  double prior = std::log(best > 0 ? t(kSpawnWeight) * best : 1.0) + log_area;
  double reinserted = p_lost > 0 && best > 0 ? std::log(std::max(p_lost, 1e-300)) + log_area : none;
  double logs[kSpawns] = {prior, rolling ? prior : none, prior, reinserted, none};
  for (double v : logs) top = std::max(top, v);
  double total = 0;
  for (Particle& q : particles_) total += (q.w = std::exp(q.w - top));
  for (int k = 0; k < kSpawns; ++k) total += (spawn[k].w = std::exp(logs[k] - top));
  for (Particle& q : particles_) q.w /= total;
  for (int k = 0; k < kSpawns; ++k) spawn[k].w = spawn[k].w / total * spawn_factor;
  lz[0] = zx, lz[1] = zy;
  last_z_ms_.data()[r] = static_cast<std::int64_t>(now);
}

// Step 1: the live particles as parents, seen from where the robot is now; the last percept too.
void RbpfBallModel::move(std::int64_t r, double ox, double oy, double orot) {
  double c = std::cos(-orot), s = std::sin(-orot);
  double walked = std::hypot(ox, oy);
  const double tn = p(kOdoTranslation), rn = p(kOdoRotation);
  parents_.clear();
  for (std::size_t k = 0; k < slots_; ++k) {
    std::size_t slot = r * slots_ + k;
    if (!(weight_.data()[slot] > 0)) continue;
    Particle q;
    q.mode = static_cast<int>(mode_.data()[slot]);
    if (q.mode < 0 || q.mode >= kModes) throw nb::value_error("RbpfBallModel: a particle's mode is out of range");
    q.w = weight_.data()[slot];
    const double* m = mean_.data() + 4 * slot;
    const double* P = cov_.data() + 16 * slot;
    double px = m[0] - ox, py = m[1] - oy;
    q.m[0] = c * px - s * py, q.m[1] = s * px + c * py;
    q.m[2] = c * m[2] - s * m[3], q.m[3] = s * m[2] + c * m[3];
    // cov = Rot P Rot^T, Rot the rotation of both the position and the velocity block.
    const double Rot[4][4] = {{c, -s, 0, 0}, {s, c, 0, 0}, {0, 0, c, -s}, {0, 0, s, c}};
    double T[4][4];
    for (int x = 0; x < 4; ++x)
      for (int y = 0; y < 4; ++y) {
        double sum = 0;
        for (int k2 = 0; k2 < 4; ++k2) sum += Rot[x][k2] * P[4 * k2 + y];
        T[x][y] = sum;
      }
    for (int x = 0; x < 4; ++x)
      for (int y = 0; y < 4; ++y) {
        double sum = 0;
        for (int k2 = 0; k2 < 4; ++k2) sum += T[x][k2] * Rot[y][k2];
        q.c[x][y] = sum;
      }
    double dist = std::hypot(q.m[0], q.m[1]);
    double noise = (tn * walked) * (tn * walked) + (rn * orot * dist) * (rn * orot * dist);
    q.c[0][0] += noise;
    q.c[1][1] += noise;
    parents_.push_back(q);
  }
  double* lz = last_z_.data() + 2 * r;
  double px = lz[0] - ox, py = lz[1] - oy;
  lz[0] = c * px - s * py, lz[1] = s * px + c * py;
}

// Step 2: up to three children per parent with the probabilities of the mode transitions (a
// child of probability 0 is left out); each child starts as a copy of its parent.
void RbpfBallModel::children(std::int64_t r, const double* action, bool kick_now, bool grab_now) {
  particles_.clear();
  double cx = action[kZoneX], hx = action[kZoneHalfX], hy = action[kZoneHalfY];
  bool push = kick_now && hy == 0;   // a chest push: the kick of a grabbed ball
  for (const Particle& parent : parents_) {
    int cmode[3];
    double cprob[3];
    if (parent.mode == kGrabbed) {
      cmode[0] = kGrabbed, cmode[1] = kNone, cmode[2] = kKicked;
      cprob[0] = push ? 1 - t(kKickHits) : t(kKeepGrabbed);
      cprob[1] = push ? 0.0 : 1 - t(kKeepGrabbed);
      cprob[2] = push ? t(kKickHits) : 0.0;
    } else {
      double bx = parent.m[0], by = parent.m[1];
      // Kick zone: normalised distance from its centre (1 at the edge); a graze up to 1.5.
      double d = std::max(std::fabs(bx - cx) / std::max(hx, 1e-9), std::fabs(by) / std::max(hy, 1e-9));
      double p_kick = 0.0;
      if (kick_now && hy > 0) p_kick = d <= 1.0 ? t(kKickHits) : (d <= 1.5 ? t(kKickHits) / 2 : 0.0);
      bool in_grab = std::hypot(bx, by) < p(kGrabDistance) && std::fabs(std::atan2(by, bx)) < p(kGrabAngle);
      double p_grab = grab_now && in_grab ? t(kGrabTakes) : 0.0;
      double p_stop = near_obstacle(r, bx, by) ? t(kToStoppedNear) : t(kToStopped);
      double event = std::max(p_kick, p_grab);
      cmode[0] = kNone;
      cmode[1] = p_kick > 0 ? kKicked : (p_grab > 0 ? kGrabbed : kStopped);
      cmode[2] = kManipulated;
      cprob[0] = event > 0 ? 1 - event : 1 - p_stop - t(kToManipulated);
      cprob[1] = event > 0 ? event : p_stop;
      cprob[2] = event > 0 ? 0.0 : t(kToManipulated);
      if (parent.mode == kKicked) cprob[0] = 1.0, cprob[1] = cprob[2] = 0.0;   // rolls on freely
    }
    for (int k = 0; k < 3; ++k) {
      double w = parent.w * cprob[k];
      if (!(w > 0)) continue;
      Particle q = parent;
      q.mode = cmode[k];
      q.w = w;
      particles_.push_back(q);
    }
  }
}

// A ball within reach of the own body or of a robot seen this frame may be stopped by it.
bool RbpfBallModel::near_obstacle(std::int64_t r, double x, double y) const {
  double reach = p(kDiscRadius) + p(kBallRadius) + t(kObstacleMargin);
  if (std::hypot(x, y) < reach) return true;
  for (std::size_t j = 0; j < n_; ++j) {
    std::size_t k = r * n_ + j;
    if (!(robot_seen_.data()[k] > 0)) continue;
    double d = robot_distance_.data()[k], b = robot_bearing_.data()[k];
    if (std::hypot(x - d * std::cos(b), y - d * std::sin(b)) < reach) return true;
  }
  return false;
}

// Step 3: the child `q` (a copy of its moved parent, with its new mode) by its mode's motion model.
void RbpfBallModel::predict(Particle& q, const double* action, double ox, double oy, double since) const {
  const double dt = p(kFrameMs) / 1000.0;
  switch (q.mode) {
    case kNone: {
      roll(q.m, dt, p(kDecel));
      // cov = F cov F^T with F = I + dt (x <- vx, y <- vy), plus the process noise.
      for (int y = 0; y < 4; ++y) q.c[0][y] += dt * q.c[2][y], q.c[1][y] += dt * q.c[3][y];
      for (int x = 0; x < 4; ++x) q.c[x][0] += dt * q.c[x][2], q.c[x][1] += dt * q.c[x][3];
      double pn = t(kPositionNoise), vn = t(kVelocityNoise);
      q.c[0][0] += pn * pn, q.c[1][1] += pn * pn;
      q.c[2][2] += vn * vn, q.c[3][3] += vn * vn;
      break;
    }
    case kGrabbed: {
      Particle g = grabbed(ox, oy);
      std::copy(&g.m[0], &g.m[0] + 4, q.m);
      std::copy(&g.c[0][0], &g.c[0][0] + 16, &q.c[0][0]);
      break;
    }
    case kKicked: {
      // The kick model's velocity from the contact on (a graze at the zone's edge is slower),
      // with the spread of its speed and direction; a chest push starts just ahead of the chest.
      double cx = action[kZoneX], hx = action[kZoneHalfX], hy = action[kZoneHalfY];
      double d = std::max(std::fabs(q.m[0] - cx) / std::max(hx, 1e-9),
                          std::fabs(q.m[1]) / std::max(hy, 1e-9));
      double v = action[kSpeed] * (hy > 0 && d > 1.0 ? 0.3 : 1.0);
      double c = std::cos(action[kDirection]), s = std::sin(action[kDirection]);
      bool push = hy == 0;
      if (push) q.m[0] = p(kTorsoFront) + p(kBallRadius) + 5.0, q.m[1] = 0.0;
      q.m[2] = v * c;
      q.m[3] = v * s;
      q.m[0] += q.m[2] * since;
      q.m[1] += q.m[3] * since;
      double spread = t(kKickSpread);
      double along = (spread * action[kSpeedSd]) * (spread * action[kSpeedSd]);
      double across = (spread * v * action[kDirectionSd]) * (spread * v * action[kDirectionSd]);
      reset_velocity(q.c, 0.0);
      q.c[2][2] = c * c * along + s * s * across;
      q.c[3][3] = s * s * along + c * c * across;
      q.c[2][3] = q.c[3][2] = c * s * (along - across);
      break;
    }
    case kStopped: {
      double vn = t(kVelocityNoise), sd = t(kStoppedSd);
      q.m[2] = q.m[3] = 0.0;
      reset_velocity(q.c, vn * vn);
      q.c[0][0] += sd * sd, q.c[1][1] += sd * sd;
      break;
    }
    case kManipulated: {
      double us = t(kUnknownSpeedSd), sd = t(kManipulatedSd);
      reset_velocity(q.c, us * us);
      q.c[0][0] += sd * sd, q.c[1][1] += sd * sd;
      break;
    }
    default:
      break;
  }
}

// Negative information: 1 - p_detect for a ball the camera should see (inside the image
// window, near enough, not behind a robot seen this frame), 1 elsewhere.
double RbpfBallModel::not_seen_factor(std::int64_t r, const double* m) const {
  const Board& in = in_;
  double dist = std::hypot(m[0], m[1]), bearing = std::atan2(m[1], m[0]);
  double off = wrap(bearing - in(r, kPan));
  double pitch = -in(r, kTilt) - in(r, kNod);
  double depression = std::atan2(p(kCamHeight) - p(kBallRadius), std::max(dist, 1.0));
  double max_dist = p(kBallMax);
  bool inside = std::fabs(off) < p(kHfov) / 2 && depression <= pitch + p(kVfov) / 2 &&
                depression >= pitch - p(kVfov) / 2 && dist < max_dist;
  if (!inside) return 1.0;
  for (std::size_t j = 0; j < n_; ++j) {
    std::size_t k = r * n_ + j;
    if (!(robot_seen_.data()[k] > 0)) continue;
    double rd = robot_distance_.data()[k];
    double half = std::atan2(p(kBodyWidth) / 2, std::max(rd, 1.0));
    if (std::fabs(wrap(bearing - robot_bearing_.data()[k])) < half && rd < dist) return 1.0;
  }
  double start = 0.7 * max_dist;
  double far = clip((dist - start) / (max_dist - start), 0.0, 1.0);
  return 1.0 - (p(kPDetect) + (p(kPDetectFar) - p(kPDetect)) * far);
}

// Step 4: the Kalman update of one child with the percept z (covariance R); returns the
// log-likelihood of the percept under the child, with a floor for false positives.
double RbpfBallModel::update(Particle& q, double zx, double zy, const double (*R)[2]) const {
  double S00 = q.c[0][0] + R[0][0], S01 = q.c[0][1] + R[0][1];
  double S10 = q.c[1][0] + R[1][0], S11 = q.c[1][1] + R[1][1];
  double det = std::max(S00 * S11 - S01 * S10, 1e-9);
  double I00 = S11 / det, I01 = -S01 / det, I10 = -S10 / det, I11 = S00 / det;
  double nx = zx - q.m[0], ny = zy - q.m[1];
  double maha = nx * (I00 * nx + I01 * ny) + ny * (I10 * nx + I11 * ny);
  double K[4][2];
  for (int x = 0; x < 4; ++x) {
    K[x][0] = q.c[x][0] * I00 + q.c[x][1] * I10;
    K[x][1] = q.c[x][0] * I01 + q.c[x][1] * I11;
  }
  for (int x = 0; x < 4; ++x) q.m[x] += K[x][0] * nx + K[x][1] * ny;
  double top[2][4];
  for (int y = 0; y < 4; ++y) top[0][y] = q.c[0][y], top[1][y] = q.c[1][y];
  for (int x = 0; x < 4; ++x)
    for (int y = 0; y < 4; ++y) q.c[x][y] -= K[x][0] * top[0][y] + K[x][1] * top[1][y];
  double clutter = p(kFalsePositive) / t(kClutterArea);
  return std::log(std::exp(-0.5 * maha) / (kTwoPi * std::sqrt(det)) + clutter);
}

// Step 5: low-variance resampling where N_eff < N/2 (a particle drawn j times weighs j/N: the
// copies would merge anyway), then the cap of N particles (the heaviest stay).
void RbpfBallModel::resample(std::int64_t r) {
  std::size_t count = particles_.size(), cap = slots_;
  double square = 0;
  for (const Particle& q : particles_) square += q.w * q.w;
  if (count > 0 && 1.0 / std::max(square, 1e-300) < count / 2.0) {
    double u0 = Stream(streams_.data()[r]).uniform();
    double total = 0;
    for (const Particle& q : particles_) total += q.w;
    double cum = 0;
    std::size_t j = 0;
    std::vector<std::size_t>& drawn = drawn_;
    drawn.assign(count, 0);
    for (std::size_t i = 0; i < cap; ++i) {
      double position = (u0 + static_cast<double>(i)) / static_cast<double>(cap);
      while (j + 1 < count && (cum + particles_[j].w) / total <= position) cum += particles_[j++].w;
      ++drawn[j];
    }
    for (std::size_t k = 0; k < count; ++k)
      particles_[k].w = static_cast<double>(drawn[k]) / static_cast<double>(cap);
    drop_empty();
  }
  if (particles_.size() > cap) {
    pack();
    particles_.resize(cap);
    double total = 0;
    for (const Particle& q : particles_) total += q.w;
    for (Particle& q : particles_) q.w /= total;
  }
}

// Heaviest first (ties in their order), empty ones dropped.
void RbpfBallModel::pack() {
  auto heavier = [](const Particle& a, const Particle& b) { return a.w > b.w; };
  std::stable_sort(particles_.begin(), particles_.end(), heavier);
  while (!particles_.empty() && !(particles_.back().w > 0)) particles_.pop_back();
}

// Particles of one mode whose positions and velocities agree become one (moments kept): each
// joins the heaviest agreeing particle, if that one joins no other.
void RbpfBallModel::merge() {
  std::size_t count = particles_.size();
  double md = t(kMergeDistance) * t(kMergeDistance), ms = t(kMergeSpeed) * t(kMergeSpeed);
  leader_.assign(count, 0);
  for (std::size_t j = 0; j < count; ++j) {
    const Particle& a = particles_[j];
    for (std::size_t l = 0; l <= j; ++l) {
      const Particle& b = particles_[l];
      double dx = a.m[0] - b.m[0], dy = a.m[1] - b.m[1], dvx = a.m[2] - b.m[2], dvy = a.m[3] - b.m[3];
      if (a.mode == b.mode && dx * dx + dy * dy < md && dvx * dvx + dvy * dvy < ms) {
        leader_[j] = l;
        break;
      }
    }
  }
  // A particle whose leader follows another stays alone (the leaders as first found).
  std::vector<std::size_t>& joined = joined_;
  joined.assign(count, 0);
  for (std::size_t j = 0; j < count; ++j) joined[j] = leader_[leader_[j]] == leader_[j] ? leader_[j] : j;
  for (std::size_t l = 0; l < count; ++l) {
    double total = 0, m[4] = {0, 0, 0, 0};
    std::size_t members = 0;
    for (std::size_t j = 0; j < count; ++j) {
      if (joined[j] != l) continue;
      ++members;
      total += particles_[j].w;
      for (int i = 0; i < 4; ++i) m[i] += particles_[j].w * particles_[j].m[i];
    }
    if (members < 2) continue;    // alone or a follower: as it is (followers are emptied below)
    Particle& out = particles_[l];
    for (double& v : m) v /= total;
    double c[4][4] = {};
    for (std::size_t j = 0; j < count; ++j) {
      if (joined[j] != l) continue;
      const Particle& q = particles_[j];
      double d[4] = {q.m[0] - m[0], q.m[1] - m[1], q.m[2] - m[2], q.m[3] - m[3]};
      for (int x = 0; x < 4; ++x)
        for (int y = 0; y < 4; ++y) c[x][y] += q.w * (q.c[x][y] + d[x] * d[y]);
    }
    for (int x = 0; x < 4; ++x)
      for (int y = 0; y < 4; ++y) out.c[x][y] = c[x][y] / total;
    std::copy(m, m + 4, out.m);
    out.w = total;
  }
  for (std::size_t j = 0; j < count; ++j)
    if (joined[j] != j) particles_[j].w = 0;
}

// Step 6: the best cluster (the particles within the cluster radius of the heaviest) gives the
// estimate and its spread; the mode is the one of the largest summed weight.
void RbpfBallModel::publish(std::int64_t r, double now) const {
  const Board& out = out_;
  bool kicked = kicked_.data()[r];
  if (particles_.empty()) {
    publish_ball(out, r, 0, 0, 0, 0, 2e6, kNone, kicked, now, ball_params_.data());
    return;
  }
  const Particle& best = particles_.front();
  double radius = t(kClusterRadius) * t(kClusterRadius);
  double total = 0, est[4] = {0, 0, 0, 0}, modes[kModes] = {};
  auto near = [&](const Particle& q) {
    double dx = q.m[0] - best.m[0], dy = q.m[1] - best.m[1];
    return dx * dx + dy * dy < radius;
  };
  for (const Particle& q : particles_) {
    modes[q.mode] += q.w;
    if (!near(q)) continue;
    total += q.w;
    for (int i = 0; i < 4; ++i) est[i] += q.w * q.m[i];
  }
  for (double& v : est) v /= total;
  double variance = 0;
  for (const Particle& q : particles_) {
    if (!near(q)) continue;
    double dx = q.m[0] - est[0], dy = q.m[1] - est[1];
    variance += q.w / total * (q.c[0][0] + q.c[1][1] + dx * dx + dy * dy);
  }
  int mode = static_cast<int>(std::max_element(modes, modes + kModes) - modes);
  publish_ball(out, r, est[0], est[1], est[2], est[3], variance, mode, kicked, now, ball_params_.data());
}

}  // namespace

void bind_rbpf(nb::module_& m) {
  m.attr("RBPF_COLUMNS") = names(kColumnNames);
  m.attr("RBPF_PARAMS") = names(kParamNames);
  m.attr("RBPF_TUNING") = names(kTuningNames);
  m.attr("RBPF_ACTION_FIELDS") = names(kActionFieldNames);
  nb::class_<RbpfBallModel>(m, "RbpfBallModel", "the RBPF ball model's frame per robot, then BallModel")
      .def(nb::init<Matrix, CI64, CI64, I64, F64, F64, F64, F64, F64, I64, CF64, CF64, CF64, CBool, CU64,
                    CF64, CF64, CF64, CF64>())
      .def("run", &RbpfBallModel::run);
}

}  // namespace xabsl_sim
