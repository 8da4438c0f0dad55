// minimal_host: the smallest complete host of the xabsl engine, and the
// first example of docs/engine-host-api.md. It runs the worked example of
// docs/intermediate-code.md §13
// (two options, an enumerated output, a parameterized input, a basic behavior)
// for a few ticks and prints what the engine did.
//
// Steps: 1. register what the behavior uses, 2. load the IC, 3. tick.
#include <cstdio>
#include <string>

#include "xabsl/engine.h"

namespace {

// The intermediate code (normally read from a file written by `xabsl compile`).
// The loader is token based, so the layout does not matter.
const char* kIntermediateCode = R"(// Intermediate code for the agents of Worked Example
0
1 b example.was_close
2
ex_approach 1 d ex_approach.speed
ex_root 0
2 walk n arrived n walk
0 2
  e example.mode v example.mode.approach
  d example.speed q > i example.distance_to 2 d example.distance_to.x v 0 d example.distance_to.y v 0 * v 2 c 500
                     p ex_approach.speed d p ex_approach.speed v 2
  i < i example.distance_to 2 d example.distance_to.x v 0 d example.distance_to.y v 0 c 500 t arrived t walk
1 1 d example.speed v 0 t arrived
3 idle n approaching n finished n idle
0 3 e example.mode v example.mode.idle d example.speed v 0 a example_stand 0
  i ! i example.ball_seen 0 t idle i > s v 1000 t approaching t idle
0 1 o ex_approach 1 d ex_approach.speed v 200
  i ! i example.ball_seen 0 t idle i t t finished t approaching
1 3 e example.mode v example.mode.done b example.was_close v true a example_stand 0
  i ! i example.ball_seen 0 t idle t finished
1 example_agent ex_root
)";

// What a robot program would provide: sensor values and actuator requests.
struct Robot {
  bool ballSeen = true;
  double ballDistance = 3000;  // mm
  double pointX = 0, pointY = 0;  // parameters of example.distance_to, written by the engine
  double speed = 0;  // mm/s, written by the engine
  int mode = 0;
  int standCalls = 0;
};

// Errors and messages go wherever the host wants them.
struct PrintErrors : xabsl::ErrorHandler {
  void onError(const xabsl::Diagnostic& d) override { std::fprintf(stderr, "%s\n", d.toString().c_str()); }
  void onMessage(const xabsl::Diagnostic& d) override { std::fprintf(stderr, "%s\n", d.toString().c_str()); }
};

}  // namespace

int main() {
  Robot robot;
  PrintErrors errors;
  xabsl::Engine engine(&errors);

  // 1. Registration: enumerations first, then symbols (by pointer or by function), then basic behaviors.
  engine.registerEnumElement("example.mode", "example.mode.idle", 10);
  engine.registerEnumElement("example.mode", "example.mode.approach", 20);
  engine.registerEnumElement("example.mode", "example.mode.done", 30);
  engine.registerBooleanInputSymbol("example.ball_seen", &robot.ballSeen);
  // A parameterized input: the engine writes the parameter variables, then calls the getter.
  engine.registerDecimalInputSymbol(
      "example.distance_to", [](void* r) { return static_cast<Robot*>(r)->ballDistance; }, &robot);
  engine.registerInputSymbolDecimalParameter("example.distance_to", "example.distance_to.x", &robot.pointX);
  engine.registerInputSymbolDecimalParameter("example.distance_to", "example.distance_to.y", &robot.pointY);
  engine.registerDecimalOutputSymbol("example.speed", &robot.speed);
  engine.registerEnumeratedOutputSymbol("example.mode", "example.mode", &robot.mode);
  engine.registerBasicBehavior("example_stand", [&robot] { ++robot.standCalls; });

  // 2. Loading: errors come back as values (and through the handler), never as exceptions.
  xabsl::LoadResult loaded = engine.load(kIntermediateCode);
  if (!loaded) {
    std::fprintf(stderr, "%s", loaded.toString().c_str());
    return 1;
  }

  // 3. Ticks: update inputs, execute at the frame time (ms), read outputs and the activation tree.
  const xabsl::TimeMs times[] = {0, 500, 1200, 1300, 1400, 1500};
  const double distances[] = {3000, 3000, 3000, 800, 400, 400};
  for (int i = 0; i < 6; ++i) {
    robot.ballDistance = distances[i];
    engine.execute(times[i]);
    std::string tree;
    for (const xabsl::ActivationNode& n : engine.activationGraph().nodes) {
      tree += std::string(static_cast<std::size_t>(n.depth) * 2, ' ');
      if (n.kind == xabsl::ActivationNode::Kind::Option) {
        const xabsl::OptionInfo& o = engine.optionInfo(n.index);
        tree += o.name + " state " + o.states[n.activeState].name + " (state_time " + std::to_string(n.stateTime) +
                " ms)\n";
      } else {
        tree += engine.basicBehaviorInfo(n.index).name + " (basic behavior)\n";
      }
    }
    std::printf("t=%u ms: speed=%g mode=%s\n%s", times[i], robot.speed,
                std::string(engine.enumerationElementName(
                                engine.outputSymbolInfo(engine.findOutputSymbol("example.mode", xabsl::SymbolType::Enumerated))
                                    .enumeration,
                                robot.mode))
                    .c_str(),
                tree.c_str());
  }
  // The behavior reached its target state: mode "done", the internal symbol was set.
  int wasClose = engine.findOutputSymbol("example.was_close", xabsl::SymbolType::Boolean);
  bool ok = robot.mode == 30 && engine.outputSymbolValue(wasClose) == 1 && !engine.errorsOccurred();
  std::printf("%s\n", ok ? "finished" : "unexpected result");
  return ok ? 0 : 1;
}
