// What a robot program meets when it embeds the engine: every missing binding
// reported by one load, loading for the selected agents only, the digest check,
// enumerated inputs out of range, and host mistakes kept apart from behavior errors.
#include <stdexcept>
#include <thread>

#include "test_support.h"
#include "xabsl/trace.h"

namespace xabsl::test {
namespace {

const char* kValid = "0 0 1 root 0 1 s n s 0 0 t s 1 ag root";
const char* kValidSha256 = "9d9b3886219830f177c6b65163bd92d6264aeded5f8c20e7c5189e2a2868b7af";

const Diagnostic* find(const LoadResult& r, const std::string& code, const std::string& inMessage) {
  for (const auto& d : r.diagnostics)
    if (d.code == code && d.message.find(inMessage) != std::string::npos) return &d;
  return nullptr;
}

// root uses an output, an input (twice), a basic behavior and an enumerated input;
// child uses a boolean output. Nothing is registered.
const char* kUsesEverything =
    "0 0 2 root 0 child 0\n"
    "1 s n s\n"
    "0 4 d out1 i ball.x 0\n"
    "a walk 1 d walk.speed i ball.x 0\n"
    "o child 0\n"
    "e mode v mode.fast\n"
    "i c i game.state 0 v game.state.playing t s t s\n"
    "1 s n s 0 1 b out2 v true t s\n"
    "1 ag root";

TEST(MissingBindings, OneLoadReportsEveryMissingName) {
  Rig r;
  LoadResult res = r.engine.load(kUsesEverything);
  ASSERT_FALSE(res.ok);
  EXPECT_FALSE(r.engine.isLoaded());
  const Diagnostic* out1 = find(res, "unknown-symbol", "decimal output symbol 'out1'");
  const Diagnostic* ballX = find(res, "unknown-symbol", "decimal input symbol 'ball.x'");
  const Diagnostic* walk = find(res, "unknown-behavior", "'walk'");
  const Diagnostic* mode = find(res, "unknown-symbol", "enumerated output symbol 'mode'");
  const Diagnostic* state = find(res, "unknown-symbol", "enumerated input symbol 'game.state'");
  const Diagnostic* out2 = find(res, "unknown-symbol", "boolean output symbol 'out2'");
  ASSERT_TRUE(out1 && ballX && walk && mode && state && out2) << res.toString();
  EXPECT_EQ(res.diagnostics.size(), 6u) << res.toString();  // once per name
  // Each at its first use, with the option and state that use it.
  EXPECT_EQ(out1->line, 3u);
  EXPECT_EQ(out1->column, 7u);
  EXPECT_EQ(ballX->line, 3u);
  EXPECT_EQ(ballX->column, 14u);
  EXPECT_NE(ballX->message.find("first of 2 uses"), std::string::npos) << ballX->message;
  EXPECT_EQ(ballX->context, "option 'root' > state 's' > action 1 > assignment to 'out1'");
  EXPECT_EQ(walk->line, 4u);
  EXPECT_EQ(state->context, "option 'root' > state 's' > decision tree");
  EXPECT_EQ(out2->context, "option 'child' > state 's' > action 1");
  for (const auto& d : res.diagnostics) EXPECT_EQ(d.origin, Diagnostic::Origin::Host) << d.toString();
  EXPECT_TRUE(r.engine.hostErrorsOccurred());
}

TEST(MissingBindings, RegisteringWhatWasListedMakesTheLoadSucceed) {
  Rig r;
  r.decimalOutput("out1");
  r.decimalInput("ball.x");
  r.booleanOutput("out2");
  double speed = 0;
  r.engine.registerBasicBehavior("walk", [&] { r.log.push_back("walk " + std::to_string(speed)); });
  r.engine.registerBasicBehaviorDecimalParameter("walk", "walk.speed", &speed);
  r.engine.registerEnumElement("mode", "mode.fast", 0);
  r.engine.registerEnumeratedOutputSymbol("mode", "mode", &r.ev("mode"));
  r.engine.registerEnumElement("game.state", "game.state.playing", 3);
  r.engine.registerEnumeratedInputSymbol("game.state", "game.state", &r.ev("game.state"));
  r.ev("game.state") = 3;
  r.dv("ball.x") = 2.5;
  r.load(kUsesEverything);
  r.engine.execute(0);
  EXPECT_EQ(r.dv("out1"), 2.5);
  EXPECT_TRUE(r.bv("out2"));
  ASSERT_EQ(r.log.size(), 1u);
  EXPECT_EQ(r.log[0], "walk 2.500000");
}

TEST(MissingBindings, ElementsParametersAndWrongTypesToo) {
  Rig r;
  r.engine.registerEnumElement("E", "E.a", 0);
  r.engine.registerEnumeratedOutputSymbol("e", "E", &r.ev("e"));
  r.behavior("kick");
  r.booleanInput("speed");  // the code reads a decimal `speed`
  LoadResult res = r.engine.load(
      "0 0 1 root 0 1 s n s 0 3 e e v E.b a kick 1 d kick.force v 1 a kick 1 d kick.force v 2 "
      "i > i speed 0 v 1 t s t s 1 ag root");
  ASSERT_FALSE(res.ok);
  EXPECT_TRUE(find(res, "unknown-element", "'E.b' is not a registered element of enumeration 'E'")) << res.toString();
  const Diagnostic* force = find(res, "unknown-parameter", "'kick.force'");
  ASSERT_TRUE(force) << res.toString();
  EXPECT_NE(force->message.find("first of 2 uses"), std::string::npos);
  EXPECT_TRUE(find(res, "unknown-symbol", "(it is registered as boolean)")) << res.toString();
  EXPECT_EQ(res.diagnostics.size(), 3u) << res.toString();
}

TEST(MissingBindings, AStructuralErrorEndsTheListAndComesLast) {
  Rig r;
  LoadResult res = r.engine.load("0 0 1 root 0 1 s n s 0 2 d a v 1 d b v 1 t nowhere 1 ag root");
  ASSERT_EQ(res.diagnostics.size(), 3u) << res.toString();
  EXPECT_EQ(res.diagnostics[0].code, "unknown-symbol");
  EXPECT_EQ(res.diagnostics[1].code, "unknown-symbol");
  EXPECT_EQ(res.diagnostics[2].code, "unknown-state");
  EXPECT_EQ(res.diagnostics[2].origin, Diagnostic::Origin::Behavior);
}

// Agent `a` runs option `ra` (output `x`); agent `b` runs `rb`, which calls
// `shared` and sets `y`; `shared` sets `x`.
const char* kTwoAgents =
    "0 0 3 ra 0 rb 0 shared 0 "
    "1 s n s 0 1 d x v 1 t s "
    "1 s n s 0 2 o shared 0 d y v 2 t s "
    "1 s n s 0 1 d x v 3 t s "
    "2 a ra b rb";

TEST(SelectedAgents, OnlyTheirOptionsNeedBindings) {
  Rig r;
  r.decimalOutput("x");
  LoadResult all = Rig().engine.load(kTwoAgents);
  EXPECT_FALSE(all.ok);  // by default every option needs its symbols, as in the reference

  LoadOptions only;
  only.agents = {"a"};
  LoadResult res = r.engine.load(kTwoAgents, only);
  ASSERT_TRUE(res.ok) << res.toString();
  EXPECT_EQ(r.engine.selectedAgent(), "a");
  r.engine.execute(0);
  EXPECT_EQ(r.dv("x"), 1);
  EXPECT_FALSE(r.engine.hostErrorsOccurred());
  // What needs `y` cannot run; what does not still can.
  EXPECT_FALSE(r.engine.selectAgent("b"));
  EXPECT_TRUE(r.rec.hasError("agent-not-bound"));
  EXPECT_FALSE(r.engine.addRootOption("rb"));
  EXPECT_TRUE(r.rec.hasError("option-not-bound"));
  EXPECT_TRUE(r.engine.addRootOption("shared"));
  r.engine.execute(10);
  EXPECT_EQ(r.dv("x"), 3);
  EXPECT_TRUE(r.engine.hostErrorsOccurred());
  EXPECT_FALSE(r.engine.errorsOccurred());
}

TEST(SelectedAgents, MissingBindingsOfASelectedAgentAreStillReported) {
  Rig r;
  r.decimalOutput("x");
  LoadOptions only;
  only.agents = {"b"};
  LoadResult res = r.engine.load(kTwoAgents, only);
  ASSERT_FALSE(res.ok);
  ASSERT_EQ(res.diagnostics.size(), 1u) << res.toString();
  EXPECT_NE(res.diagnostics[0].message.find("'y'"), std::string::npos);
  EXPECT_EQ(res.diagnostics[0].context, "option 'rb' > state 's' > action 2");
}

TEST(SelectedAgents, AnUnknownAgentIsRefused) {
  Rig r;
  LoadOptions only;
  only.agents = {"nobody"};
  LoadResult res = r.engine.load(kValid, only);
  ASSERT_FALSE(res.ok);
  EXPECT_EQ(res.diagnostics.back().code, "unknown-agent");
}

TEST(Digest, MatchingDigestLoadsAndAnyOtherIsRefused) {
  LoadOptions good;
  good.expectedSha256 = kValidSha256;
  EXPECT_TRUE(Rig().engine.load(kValid, good).ok);
  std::string upper = kValidSha256;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  good.expectedSha256 = upper;
  EXPECT_TRUE(Rig().engine.load(kValid, good).ok);

  // One flipped bit that still parses: agent `ag` becomes `ah`.
  const std::string flipped = "0 0 1 root 0 1 s n s 0 0 t s 1 ah root";
  Rig r;
  LoadOptions check;
  check.expectedSha256 = kValidSha256;
  LoadResult res = r.engine.load(flipped, check);
  ASSERT_FALSE(res.ok);
  EXPECT_EQ(res.diagnostics.back().code, "digest-mismatch");
  EXPECT_FALSE(r.engine.isLoaded());
  EXPECT_TRUE(Rig().engine.load(flipped).ok);  // without the digest it would have run
}

// Enumeration G: 0 and 1; the decision reads `g`.
const char* kReadsG = "0 0 1 root 0 1 s n s 0 0 i c i g 0 v G.b t s t s 1 ag root";

TEST(EnumeratedInputs, AValueOutsideTheEnumerationIsReportedOncePerValue) {
  Rig r;
  r.engine.registerEnumElement("G", "G.a", 0);
  r.engine.registerEnumElement("G", "G.b", 1);
  r.engine.registerEnumeratedInputSymbol("g", "G", &r.ev("g"));
  r.load(kReadsG);
  r.engine.execute(0);
  EXPECT_TRUE(r.rec.messages.empty());
  r.ev("g") = 7;
  r.engine.execute(1);
  r.engine.execute(2);
  ASSERT_EQ(r.rec.messages.size(), 1u);
  EXPECT_EQ(r.rec.messages[0].code, "enumerated-value-out-of-range");
  EXPECT_NE(r.rec.messages[0].message.find("'g' has the value 7"), std::string::npos);
  r.ev("g") = -1;
  r.engine.execute(3);
  r.ev("g") = 7;
  r.engine.execute(4);
  EXPECT_EQ(r.rec.messages.size(), 2u);
  EXPECT_FALSE(r.engine.errorsOccurred());  // a message, not an error
}

TEST(EnumeratedInputs, GettersAndSparseEnumerationsAreCheckedToo) {
  Rig r;
  r.engine.registerEnumElement("G", "G.a", 0);
  r.engine.registerEnumElement("G", "G.b", 5);
  int value = 5;
  r.engine.registerEnumeratedInputSymbol("g", "G", [&] { return value; });
  r.load(kReadsG);
  r.engine.execute(0);
  value = 3;  // between the elements
  r.engine.execute(1);
  ASSERT_EQ(r.rec.messages.size(), 1u);
  EXPECT_NE(r.rec.messages[0].message.find("the value 3"), std::string::npos);
}

TEST(EnumeratedInputs, NoiseIsReportedBoundedly) {
  Rig r;
  r.engine.registerEnumElement("G", "G.a", 0);
  r.engine.registerEnumElement("G", "G.b", 1);
  r.engine.registerEnumeratedInputSymbol("g", "G", &r.ev("g"));
  r.load(kReadsG);
  for (int v = 2; v < 1000; ++v) {
    r.ev("g") = v;
    r.engine.execute(static_cast<TimeMs>(v));
  }
  EXPECT_EQ(r.rec.messages.size(), 17u);
  EXPECT_NE(r.rec.messages.back().message.find("not reported"), std::string::npos);
}

TEST(ErrorState, HostMistakesAfterLoadDoNotLookLikeBehaviorErrors) {
  Rig r;
  r.load(kValid);
  EXPECT_FALSE(r.engine.registerDecimalOutputSymbol("late", &r.dv("late")));
  EXPECT_FALSE(r.engine.selectAgent("nobody"));
  EXPECT_FALSE(r.engine.addRootOption("nothing"));
  EXPECT_FALSE(r.engine.setRootDecimalParameter(0, "nope", 1));
  EXPECT_TRUE(r.engine.hostErrorsOccurred());
  EXPECT_FALSE(r.engine.errorsOccurred());
  for (const auto& d : r.rec.errors) EXPECT_EQ(d.origin, Diagnostic::Origin::Host) << d.toString();
  EXPECT_EQ(r.rec.errors.size(), 4u);
  r.engine.execute(0);
  EXPECT_FALSE(r.engine.errorsOccurred());
  r.engine.clearHostErrors();
  EXPECT_FALSE(r.engine.hostErrorsOccurred());
}

TEST(ErrorState, ExecuteBeforeLoadIsAHostMistake) {
  Rig r;
  r.engine.execute(0);
  EXPECT_TRUE(r.engine.hostErrorsOccurred());
  EXPECT_FALSE(r.engine.errorsOccurred());
  EXPECT_TRUE(r.rec.hasError("not-loaded"));
}

TEST(HostCallbacks, AThrowingCallbackLeavesExecuteAndTheNextTickContinues) {
  // root calls `child`, whose state runs basic behavior `step`; `count` counts the ticks.
  Rig r;
  r.decimalOutput("count");
  bool fail = false;
  int steps = 0;
  r.engine.registerBasicBehavior("step", [&] {
    ++steps;
    if (fail) throw std::runtime_error("sensor gone");
  });
  r.load("0 0 2 root 0 child 0 "
         "2 a n b n a 0 1 o child 0 i > t v 150 t b t a 0 1 o child 0 t b "
         "1 s n s 0 2 d count + o count v 1 a step 0 t s "
         "1 ag root");
  r.engine.execute(0);
  r.engine.execute(100);
  fail = true;
  EXPECT_THROW(r.engine.execute(200), std::runtime_error);
  fail = false;
  r.engine.execute(300);
  r.engine.execute(400);
  EXPECT_EQ(steps, 5);
  EXPECT_EQ(r.dv("count"), 5);  // the assignment before the throw took effect
  EXPECT_FALSE(r.engine.errorsOccurred()) << (r.rec.errors.empty() ? "" : r.rec.errors[0].toString());
  EXPECT_FALSE(r.rec.hasError("option-executed-twice"));
  // The options whose subtree threw count as not having run at 200: root started over at 300
  // (option_time 100 at 400, not yet past 150).
  EXPECT_EQ(r.tree(), "root:a child:s @step");
  r.engine.execute(500);
  EXPECT_EQ(r.tree(), "root:b child:s @step");
}

// One engine per thread, nothing shared but the (read-only) intermediate code text:
// two threads give the traces one thread gives.
TEST(Threads, EnginesOnTwoThreadsAreIndependent) {
  const std::string ic = readFile(std::string(XABSL_TINY_SOCCER) + "/tiny_soccer.ic");
  trace::SymbolTable table;
  std::string why;
  ASSERT_TRUE(table.parse(readFile(std::string(XABSL_TINY_SOCCER) + "/tiny_soccer.syms"), why)) << why;
  auto run = [&](std::uint64_t seed, std::string& out) {
    trace::RandomHost host(table, seed, 1);  // outlives the engine
    Engine engine;
    host.registerWith(engine);
    ASSERT_TRUE(engine.load(ic));  // a load that fails is a failure here, not an empty trace
    for (int t = 0; t < 2000; ++t) {
      host.beginTick(t);
      engine.execute(static_cast<TimeMs>(33 * t));
      out += trace::traceLine(engine, t);
    }
  };
  std::string alone1, alone2, threaded1, threaded2;
  run(1, alone1);
  run(2, alone2);
  std::thread a([&] { run(1, threaded1); });
  std::thread b([&] { run(2, threaded2); });
  a.join();
  b.join();
  ASSERT_FALSE(alone1.empty());
  EXPECT_EQ(threaded1, alone1);
  EXPECT_EQ(threaded2, alone2);
}

}  // namespace
}  // namespace xabsl::test
