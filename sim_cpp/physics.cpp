// The physics steps of one cognition frame, on the simulation's pymunk space.
//
// pymunk is a binding of Chipmunk2D; its native library exports Chipmunk's C API. The kernel
// looks those functions up in the library pymunk has already loaded and steps pymunk's own space
// with them, so pymunk keeps owning the space (bodies, shapes, filters, pickled snapshots) and
// no Python runs per physics step. Each step: the walk speeds ramp towards their targets within
// the acceleration limits, robots get their world velocities, a held ball is pinned in front of
// its holder, a free ball slows by its rolling deceleration, Chipmunk steps, and the truth is
// read back; touches and blocks are found.
#include <dlfcn.h>

#include <string>

#include <nanobind/stl/string.h>

#include "kernels.h"

namespace xabsl_sim {
namespace {

struct Vect {
  double x, y;
};
struct Chipmunk {
  void (*space_step)(void*, double) = nullptr;
  Vect (*get_position)(const void*) = nullptr;
  void (*set_position)(void*, Vect) = nullptr;
  Vect (*get_velocity)(const void*) = nullptr;
  void (*set_velocity)(void*, Vect) = nullptr;
  double (*get_angle)(const void*) = nullptr;
  double (*get_angular_velocity)(const void*) = nullptr;
  void (*set_angular_velocity)(void*, double) = nullptr;
};
Chipmunk cp;

template <typename F>
void lookup(void* lib, const char* name, F& out) {
  void* f = dlsym(lib, name);
  if (!f) throw nb::value_error((std::string("pymunk's library has no ") + name).c_str());
  out = reinterpret_cast<F>(f);
}

// Binds Chipmunk's functions from pymunk's native library (its file path).
void bind_chipmunk(const std::string& path) {
  void* lib = dlopen(path.c_str(), RTLD_NOW | RTLD_NOLOAD);
  if (!lib) lib = dlopen(path.c_str(), RTLD_NOW);
  if (!lib) throw nb::value_error(("cannot open pymunk's library " + path).c_str());
  Chipmunk c;
  lookup(lib, "cpSpaceStep", c.space_step);
  lookup(lib, "cpBodyGetPosition", c.get_position);
  lookup(lib, "cpBodySetPosition", c.set_position);
  lookup(lib, "cpBodyGetVelocity", c.get_velocity);
  lookup(lib, "cpBodySetVelocity", c.set_velocity);
  lookup(lib, "cpBodyGetAngle", c.get_angle);
  lookup(lib, "cpBodyGetAngularVelocity", c.get_angular_velocity);
  lookup(lib, "cpBodySetAngularVelocity", c.set_angular_velocity);
  cp = c;
}

enum Param { kStepMs, kSteps, kMaxAcc, kMaxAngAcc, kHoldDistance, kDecel, kDamping, kMaxSpeed,
             kBodyLength, kTorsoRear, kBlockHalfWidth, kParams };
const char* const kParamNames[] = {
    "timing.physics_step_ms", "timing.cognition_steps", "robot.max_acceleration",
    "robot.max_angular_acceleration", "robot.grab_hold_distance", "ball.deceleration",
    "ball.damping", "ball.max_speed", "robot.body_length", "robot.torso_rear", "block_half_width"};

enum Stop { kDone = 0, kContact = 1, kBlocked = 2 };

// Runs physics steps `first` .. steps-1 of the frame starting at `t0` ms and returns
// (step, why, robot, last_touch): why 0 when the frame's steps are done; 1 when a special action
// reaches its contact time at `step` (speeds already ramped: the caller fires the contact and
// calls again with `first` = step and `ramped` true); 2 when a blocking robot stopped the ball in
// `step` (the caller records the event and continues from step + 1).
nb::tuple advance(CU64 bodies, CF64 target, F64 speed, CBool contact_done, CI64 contact_at,
                  F64 pose, F64 velocity, F64 ball, CBool removed, CBool blocking, std::int64_t holder,
                  std::int64_t last_touch, std::int64_t t0, std::int64_t first, bool ramped, CF64 params) {
  if (!cp.space_step) throw nb::value_error("advance: bind_chipmunk() was not called");
  std::size_t n = pose.shape(0);
  if (bodies.size() != n + 2 || target.size() != 3 * n || speed.size() != 3 * n ||
      contact_done.size() != n || contact_at.size() != n || pose.size() != 3 * n ||
      velocity.size() != 3 * n || ball.size() != 4 || removed.size() != n || blocking.size() != n ||
      params.size() != kParams || holder >= static_cast<std::int64_t>(n))
    throw nb::value_error("advance: array shapes do not match");
  const double* p = params.data();
  void* space = reinterpret_cast<void*>(bodies.data()[0]);
  auto body = [&](std::size_t i) { return reinterpret_cast<void*>(bodies.data()[1 + i]); };
  void* ball_body = body(n);
  const double dt = p[kStepMs] / 1000.0, dv = p[kMaxAcc] * dt, dw = p[kMaxAngAcc] * dt;
  const std::int64_t steps = static_cast<std::int64_t>(p[kSteps]);
  double* v = speed.data();
  double* q = pose.data();
  double* bl = ball.data();
  for (std::int64_t k = first; k < steps; ++k) {
    std::int64_t now = t0 + k * static_cast<std::int64_t>(p[kStepMs]);
    if (!(k == first && ramped)) {
      for (std::size_t r = 0; r < n; ++r) {
        const double* t = target.data() + 3 * r;
        v[3 * r] += clip(t[0] - v[3 * r], -dv, dv);
        v[3 * r + 1] += clip(t[1] - v[3 * r + 1], -dv, dv);
        v[3 * r + 2] += clip(t[2] - v[3 * r + 2], -dw, dw);
      }
      for (std::size_t r = 0; r < n; ++r)
        if (!contact_done.data()[r] && now >= contact_at.data()[r])
          return nb::make_tuple(k, int(kContact), -1, last_touch);
    }
    // Robots: the walk speed turned into the world frame (none while off the field).
    double cmd_h[3] = {0, 0, 0};
    for (std::size_t r = 0; r < n; ++r) {
      double c = std::cos(q[3 * r + 2]), s = std::sin(q[3 * r + 2]);
      double cmd[3] = {c * v[3 * r] - s * v[3 * r + 1], s * v[3 * r] + c * v[3 * r + 1], v[3 * r + 2]};
      if (removed.data()[r]) cmd[0] = cmd[1] = cmd[2] = 0;
      cp.set_velocity(body(r), Vect{cmd[0], cmd[1]});
      cp.set_angular_velocity(body(r), cmd[2]);
      if (static_cast<std::int64_t>(r) == holder) cmd_h[0] = cmd[0], cmd_h[1] = cmd[1], cmd_h[2] = cmd[2];
    }
    if (holder >= 0) {
      const double* h = q + 3 * holder;
      double th = h[2] + cmd_h[2] * dt;
      cp.set_position(ball_body, Vect{h[0] + std::cos(th) * p[kHoldDistance] + cmd_h[0] * dt,
                                      h[1] + std::sin(th) * p[kHoldDistance] + cmd_h[1] * dt});
      cp.set_velocity(ball_body, Vect{cmd_h[0], cmd_h[1]});
    } else {
      double bs = std::hypot(bl[2], bl[3]);
      if (bs > 0.0) {
        double ns = std::max(0.0, bs - p[kDecel] * dt - p[kDamping] * bs * dt);
        ns = std::min(ns, p[kMaxSpeed]);
        cp.set_velocity(ball_body, Vect{bl[2] * ns / bs, bl[3] * ns / bs});
      }
    }
    cp.space_step(space, dt);
    double before[2] = {bl[2], bl[3]};
    for (std::size_t r = 0; r < n; ++r) {
      Vect pos = cp.get_position(body(r)), vel = cp.get_velocity(body(r));
      q[3 * r] = pos.x, q[3 * r + 1] = pos.y, q[3 * r + 2] = cp.get_angle(body(r));
      double* w = velocity.data() + 3 * r;
      w[0] = vel.x, w[1] = vel.y, w[2] = cp.get_angular_velocity(body(r));
    }
    Vect bp = cp.get_position(ball_body), bv = cp.get_velocity(ball_body);
    bl[0] = bp.x, bl[1] = bp.y, bl[2] = bv.x, bl[3] = bv.y;
    if (holder >= 0) continue;
    // A touch: the ball's velocity jumped; the nearest robot on the field did it.
    if (std::hypot(bl[2] - before[0], bl[3] - before[1]) >= 30.0) {
      double best = 1e300;
      std::int64_t who = -1;
      for (std::size_t r = 0; r < n; ++r) {
        if (removed.data()[r]) continue;
        double d = std::hypot(q[3 * r] - bl[0], q[3 * r + 1] - bl[1]);
        if (d < best) best = d, who = static_cast<std::int64_t>(r);
      }
      if (who >= 0 && best < p[kBodyLength]) last_touch = who;
    }
    // A blocking robot stops a moving ball that reaches its widened footprint.
    if (std::hypot(bl[2], bl[3]) > 0.0)
      for (std::size_t r = 0; r < n; ++r) {
        if (!blocking.data()[r]) continue;
        double dx = bl[0] - q[3 * r], dy = bl[1] - q[3 * r + 1];
        double c = std::cos(q[3 * r + 2]), s = std::sin(q[3 * r + 2]);
        double bx = c * dx + s * dy, by = -s * dx + c * dy;
        if (bx > p[kTorsoRear] && bx < 250.0 && std::fabs(by) < p[kBlockHalfWidth]) {
          bl[2] = bl[3] = 0.0;
          cp.set_velocity(ball_body, Vect{0.0, 0.0});
          return nb::make_tuple(k, int(kBlocked), static_cast<std::int64_t>(r), static_cast<std::int64_t>(r));
        }
      }
  }
  return nb::make_tuple(steps, int(kDone), -1, last_touch);
}

struct PhysicsSteps {
  CU64 bodies; CF64 target; F64 speed; CBool contact_done; CI64 contact_at; F64 pose, velocity, ball;
  CBool removed, blocking; CF64 params;
  nb::tuple run(std::int64_t holder, std::int64_t last_touch, std::int64_t t0, std::int64_t first,
                bool ramped) {
    return advance(bodies, target, speed, contact_done, contact_at, pose, velocity, ball, removed,
                   blocking, holder, last_touch, t0, first, ramped, params);
  }
};

}  // namespace

void bind_physics(nb::module_& m) {
  m.attr("PHYSICS_PARAMS") = names(kParamNames);
  m.def("bind_chipmunk", &bind_chipmunk, "binds Chipmunk's C API from pymunk's native library");
  nb::class_<PhysicsSteps>(m, "PhysicsSteps", "the physics steps of a frame (see advance() in the source)")
      .def(nb::init<CU64, CF64, F64, CBool, CI64, F64, F64, F64, CBool, CBool, CF64>())
      .def("run", &PhysicsSteps::run);
}

}  // namespace xabsl_sim
