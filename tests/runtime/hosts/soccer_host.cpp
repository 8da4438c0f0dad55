// A robot program for the example soccer behavior written against the header
// that `xabsl compile --cpp-header soccer_binding.h` generates. Usage:
// soccer_host FILE.ic AGENT; prints one line per tick.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "soccer_binding.h"

namespace {

namespace sb = soccer_binding;

constexpr double kPi = 3.14159265358979323846;

double normalize(double deg) {
  while (deg > 180) deg -= 360;
  while (deg < -180) deg += 360;
  return deg;
}

/// Field geometry from the robot pose in the inputs; basic behaviors are logged.
struct Robot : sb::Functions {
  const sb::Inputs& in;
  std::string calls;
  explicit Robot(const sb::Inputs& inputs) : in(inputs) {}

  double field_angle_to(double x, double y) override {
    return normalize(field_direction_to(x, y) - in.robot_pose_angle);
  }
  double field_direction_to(double x, double y) override {
    return std::atan2(y - in.robot_pose_y, x - in.robot_pose_x) * 180 / kPi;
  }
  double field_distance_to(double x, double y) override {
    return std::hypot(x - in.robot_pose_x, y - in.robot_pose_y);
  }
  double field_to_robot_x(double x, double y) override {
    double a = in.robot_pose_angle * kPi / 180;
    return (x - in.robot_pose_x) * std::cos(a) + (y - in.robot_pose_y) * std::sin(a);
  }
  double field_to_robot_y(double x, double y) override {
    double a = in.robot_pose_angle * kPi / 180;
    return -(x - in.robot_pose_x) * std::sin(a) + (y - in.robot_pose_y) * std::cos(a);
  }
  double math_abs(double value) override { return std::fabs(value); }
  double math_min(double a, double b) override { return std::min(a, b); }
  double math_max(double a, double b) override { return std::max(a, b); }
  double math_clip(double value, double min, double max) override { return std::clamp(value, min, max); }
  double math_distance(double x1, double y1, double x2, double y2) override { return std::hypot(x2 - x1, y2 - y1); }
  double math_normalize(double angle) override { return normalize(angle); }
  void go_to_point_avoiding(double x, double y, double angle, double max_speed) override {
    calls += " go_to_point_avoiding(" + std::to_string(int(x)) + "," + std::to_string(int(y)) + "," +
             std::to_string(int(angle)) + "," + std::to_string(int(max_speed)) + ")";
  }
  void walk_around_ball(double direction, double distance) override {
    calls += " walk_around_ball(" + std::to_string(int(direction)) + "," + std::to_string(int(distance)) + ")";
  }
};

struct PrintErrors : xabsl::ErrorHandler {
  void onError(const xabsl::Diagnostic& d) override { std::printf("error %s\n", d.toString().c_str()); }
  void onMessage(const xabsl::Diagnostic& d) override { std::printf("message %s\n", d.toString().c_str()); }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  std::ifstream file(argv[1], std::ios::binary);
  std::stringstream ic;
  ic << file.rdbuf();

  PrintErrors errors;
  xabsl::Engine engine(&errors);
  sb::Binding binding;
  Robot robot(binding.inputs);
  if (!sb::registerAll(engine, binding, robot)) return 3;
  xabsl::LoadResult loaded = engine.load(ic.str());
  if (!loaded) return 4;
  if (!engine.selectAgent(argv[2])) return 4;

  sb::Inputs& in = binding.inputs;
  in.team_player_number = 2;
  in.robot_pose_validity = 1;
  in.ball_seen = true;
  in.ball_field_x = 1000;
  in.ball_field_y = 300;
  for (int tick = 0; tick < 40; ++tick) {
    in.game_state = tick < 10 ? sb::GameState::ready : sb::GameState::playing;
    in.robot_pose_x = -1500 + 40.0 * tick;
    in.ball_x = robot.field_to_robot_x(in.ball_field_x, in.ball_field_y);
    in.ball_y = robot.field_to_robot_y(in.ball_field_x, in.ball_field_y);
    in.ball_distance = robot.field_distance_to(in.ball_field_x, in.ball_field_y);
    in.ball_angle = robot.field_angle_to(in.ball_field_x, in.ball_field_y);
    robot.calls.clear();
    engine.execute(static_cast<xabsl::TimeMs>(32 * tick));
    const sb::Outputs& out = binding.outputs;
    std::printf("tick %d motion.type=%d walk=%g,%g,%g head=%g,%g led.ball_seen=%d calls:%s\n", tick,
                static_cast<int>(out.motion_type), out.motion_walk_speed_x, out.motion_walk_speed_y,
                out.motion_walk_speed_rot, out.head_request_pan, out.head_request_tilt, out.led_ball_seen ? 1 : 0,
                robot.calls.c_str());
  }
  return engine.errorsOccurred() || engine.hostErrorsOccurred() ? 5 : 0;
}
