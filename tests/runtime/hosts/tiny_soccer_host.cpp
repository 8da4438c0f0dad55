// A robot program for the tiny_soccer fixture written against the header that
// `xabsl compile --cpp-header tiny_soccer_binding.h` generates: the binding is
// one registerAll() call, and every name used here is checked by the compiler.
// Usage: tiny_soccer_host FILE.ic; prints one line per tick.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "tiny_soccer_binding.h"

namespace {

namespace tb = tiny_soccer_binding;

struct Robot : tb::Functions {
  std::string calls;  // basic behaviors of the current tick
  double abs(double value) override { return std::fabs(value); }
  double ball_distance_to(double x, double y) override { return std::hypot(x - 1000, y); }
  bool ball_reachable_with(tb::Foot foot, double tolerance) override {
    return foot == tb::Foot::left && tolerance > 0;
  }
  void walk(double x, double y, double rot) override {
    calls += " walk(" + std::to_string(int(x)) + "," + std::to_string(int(y)) + "," + std::to_string(int(rot)) + ")";
  }
  void shoot(tb::Foot foot, bool strong) override {
    calls += std::string(" shoot(") + (foot == tb::Foot::left ? "left" : "right") + (strong ? ",strong)" : ")");
  }
  void stand_still() override { calls += " stand_still()"; }
};

struct PrintErrors : xabsl::ErrorHandler {
  void onError(const xabsl::Diagnostic& d) override { std::printf("error %s\n", d.toString().c_str()); }
  void onMessage(const xabsl::Diagnostic& d) override { std::printf("message %s\n", d.toString().c_str()); }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  std::ifstream file(argv[1], std::ios::binary);
  std::stringstream ic;
  ic << file.rdbuf();

  PrintErrors errors;
  xabsl::Engine engine(&errors);
  tb::Binding binding;
  Robot robot;
  if (!tb::registerAll(engine, binding, robot)) return 3;
  xabsl::LoadResult loaded = engine.load(ic.str());
  if (!loaded) return 4;
  std::printf("loaded agent=%s\n", engine.selectedAgent().c_str());

  for (int tick = 0; tick < 6; ++tick) {
    // The world: a kick-off after two ticks; the robot supports; the ball is seen from tick 3.
    binding.inputs.game_phase = tick < 2 ? tb::GamePhase::before_kickoff : tb::GamePhase::playing;
    binding.inputs.team_role = tb::Role::supporter;
    binding.inputs.ball_seen = tick >= 3;
    binding.inputs.ball_distance = 1500;
    robot.calls.clear();
    engine.execute(static_cast<xabsl::TimeMs>(100 * tick));
    std::printf("tick %d motion.type=%d motion.speed=%g led.ball=%d calls:%s\n", tick,
                static_cast<int>(binding.outputs.motion_type), binding.outputs.motion_speed,
                binding.outputs.led_ball ? 1 : 0, robot.calls.c_str());
  }
  return engine.errorsOccurred() || engine.hostErrorsOccurred() ? 5 : 0;
}
