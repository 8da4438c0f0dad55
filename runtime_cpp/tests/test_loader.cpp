// Loader robustness: every check of engine.md §11.2 and IC §10, truncated and
// mutated input, hostile counts and nesting. Bad input must give a diagnostic
// naming the token position and the element being built, never a crash.
#include <random>

#include "test_support.h"
#include "xabsl/trace.h"

namespace xabsl::test {
namespace {

const char* kValid = "0 0 1 root 0 1 s n s 0 0 t s 1 ag root";

Diagnostic loadError(const std::string& ic, void (*setup)(Rig&) = nullptr) {
  Rig r;
  if (setup) setup(r);
  LoadResult res = r.engine.load(ic);
  EXPECT_FALSE(res.ok) << ic;
  EXPECT_FALSE(r.engine.isLoaded());
  if (res.diagnostics.empty()) return {};
  return res.diagnostics.back();
}

TEST(Loader, MinimalBehaviorLoads) {
  Rig r;
  r.load(kValid);
  EXPECT_EQ(r.engine.agentCount(), 1);
  EXPECT_EQ(r.engine.selectedAgent(), "ag");
}

TEST(Loader, CommentsAndLayoutAreIgnored) {
  Rig r;
  r.load("// Intermediate code for the agents of X\r\n# another header line\r\n\r\n0\r\n0\r\n\r\n1\r\nroot 0\r\n"
         "\r\n1\r\ns n // a comment between tokens\r\n\r\ns\r\n0\r\n0\r\nt s\r\n\r\n\r\n\r\n1\r\nag root\r\n");
}

TEST(Loader, ErrorNamesPositionAndContext) {
  Diagnostic d = loadError("0 0 1 root 0\n1 s n s\n0 0 t nowhere\n1 ag root");
  EXPECT_EQ(d.code, "unknown-state");
  EXPECT_EQ(d.line, 3u);
  EXPECT_EQ(d.column, 7u);
  EXPECT_EQ(d.context, "option 'root' > state 's' > decision tree");
  EXPECT_NE(d.toString().find("3:7: error[unknown-state]"), std::string::npos);
}

TEST(Loader, ChecksOfTheReference) {
  EXPECT_EQ(loadError("0 0 1 root 0 1 s n s 0 1 o nope 0 t s 1 ag root").code, "unknown-option");
  EXPECT_EQ(loadError("0 0 1 root 0 1 s n s 0 1 a nope 0 t s 1 ag root").code, "unknown-behavior");
  EXPECT_EQ(loadError("0 0 1 root 0 1 s n s 0 1 d nope v 1 t s 1 ag root").code, "unknown-symbol");
  EXPECT_EQ(loadError("0 0 1 root 0 1 s n s 0 0 i i nope 0 t s t s 1 ag root").code, "unknown-symbol");
  EXPECT_EQ(loadError("0 0 1 root 0 1 s n s 0 0 i ? t s t s 1 ag root").code, "unknown-expression-code");
  EXPECT_EQ(loadError("0 0 1 root 0 1 s n s 0 0 z 1 ag root").code, "unknown-statement-code");
  EXPECT_EQ(loadError("0 0 1 root 0 1 s n s 0 0 i = p root.x v 1 t s t s 1 ag root").code, "unknown-parameter");
  EXPECT_EQ(loadError("0 0 1 root 1 b root.x 1 s n s 0 0 i = p root.x v 1 t s t s 1 ag root").code,
            "parameter-type-mismatch");
  EXPECT_EQ(loadError("0 0 2 c 1 d c.p root 0 1 s n s 0 0 t s 1 s n s 0 1 o c 1 d c.q v 1 t s 1 ag root").code,
            "unknown-parameter");
  EXPECT_EQ(loadError("0 0 1 root 1 e E root.m 1 s n s 0 0 t s 1 ag root").code, "unknown-enumeration");
  EXPECT_EQ(loadError("0 1 e E x 1 root 0 1 s n s 0 0 t s 1 ag root").code, "unknown-enumeration");
  EXPECT_EQ(loadError("1 E 0 1 e E x 1 root 0 1 s n s 0 0 t s 1 ag root").code, "empty-enumeration");
  EXPECT_EQ(loadError("1 E 1 E.a 1 e E x 1 root 0 1 s n s 0 1 e x v E.b t s 1 ag root").code, "unknown-element");
  EXPECT_EQ(loadError("2 E 1 E.a F 1 F.a 1 e E x 1 root 1 e F root.f 1 s n s 0 1 e x p root.f t s 1 ag root").code,
            "enumeration-mismatch");
  EXPECT_EQ(loadError("2 E 1 E.a F 1 F.a 0 2 c 1 e E c.m root 0 1 s n s 0 0 t s "
                      "1 s n s 0 1 o c 1 e F c.m v F.a t s 1 ag root")
                .code,
            "enumeration-mismatch");
}

TEST(Loader, ReferenceCrashesBecomeErrors) {  // IC §10
  EXPECT_EQ(loadError("0 0 1 root 0 1 s n nope 0 0 t s 1 ag root").code, "unknown-state");
  EXPECT_EQ(loadError("0 0 1 root 0 1 s n s 0 0 t s 1 ag nope").code, "unknown-option");
  EXPECT_EQ(loadError("0 0 1 root 0 1 s n s 0 0 t s 0").code, "no-agents");
  EXPECT_EQ(loadError("0 0 1 root 0 1 s n s 0 1 y x t s 1 ag root").code, "unknown-action-code");
  EXPECT_EQ(loadError("0 0 1 root 0 1 s q s 0 0 t s 1 ag root").code, "unknown-state-kind");
  EXPECT_EQ(loadError("0 0 1 root 1 z root.p 1 s n s 0 0 t s 1 ag root").code, "unknown-type-code");
  EXPECT_EQ(loadError("0 1 z x 1 root 0 1 s n s 0 0 t s 1 ag root").code, "unknown-type-code");
  EXPECT_EQ(loadError("0 0 1 root 0 1 s n s").code, "unexpected-end");
  EXPECT_EQ(loadError("0 0 one root 0 1 s n s 0 0 t s 1 ag root").code, "invalid-count");
  EXPECT_EQ(loadError("0 0 1 root 0 1 s c many s 0 0 t s 1 ag root").code, "invalid-number");
  EXPECT_EQ(loadError("0 0 1 root 0 1 s n s 0 1 d x v 1e999 t s 1 ag root",
                      [](Rig& r) { r.decimalOutput("x"); })
                .code,
            "invalid-number");
  EXPECT_EQ(loadError("0 0 1 root 0 1 s n s 0 1 b x v yes t s 1 ag root", [](Rig& r) { r.booleanOutput("x"); }).code,
            "invalid-boolean");
  EXPECT_EQ(loadError("0 0 1 root 0 1 s n s 7 0 t s 1 ag root").code, "invalid-target-flag");
  EXPECT_EQ(loadError("0 0 1 root 0 0 1 ag root").code, "no-states");
  EXPECT_EQ(loadError(std::string(kValid) + " extra").code, "trailing-input");
  EXPECT_EQ(loadError("0 0 2 root 0 root 0 1 s n s 0 0 t s 1 s n s 0 0 t s 1 ag root").code, "duplicate-option");
  EXPECT_EQ(loadError("0 0 1 root 0 2 s n s n s 0 0 t s 0 0 t s 1 ag root").code, "duplicate-state");
  EXPECT_EQ(loadError("0 0 1 root 0 1 s n s 0 0 t s 2 ag root ag root").code, "duplicate-agent");
  EXPECT_EQ(loadError("0 0 1 1root 0 1 s n s 0 0 t s 1 ag 1root").code, "invalid-name");
}

TEST(Loader, LongNamesAreFine) {
  std::string n(300, 'x');
  Rig r;
  r.load("0 0 1 " + n + " 0 1 s n s 0 0 t s 1 ag " + n);
  r.engine.execute(0);
  EXPECT_EQ(r.engine.optionInfo(0).name, n);
}

TEST(Loader, OptionGraphLoopIsRefused) {
  Diagnostic d = loadError("0 0 3 a 0 b 0 c 0 "
                           "1 s n s 0 1 o b 0 t s "
                           "1 s n s 0 1 o c 0 t s "
                           "1 s n s 0 1 o a 0 t s "
                           "1 ag a");
  EXPECT_EQ(d.code, "option-graph-loop");
  EXPECT_NE(d.message.find("a > b > c > a"), std::string::npos) << d.message;
  EXPECT_EQ(loadError("0 0 1 a 0 1 s n s 0 1 o a 0 t s 1 ag a").code, "option-graph-loop");
}

TEST(Loader, ExecuteAfterFailedLoadReportsError) {
  Rig r;
  ASSERT_FALSE(r.engine.load("0 0 1 a 0 1 s n s 0 1 o a 0 t s 1 ag a").ok);
  r.rec.errors.clear();
  r.engine.execute(0);
  EXPECT_TRUE(r.rec.hasError("not-loaded"));
  EXPECT_TRUE(r.engine.activationGraph().nodes.empty());
}

TEST(Loader, DiamondIsNotALoop) {
  Rig r;
  r.load("0 0 4 a 0 b 0 c 0 d 0 "
         "1 s n s 0 2 o b 0 o c 0 t s "
         "1 s n s 0 1 o d 0 t s "
         "1 s n s 0 0 t s "
         "1 s n s 0 0 t s "
         "1 ag a");
}

TEST(Loader, SecondLoadIsRejected) {
  Rig r;
  r.load(kValid);
  LoadResult again = r.engine.load(kValid);
  EXPECT_FALSE(again.ok);
  EXPECT_EQ(again.diagnostics.back().code, "already-loaded");
  EXPECT_TRUE(r.engine.isLoaded());
}

TEST(Loader, RegistrationErrorsFailTheLoad) {
  Rig r;
  r.decimalOutput("x");
  r.decimalOutput("x");
  EXPECT_TRUE(r.rec.hasError("duplicate-symbol"));
  LoadResult res = r.engine.load(kValid);
  EXPECT_FALSE(res.ok);
  EXPECT_EQ(res.diagnostics.back().code, "registration-failed");
  EXPECT_FALSE(r.engine.registerDecimalOutputSymbol("late", &r.dv("late")));
  EXPECT_TRUE(r.rec.hasError("register-after-load"));
}

TEST(Loader, HostileCountsAndNesting) {
  EXPECT_EQ(loadError("0 0 99999999999 a").code, "count-too-large");
  EXPECT_EQ(loadError("0 0 18446744073709551616 a").code, "invalid-count");
  std::string deep = "0 0 1 root 0 1 s n s 0 1 b x ";
  for (int i = 0; i < 100000; ++i) deep += "! ";
  deep += "v true t s 1 ag root";
  EXPECT_EQ(loadError(deep, [](Rig& r) { r.booleanOutput("x"); }).code, "nesting-too-deep");
  std::string deepIf = "0 0 1 root 0 1 s n s 0 0 ";
  for (int i = 0; i < 100000; ++i) deepIf += "i v true ";
  EXPECT_EQ(loadError(deepIf).code, "nesting-too-deep");
}

// Inputs built to make a loader quadratic or to expand into huge code.
TEST(Loader, HostileSizesStayFast) {
  const int n = 60000;
  // One state calling n distinct options, each referenced by parameter name lookups.
  std::string wide = "0 0 " + std::to_string(n + 1) + " root 0 ";
  for (int i = 0; i < n; ++i) wide += "c" + std::to_string(i) + " 1 d c" + std::to_string(i) + ".p ";
  wide += "1 s n s 0 " + std::to_string(n) + " ";
  for (int i = 0; i < n; ++i) wide += "o c" + std::to_string(i) + " 1 d c" + std::to_string(i) + ".p v 1 ";
  wide += "t s ";
  for (int i = 0; i < n; ++i) wide += "1 s n s 0 0 t s ";
  wide += "1 ag root";
  Rig r;
  r.load(wide);
  r.engine.execute(0);
  EXPECT_EQ(r.engine.activationGraph().nodes.size(), static_cast<std::size_t>(n + 1));

  // A callee with many parameters called many times expands to params x calls instructions.
  std::string big = "0 0 2 callee 20000";
  for (int i = 0; i < 20000; ++i) big += " d callee.p" + std::to_string(i);
  big += " root 0 1 s n s 0 0 t s 1 s n s 0 20000 ";
  for (int i = 0; i < 20000; ++i) big += "o callee 0 ";
  big += "t s 1 ag root";
  EXPECT_EQ(loadError(big).code, "code-too-large");
}

TEST(Loader, VeryDeepOptionChainIsRefused) {
  std::string ic = "0 0 2000 ";
  for (int i = 0; i < 2000; ++i) ic += "o" + std::to_string(i) + " 0 ";
  for (int i = 0; i < 2000; ++i) {
    ic += "1 s n s 0 ";
    ic += i + 1 < 2000 ? "1 o o" + std::to_string(i + 1) + " 0 " : "0 ";
    ic += "t s ";
  }
  ic += "1 ag o0";
  EXPECT_EQ(loadError(ic).code, "option-graph-too-deep");
}

// ---- truncation and mutation of real intermediate code

struct TinySoccer {
  trace::SymbolTable table;
  std::string ic;
  TinySoccer() {
    std::string err;
    EXPECT_TRUE(table.parse(readFile(XABSL_TINY_SOCCER "/tiny_soccer.syms"), err)) << err;
    ic = readFile(XABSL_TINY_SOCCER "/tiny_soccer.ic");
  }
  LoadResult load(const std::string& text, bool run) {
    Engine e;
    trace::RandomHost host(table, 1, 1);
    host.registerWith(e);
    LoadResult r = e.load(text);
    if (run)
      for (int t = 0; t < 5; ++t) {
        host.beginTick(t);
        e.execute(static_cast<TimeMs>(33 * t));
      }
    return r;
  }
};

TEST(Loader, EveryTruncationOfTinySoccerFails) {
  TinySoccer ts;
  ASSERT_TRUE(ts.load(ts.ic, true).ok);
  std::string trimmed = ts.ic;
  while (!trimmed.empty() && std::isspace(static_cast<unsigned char>(trimmed.back()))) trimmed.pop_back();
  for (std::size_t n = 0; n < trimmed.size(); ++n) {
    LoadResult r = ts.load(trimmed.substr(0, n), false);
    ASSERT_FALSE(r.ok) << "prefix of " << n << " bytes loaded";
    ASSERT_FALSE(r.diagnostics.empty());
  }
}

TEST(Loader, MutatedTinySoccerNeverCrashes) {
  TinySoccer ts;
  std::mt19937 rng(12345);
  const char alphabet[] = "0123456789 \n.-abcdeiopqstvx&|!=<>%+*";
  int loaded = 0;
  for (int i = 0; i < 1500; ++i) {
    std::string m = ts.ic;
    int edits = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < edits; ++k) {
      std::size_t pos = rng() % m.size();
      switch (rng() % 3) {
        case 0: m[pos] = alphabet[rng() % (sizeof alphabet - 1)]; break;
        case 1: m.erase(pos, 1 + rng() % 8); break;
        case 2: m.insert(pos, 1, alphabet[rng() % (sizeof alphabet - 1)]); break;
      }
      if (m.empty()) m = "0";
    }
    LoadResult r = ts.load(m, true);
    if (r.ok) ++loaded;
    else ASSERT_FALSE(r.diagnostics.empty());
  }
  SUCCEED() << loaded << " mutants still loaded";
}

}  // namespace
}  // namespace xabsl::test
