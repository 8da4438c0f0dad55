// Run-time state save/restore: a restored engine (fresh or rewound) continues
// exactly like the saved one; foreign, truncated and corrupt blobs are refused.
#include <algorithm>
#include <deque>
#include <set>

#include "test_support.h"
#include "xabsl/trace.h"

namespace xabsl::test {
namespace {

// ------------------------------------------------------------------ tiny_soccer

trace::SymbolTable soccerTable() {
  trace::SymbolTable table;
  std::string err;
  EXPECT_TRUE(table.parse(readFile(XABSL_TINY_SOCCER "/tiny_soccer.syms"), err)) << err;
  return table;
}

bool isOutput(const trace::SymbolDecl& d) {
  using K = trace::SymbolDecl::Kind;
  return d.kind == K::DecimalOutput || d.kind == K::BooleanOutput || d.kind == K::EnumOutput;
}

/// One tiny_soccer player: the trace input model for inputs and basic
/// behaviors, and output variables of its own. Output values belong to the
/// host, not to the state blob, so a test has to carry them over itself.
struct Player {
  struct Outputs {
    std::deque<double> d;
    std::deque<bool> b;
    std::deque<int> e;
  };
  Recorder rec;
  Engine engine{&rec};
  std::unique_ptr<trace::RandomHost> random;
  Outputs out;

  Player(const trace::SymbolTable& table, const char* agent, int seed, int hold) {
    trace::SymbolTable inputs = table;
    inputs.decls.erase(std::remove_if(inputs.decls.begin(), inputs.decls.end(), isOutput), inputs.decls.end());
    random = std::make_unique<trace::RandomHost>(inputs, seed, hold);
    EXPECT_TRUE(random->registerWith(engine));
    for (const auto& d : table.decls) {
      using K = trace::SymbolDecl::Kind;
      if (d.kind == K::DecimalOutput) engine.registerDecimalOutputSymbol(d.name, &out.d.emplace_back(0));
      else if (d.kind == K::BooleanOutput) engine.registerBooleanOutputSymbol(d.name, &out.b.emplace_back(false));
      else if (d.kind == K::EnumOutput) engine.registerEnumeratedOutputSymbol(d.name, d.enumeration, &out.e.emplace_back(0));
    }
    LoadResult r = engine.load(readFile(XABSL_TINY_SOCCER "/tiny_soccer.ic"));
    EXPECT_TRUE(r.ok) << r.toString();
    EXPECT_TRUE(engine.selectAgent(agent));
  }
  void tick(int t) {
    random->beginTick(t);
    engine.prepareIncomingMessages();
    engine.execute(static_cast<TimeMs>(33 * t));
  }
  /// Draws the inputs of ticks [0, n) without executing, as a restored host would.
  void skipTo(int n) {
    for (int t = 0; t < n; ++t) random->beginTick(t);
  }
  void setOutputs(const Outputs& o) {
    std::copy(o.d.begin(), o.d.end(), out.d.begin());
    std::copy(o.b.begin(), o.b.end(), out.b.begin());
    std::copy(o.e.begin(), o.e.end(), out.e.begin());
  }
};

struct StateCase {
  const char* agent;
  int seed;
  int hold;
};

class SoccerState : public ::testing::TestWithParam<StateCase> {};

TEST_P(SoccerState, FreshEngineContinuesTheTrace) {
  const StateCase& c = GetParam();
  const int N = 137, M = 300;
  trace::SymbolTable table = soccerTable();
  Player a(table, c.agent, c.seed, c.hold);
  for (int t = 0; t < N; ++t) a.tick(t);
  std::string blob = a.engine.saveState();
  Player::Outputs saved = a.out;
  std::string lastLine = trace::traceLine(a.engine, N - 1);
  std::vector<std::string> expected;
  for (int t = N; t < N + M; ++t) {
    a.tick(t);
    expected.push_back(trace::traceLine(a.engine, t));
  }

  Player b(table, c.agent, c.seed, c.hold);
  b.skipTo(N);
  ASSERT_TRUE(b.engine.restoreState(blob)) << (b.rec.errors.empty() ? "" : b.rec.errors[0].toString());
  b.setOutputs(saved);
  EXPECT_EQ(trace::traceLine(b.engine, N - 1), lastLine);  // the last tree is part of the state
  EXPECT_EQ(b.engine.selectedAgent(), c.agent);
  for (int t = N; t < N + M; ++t) {
    b.tick(t);
    ASSERT_EQ(trace::traceLine(b.engine, t), expected[t - N]) << "tick " << t;
  }
  EXPECT_FALSE(b.engine.errorsOccurred());
  // Identical state, identical blob.
  EXPECT_EQ(b.engine.saveState(), a.engine.saveState());
}

INSTANTIATE_TEST_SUITE_P(TinySoccer, SoccerState,
                         ::testing::Values(StateCase{"soccer", 1, 1}, StateCase{"soccer", 2, 30},
                                           StateCase{"striker_test", 1, 1}, StateCase{"striker_test", 2, 30}),
                         [](const auto& info) {
                           return std::string(info.param.agent) + "_seed" + std::to_string(info.param.seed) +
                                  "_hold" + std::to_string(info.param.hold);
                         });

TEST(State, AnEngineAdoptingTheStateOfTheSameBehaviorContinuesItsTrace) {
  const int N = 151, M = 250;
  trace::SymbolTable table = soccerTable();
  Player a(table, "soccer", 3, 1);
  for (int t = 0; t < N; ++t) a.tick(t);
  Player b(table, "soccer", 3, 1);
  b.skipTo(N);
  int ran = 0;
  for (const auto& n : a.engine.activationGraph().nodes) ran += n.kind == ActivationNode::Kind::Option;
  ASSERT_GT(ran, 0);                               // an engine that ran nothing would adopt nothing
  EXPECT_EQ(b.engine.adoptState(a.engine), ran);   // every option of the last tick carried over
  b.setOutputs(a.out);
  for (int t = N; t < N + M; ++t) {
    a.tick(t);
    b.tick(t);
    ASSERT_EQ(trace::traceLine(b.engine, t), trace::traceLine(a.engine, t)) << "tick " << t;
  }
  EXPECT_FALSE(b.engine.errorsOccurred());
}

TEST(State, AdoptingNeedsTwoLoadedEngines) {
  trace::SymbolTable table = soccerTable();
  Player a(table, "soccer", 1, 1);
  Recorder rec;
  Engine empty(&rec);
  EXPECT_EQ(a.engine.adoptState(empty), -1);
  EXPECT_TRUE(a.engine.hostErrorsOccurred());
  EXPECT_FALSE(a.engine.errorsOccurred());
}

TEST(State, OptionAndStateTimes) {
  trace::SymbolTable table = soccerTable();
  Player a(table, "soccer", 1, 30);
  for (int t = 0; t < 200; ++t) a.tick(t);
  int options = 0;
  for (const auto& n : a.engine.activationGraph().nodes) {
    if (n.kind != ActivationNode::Kind::Option) continue;
    ++options;
    EXPECT_EQ(a.engine.optionTime(n.index), n.behaviorTime);
    EXPECT_EQ(a.engine.stateTime(n.index), n.stateTime);
    EXPECT_EQ(a.engine.optionActiveState(n.index), n.activeState);
  }
  EXPECT_GT(options, 0);  // the comparisons above ran for at least the root option
}

// ------------------------------------------------------------------ worked example

/// The worked example on a Rig, with inputs that are a function of the tick.
struct Example {
  Rig rig;
  Example() {
    Engine& e = rig.engine;
    e.registerEnumElement("example.mode", "example.mode.idle", 10);
    e.registerEnumElement("example.mode", "example.mode.approach", 20);
    e.registerEnumElement("example.mode", "example.mode.done", 30);
    e.registerEnumeratedOutputSymbol("example.mode", "example.mode", &rig.ev("example.mode"));
    rig.decimalOutput("example.speed");
    rig.booleanInput("example.ball_seen");
    e.registerDecimalInputSymbol("example.distance_to", [this] { return rig.dv("distance"); });
    e.registerInputSymbolDecimalParameter("example.distance_to", "example.distance_to.x", &rig.dv("px"));
    e.registerInputSymbolDecimalParameter("example.distance_to", "example.distance_to.y", &rig.dv("py"));
    rig.behavior("example_stand");
    rig.load(readFile(XABSL_TEST_DATA "/worked_example.ic"));
  }
  void tick(int t) {
    rig.bv("example.ball_seen") = (t / 40) % 5 != 0;
    rig.dv("distance") = 3000 - (t % 70) * 40;
    rig.engine.execute(static_cast<TimeMs>(t * 100));
  }
  std::string line() {
    int wasClose = rig.engine.findOutputSymbol("example.was_close", SymbolType::Boolean);
    std::string s = rig.tree();
    for (const auto& n : rig.engine.activationGraph().nodes)
      s += " " + std::to_string(n.behaviorTime) + "/" + std::to_string(n.stateTime);
    return s + " speed=" + std::to_string(rig.dv("example.speed")) + " mode=" + std::to_string(rig.ev("example.mode")) +
           " close=" + std::to_string(rig.engine.outputSymbolValue(wasClose)) +
           " set=" + std::to_string(rig.engine.outputSymbolWasSet(wasClose));
  }
  std::pair<double, int> outputs() { return {rig.dv("example.speed"), rig.ev("example.mode")}; }
  void setOutputs(std::pair<double, int> o) {
    rig.dv("example.speed") = o.first;
    rig.ev("example.mode") = o.second;
  }
};

TEST(State, WorkedExampleRewindsAndMoves) {
  const int N = 95, M = 400;
  Example a;
  for (int t = 0; t < N; ++t) a.tick(t);
  std::string blob = a.rig.engine.saveState();
  auto saved = a.outputs();
  std::vector<std::string> expected;
  for (int t = N; t < N + M; ++t) {
    a.tick(t);
    expected.push_back(a.line());
  }
  // Rewound: the same engine back to tick N.
  ASSERT_TRUE(a.rig.engine.restoreState(blob));
  a.setOutputs(saved);
  for (int t = N; t < N + M; ++t) {
    a.tick(t);
    ASSERT_EQ(a.line(), expected[t - N]) << "rewound, tick " << t;
  }
  // Moved: a fresh engine.
  Example b;
  ASSERT_TRUE(b.rig.engine.restoreState(blob));
  b.setOutputs(saved);
  for (int t = N; t < N + M; ++t) {
    b.tick(t);
    ASSERT_EQ(b.line(), expected[t - N]) << "fresh, tick " << t;
  }
  EXPECT_TRUE(a.rig.rec.errors.empty());
  EXPECT_TRUE(b.rig.rec.errors.empty());
}

TEST(State, RootActionsAndAgentAreRestored) {
  Example a;
  Engine& e = a.rig.engine;
  e.clearRootActions();
  ASSERT_TRUE(e.addRootOption("ex_approach"));
  ASSERT_TRUE(e.setRootDecimalParameter(0, "ex_approach.speed", 321));
  ASSERT_TRUE(e.addRootBooleanAssignment("example.was_close", true));
  a.tick(0);
  a.tick(1);
  std::string blob = e.saveState();
  Example b;  // default root: ex_root
  ASSERT_TRUE(b.rig.engine.restoreState(blob));
  EXPECT_EQ(b.rig.engine.rootActionCount(), 2);
  a.tick(2);
  b.tick(2);
  EXPECT_EQ(b.line(), a.line());
  EXPECT_EQ(b.rig.tree(), "ex_approach:walk");
  EXPECT_EQ(b.rig.dv("example.speed"), 321);  // distance > 1000: the full root parameter
}

// ------------------------------------------------------------------ cooperative states

TEST(State, CooperativeCountersAreRestored) {
  // The agents take turns in the capacity state and sometimes meet in the synchronized one.
  const char* ic =
      "0 0 1 root 0 3 wait n cap c 1 sync s 2 wait "
      "0 0 i g s v 1500 t sync i g s v 100 t cap t wait 0 0 i x t wait i g s v 500 t wait t cap "
      "0 0 i g s v 400 t wait t sync 1 ag root";
  struct Team {
    Engine a, b;
    TeamMessage ma, mb;
    Team(const char* ic) {
      EXPECT_TRUE(a.load(ic).ok);
      EXPECT_TRUE(b.load(ic).ok);
      a.setAgentPriority(1);
      b.setAgentPriority(2);
      a.setSynchronizationTicks(2);
      b.setSynchronizationTicks(2);
    }
    std::string tick(int t) {
      a.prepareIncomingMessages();
      b.prepareIncomingMessages();
      a.processIncomingMessage(mb);
      b.processIncomingMessage(ma);
      a.execute(static_cast<TimeMs>(t * 100));
      b.execute(static_cast<TimeMs>(t * 100));
      a.generateOutgoingMessage(ma);
      b.generateOutgoingMessage(mb);
      return std::to_string(a.optionActiveState(0)) + std::to_string(b.optionActiveState(0)) + " " +
             std::to_string(a.stateTime(0)) + " " + std::to_string(b.stateTime(0)) + " " +
             std::to_string(ma.coopStatesEntering.size()) + std::to_string(mb.coopStatesEntering.size());
    }
  };
  Team x(ic);
  const int N = 37, M = 300;
  for (int t = 0; t < N; ++t) x.tick(t);
  std::string sa = x.a.saveState(), sb = x.b.saveState();
  TeamMessage ma = x.ma, mb = x.mb;  // in flight: the host's
  std::vector<std::string> expected;
  std::set<std::string> seen;
  for (int t = N; t < N + M; ++t) {
    expected.push_back(x.tick(t));
    seen.insert(expected.back().substr(0, 2));
  }
  EXPECT_GT(seen.size(), 2u);  // the agents do move between the states
  Team y(ic);
  y.a.setAgentPriority(7);  // restored as well
  ASSERT_TRUE(y.a.restoreState(sa));
  ASSERT_TRUE(y.b.restoreState(sb));
  y.ma = ma;
  y.mb = mb;
  for (int t = N; t < N + M; ++t) ASSERT_EQ(y.tick(t), expected[t - N]) << "tick " << t;
}

// ------------------------------------------------------------------ refusals

/// Checksum of a (possibly modified) blob, so a test can reach the checks behind it.
void reseal(std::string& blob) {
  std::uint64_t h = trace::fnv1a64(blob.substr(0, blob.size() - 8));
  for (int i = 0; i < 8; ++i) blob[blob.size() - 8 + i] = static_cast<char>(h >> (8 * i));
}

TEST(State, TruncatedAndCorruptBlobsAreRefused) {
  Example a;
  for (int t = 0; t < 60; ++t) a.tick(t);
  const std::string blob = a.rig.engine.saveState();
  ASSERT_GT(blob.size(), 40u);
  Example b;
  for (int t = 0; t < 30; ++t) b.tick(t);
  const std::string before = b.rig.engine.saveState();
  for (std::size_t n = 0; n < blob.size(); ++n) {
    EXPECT_FALSE(b.rig.engine.restoreState(blob.substr(0, n))) << "prefix " << n;
  }
  EXPECT_FALSE(b.rig.engine.restoreState(blob + "x"));
  for (std::size_t i = 0; i < blob.size(); ++i) {
    std::string bad = blob;
    bad[i] = static_cast<char>(bad[i] ^ 0x41);
    EXPECT_FALSE(b.rig.engine.restoreState(bad)) << "byte " << i;
  }
  EXPECT_TRUE(b.rig.rec.hasError("state-corrupt"));
  EXPECT_TRUE(b.rig.rec.hasError("state-mismatch"));  // damaged fingerprint bytes
  EXPECT_EQ(b.rig.engine.saveState(), before);          // refused restores change nothing
  EXPECT_TRUE(b.rig.engine.hostErrorsOccurred());       // the host passed a bad blob:
  EXPECT_FALSE(b.rig.engine.errorsOccurred());          // not a behavior error
}

TEST(State, ValuesOutOfRangeAreRefusedEvenWithAValidChecksum) {
  trace::SymbolTable table = soccerTable();
  Player a(table, "soccer", 3, 5);
  for (int t = 0; t < 80; ++t) a.tick(t);
  const std::string blob = a.engine.saveState();
  Player b(table, "soccer", 3, 5);
  const std::string before = b.engine.saveState();
  // Every single-byte change of the payload, resealed: refused or accepted, never a crash
  // (the sanitizer build makes "never UB" checkable); an accepted blob still runs.
  int refused = 0;
  for (std::size_t i = 24; i + 8 < blob.size(); ++i) {
    for (unsigned char x : {0x01, 0x80, 0xff}) {
      std::string bad = blob;
      bad[i] = static_cast<char>(bad[i] ^ x);
      reseal(bad);
      if (!b.engine.restoreState(bad)) {
        ++refused;
        continue;
      }
      for (int t = 80; t < 83; ++t) b.tick(t);
      ASSERT_TRUE(b.engine.restoreState(before));
    }
  }
  EXPECT_GT(refused, 0);
  EXPECT_TRUE(b.rec.hasError("state-corrupt"));
}

TEST(State, ForeignBlobsAndUnloadedEnginesAreRefused) {
  Example example;
  example.tick(0);
  trace::SymbolTable table = soccerTable();
  Player soccer(table, "soccer", 1, 1);
  soccer.tick(0);
  EXPECT_FALSE(soccer.engine.restoreState(example.rig.engine.saveState()));
  EXPECT_TRUE(soccer.rec.hasError("state-mismatch"));
  EXPECT_FALSE(example.rig.engine.restoreState(soccer.engine.saveState()));
  EXPECT_TRUE(example.rig.rec.hasError("state-mismatch"));

  // Same IC, different registrations: another fingerprint.
  Rig other;
  other.engine.registerEnumElement("example.mode", "example.mode.idle", 10);
  other.engine.registerEnumElement("example.mode", "example.mode.approach", 20);
  other.engine.registerEnumElement("example.mode", "example.mode.done", 30);
  other.engine.registerEnumeratedOutputSymbol("example.mode", "example.mode", &other.ev("example.mode"));
  other.decimalOutput("example.speed");
  other.decimalOutput("example.extra");
  other.booleanInput("example.ball_seen");
  other.engine.registerDecimalInputSymbol("example.distance_to", [] { return 0.0; });
  other.engine.registerInputSymbolDecimalParameter("example.distance_to", "example.distance_to.x", &other.dv("x"));
  other.engine.registerInputSymbolDecimalParameter("example.distance_to", "example.distance_to.y", &other.dv("y"));
  other.behavior("example_stand");
  other.load(readFile(XABSL_TEST_DATA "/worked_example.ic"));
  EXPECT_FALSE(other.engine.restoreState(example.rig.engine.saveState()));
  EXPECT_TRUE(other.rec.hasError("state-mismatch"));

  Recorder rec;
  Engine unloaded(&rec);
  EXPECT_EQ(unloaded.saveState(), "");
  EXPECT_FALSE(unloaded.restoreState(example.rig.engine.saveState()));
  EXPECT_TRUE(rec.hasError("not-loaded"));
}

}  // namespace
}  // namespace xabsl::test
