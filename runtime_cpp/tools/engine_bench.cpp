// engine_bench: ticks per second of Engine::execute() on an IC + .syms pair,
// driven by the trace input model (the input getters run inside execute(), as
// a real host's would). Used by bench/engine_speed.py.
//
//   engine_bench --ic F [--syms S] [--agent A] [--ticks N] [--seed S] [--hold H] [--profile 1]
//
// --profile 1 measures one run with the activation tree recorded and profiling on
// (Engine::setProfiling) instead of the two runs with the tree recorded and not.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "xabsl/engine.h"
#include "xabsl/trace.h"

namespace {
std::string readFile(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}
}  // namespace

int main(int argc, char** argv) {
  std::string ic, syms, agent;
  long ticks = 200000, seed = 1, hold = 1;
  bool profile = false;
  for (int i = 1; i + 1 < argc; i += 2) {
    std::string a = argv[i], v = argv[i + 1];
    if (a == "--ic") ic = v;
    else if (a == "--syms") syms = v;
    else if (a == "--agent") agent = v;
    else if (a == "--ticks") ticks = std::stol(v);
    else if (a == "--seed") seed = std::stol(v);
    else if (a == "--hold") hold = std::stol(v);
    else if (a == "--profile") profile = v == "1";
    else {
      std::fprintf(stderr, "engine_bench: bad argument %s\n", a.c_str());
      return 2;
    }
  }
  if (ic.empty()) {
    std::fprintf(stderr, "usage: engine_bench --ic F [--syms S] [--agent A] [--ticks N] [--seed S] [--hold H] [--profile 1]\n");
    return 2;
  }
  if (syms.empty()) syms = ic.substr(0, ic.find_last_of('.')) + ".syms";
  xabsl::trace::SymbolTable table;
  std::string err;
  if (!table.parse(readFile(syms), err)) {
    std::fprintf(stderr, "engine_bench: %s: %s\n", syms.c_str(), err.c_str());
    return 2;
  }
  for (bool record : {true, false}) {
    if (profile && !record) break;
    xabsl::Engine engine;
    xabsl::trace::RandomHost host(table, static_cast<std::uint64_t>(seed), static_cast<int>(hold));
    host.registerWith(engine);
    auto l0 = std::chrono::steady_clock::now();
    xabsl::LoadResult r = engine.load(readFile(ic));
    auto l1 = std::chrono::steady_clock::now();
    if (!r) {
      std::fprintf(stderr, "%s", r.toString().c_str());
      return 3;
    }
    if (!agent.empty() && !engine.selectAgent(agent)) return 4;
    engine.setRecordActivation(record);
    engine.setProfiling(profile);
    // Warm up, and count the activation tree size with recording on.
    double nodes = 0, optionNodes = 0;
    {
      xabsl::Engine probe;
      xabsl::trace::RandomHost h2(table, static_cast<std::uint64_t>(seed), static_cast<int>(hold));
      h2.registerWith(probe);
      (void)probe.load(readFile(ic));
      if (!agent.empty()) probe.selectAgent(agent);
      for (long t = 0; t < 2000; ++t) {
        h2.beginTick(t);
        probe.execute(static_cast<xabsl::TimeMs>(33 * t));
        for (const auto& n : probe.activationGraph().nodes) {
          nodes += 1;
          if (n.kind == xabsl::ActivationNode::Kind::Option) optionNodes += 1;
        }
      }
      nodes /= 2000;
      optionNodes /= 2000;
    }
    // Thread CPU time (robust against a busy machine), best of 5 runs; the
    // input model's own per-tick draw is measured alone and subtracted.
    auto cpu = [] {
      timespec ts;
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
      return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
    };
    double bestLoop = 1e300, bestDraw = 1e300;
    long t = 0;
    for (int rep = 0; rep < 5; ++rep) {
      double a = cpu();
      for (long k = 0; k < ticks; ++k, ++t) {
        host.beginTick(t);
        engine.execute(static_cast<xabsl::TimeMs>(33 * t));
      }
      double b = cpu();
      for (long k = 0; k < ticks; ++k) host.beginTick(t + k);
      double c = cpu();
      bestLoop = std::min(bestLoop, b - a);
      bestDraw = std::min(bestDraw, c - b);
    }
    double inExecute = std::max(1e-12, bestLoop - bestDraw);
    double total = bestLoop;
    std::printf("options=%d record=%d%s ticks=%ld load_ms=%.3f active_options_per_tick=%.1f nodes_per_tick=%.1f "
                "execute_us_per_tick=%.3f ticks_per_s=%.0f loop_ticks_per_s=%.0f\n",
                engine.optionCount(), record ? 1 : 0, profile ? " profile=1" : "", ticks,
                std::chrono::duration<double, std::milli>(l1 - l0).count(), optionNodes, nodes,
                inExecute / static_cast<double>(ticks) * 1e6, static_cast<double>(ticks) / inExecute,
                static_cast<double>(ticks) / total);
  }
  return 0;
}
