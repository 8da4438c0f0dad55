// libFuzzer target for loading and executing intermediate code: arbitrary bytes are
// loaded against the tiny_soccer host (so mutated real IC resolves its symbols); whatever
// loads runs every agent for a dozen ticks of the trace format's random inputs, with the
// seed and hold drawn from the input's hash, and must take its own saved run-time state
// back. Built only with XABSL_BUILD_FUZZ (clang++). A finding is a sanitizer report, a
// failed load without a diagnostic, or a refused restoreState() of the engine's own blob.
#include <cstddef>
#include <cstdint>
#include <string>

#include "xabsl/engine.h"
#include "xabsl/trace.h"

namespace {
// The symbol table of the tiny_soccer fixture, embedded so the target needs no files.
const char* kSyms =
    "enum game.phase game.phase.before_kickoff game.phase.ready game.phase.set game.phase.playing game.phase.finished\n"
    "ein game.phase game.phase\n"
    "enum role role.striker role.supporter role.keeper\n"
    "ein role team.role\n"
    "enum foot foot.left foot.right\n"
    "bin ball.seen\n"
    "din ball.distance 0 12000\n"
    "din ball.angle -180 180\n"
    "din ball.x - -\n"
    "din ball.y - -\n"
    "ein foot ball.closer_foot\n"
    "din abs - -\n"
    "pd abs.value\n"
    "din ball.distance_to - -\n"
    "pd ball.distance_to.x\n"
    "pd ball.distance_to.y\n"
    "bin ball.reachable_with\n"
    "pe foot ball.reachable_with.foot\n"
    "pd ball.reachable_with.tolerance\n"
    "enum motion.type motion.type.stand motion.type.walk motion.type.kick\n"
    "eout motion.type motion.type\n"
    "dout motion.speed\n"
    "bout led.ball\n"
    "bb walk\npd walk.x\npd walk.y\npd walk.rot\n"
    "bb shoot\npe foot shoot.foot\npb shoot.strong\n"
    "bb stand_still\n"
    "dout example.speed\nbin example.ball_seen\nbb example_stand\n"
    "enum example.mode example.mode.idle example.mode.approach example.mode.done\n"
    "eout example.mode example.mode\n"
    "din example.distance_to - -\npd example.distance_to.x\npd example.distance_to.y\n";

const xabsl::trace::SymbolTable& table() {
  static xabsl::trace::SymbolTable t = [] {
    xabsl::trace::SymbolTable s;
    std::string err;
    s.parse(kSyms, err);
    return s;
  }();
  return t;
}

// FNV-1a over the input: the random inputs differ per input yet replay exactly.
std::uint64_t inputHash(const std::uint8_t* data, std::size_t size) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 0x100000001b3ULL;
  return h;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  constexpr int kTicks = 12;
  const std::uint64_t h = inputHash(data, size);
  xabsl::Engine engine;
  xabsl::trace::RandomHost host(table(), h, 1 + static_cast<int>(h % 4));
  host.registerWith(engine);
  std::string ic(reinterpret_cast<const char*>(data), size);
  xabsl::LoadResult r = engine.load(ic);
  if (!r.ok) {
    if (r.diagnostics.empty()) __builtin_trap();  // a failed load must say why
    return 0;
  }
  std::int64_t tick = 0;
  for (int a = 0; a < engine.agentCount(); ++a) {
    engine.selectAgent(engine.agentName(a));
    for (int t = 0; t < kTicks; ++t, ++tick) {
      host.beginTick(tick);
      engine.prepareIncomingMessages();
      engine.execute(static_cast<xabsl::TimeMs>(33 * tick));
      (void)xabsl::trace::traceLine(engine, tick);
    }
    const std::string state = engine.saveState();
    if (!engine.restoreState(state)) __builtin_trap();  // its own state must come back
  }
  return 0;
}
