// One scenario per rule of engine.md §4-§8 and per item of its traps
// checklist (§15). Intermediate code is written inline; the loader ignores line
// layout, so each IC string lists its tokens separated by spaces.
#include "test_support.h"

#include <cmath>

namespace xabsl::test {
namespace {

// Trap 1: omitted enumerated parameters get raw 0; storage starts at the first element.
TEST(Semantics, OmittedEnumeratedParameterIsRawZero) {
  Rig r;
  r.engine.registerEnumElement("E", "E.a", 5);
  r.engine.registerEnumElement("E", "E.b", 7);
  r.load("0 0 2 child 1 e E child.m root 0 "
         "1 s n s 0 0 t s "
         "1 s n s 0 1 o child 0 t s "
         "1 ag root");
  int child = r.engine.findOption("child");
  EXPECT_EQ(r.engine.optionParameterValue(child, 0), 5);  // storage starts at the first element
  r.engine.execute(0);
  EXPECT_EQ(r.engine.optionParameterValue(child, 0), 0);  // raw 0, not E.a
}

// Trap 2: all parameters are rewritten on every call; omitted ones become 0.
TEST(Semantics, OmittedParametersAreZeroedOnEveryCall) {
  Rig r;
  r.booleanInput("flag");
  r.load("0 0 2 child 2 d child.p b child.q root 0 "
         "1 s n s 0 0 t s "
         "2 a n b n a "
         "0 1 o child 2 d child.p v 3 b child.q v true i i flag 0 t b t a "
         "0 1 o child 0 i i flag 0 t b t a "
         "1 ag root");
  int child = r.engine.findOption("child");
  r.engine.execute(0);
  EXPECT_EQ(r.engine.optionParameterValue(child, 0), 3);
  EXPECT_EQ(r.engine.optionParameterValue(child, 1), 1);
  r.bv("flag") = true;
  r.engine.execute(100);
  EXPECT_EQ(r.tree(), "root:b child:s");
  EXPECT_EQ(r.engine.optionParameterValue(child, 0), 0);
  EXPECT_EQ(r.engine.optionParameterValue(child, 1), 0);
}

// Trap 3: inactive options keep their state and parameters; reactivation
// restarts at the initial state; staying active keeps the state across parents.
const char* kThreeLevel =
    "0 0 2 child 1 d child.p root 0 "
    // child: s0 -> s1 immediately, s1 stays
    "2 s0 n s1 n s0 0 0 t s1 0 0 t s1 "
    // root: a calls child(p=1), b calls child(p=2), c calls nothing; moves by input `go` (0,1,2)
    "3 a n b n c n a "
    "0 1 o child 1 d child.p v 1 i = i go 0 v 1 t b i = i go 0 v 2 t c t a "
    "0 1 o child 1 d child.p v 2 i = i go 0 v 0 t a i = i go 0 v 2 t c t b "
    "0 0 i = i go 0 v 0 t a i = i go 0 v 1 t b t c "
    "1 ag root";

TEST(Semantics, StateSurvivesParentChangeAndRestartsAfterInactivity) {
  Rig r;
  r.decimalInput("go");
  r.load(kThreeLevel);
  int child = r.engine.findOption("child");
  r.engine.execute(0);
  EXPECT_EQ(r.tree(), "root:a child:s1");
  r.dv("go") = 1;
  r.engine.execute(100);  // parent changes state, child stays active: keeps s1 and its timer
  EXPECT_EQ(r.tree(), "root:b child:s1");
  EXPECT_EQ(r.node("child")->behaviorTime, 100u);
  r.dv("go") = 2;
  r.engine.execute(200);
  EXPECT_EQ(r.tree(), "root:c");
  EXPECT_EQ(r.engine.optionActiveState(child), 1);      // stale state kept
  EXPECT_EQ(r.engine.optionParameterValue(child, 0), 2);  // stale parameters kept
  EXPECT_FALSE(r.engine.optionWasActive(child));
  r.dv("go") = 0;
  r.engine.execute(300);
  EXPECT_EQ(r.tree(), "root:a child:s1");
  EXPECT_EQ(r.node("child")->previousState, 0);  // restarted in s0, then one transition
  EXPECT_EQ(r.node("child")->behaviorTime, 0u);
}

// Trap 4: decision before actions, the initial state's decision runs in the
// activation tick, at most one transition per tick.
TEST(Semantics, OneTransitionPerTickAndInitialDecisionRuns) {
  Rig r;
  r.decimalOutput("out");
  r.load("0 0 1 root 0 "
         "3 a n b n c n a "
         "0 1 d out v 1 t b "
         "0 1 d out v 2 t c "
         "0 1 d out v 3 t c "
         "1 ag root");
  r.engine.execute(0);
  EXPECT_EQ(r.tree(), "root:b");
  EXPECT_EQ(r.dv("out"), 2);  // a's actions never ran
  r.engine.execute(10);
  EXPECT_EQ(r.tree(), "root:c");
  EXPECT_EQ(r.dv("out"), 3);
}

// Trap 5: stay and goto-self never reset state_time.
TEST(Semantics, StayAndSelfGotoKeepStateTime) {
  Rig r;
  r.decimalOutput("st");
  r.booleanInput("self");
  r.load("0 0 1 root 0 "
         "1 a n a "
         "0 1 d st s i i self 0 t a t a "
         "1 ag root");
  r.engine.execute(1000);
  EXPECT_EQ(r.dv("st"), 0);
  r.engine.execute(1250);
  EXPECT_EQ(r.dv("st"), 250);
  r.bv("self") = true;
  r.engine.execute(1500);
  EXPECT_EQ(r.dv("st"), 500);
}

// state_time is 0 in the actions after a transition; option_time counts from activation.
TEST(Semantics, TimersAfterTransition) {
  Rig r;
  r.decimalOutput("st");
  r.decimalOutput("ot");
  r.load("0 0 1 root 0 "
         "2 a n b n a "
         "0 0 i > s v 100 t b t a "
         "0 2 d st s d ot t t b "
         "1 ag root");
  r.engine.execute(50);
  r.engine.execute(200);  // a's state_time 150 > 100 -> b
  EXPECT_EQ(r.dv("st"), 0);
  EXPECT_EQ(r.dv("ot"), 150);
  r.engine.execute(260);
  EXPECT_EQ(r.dv("st"), 60);
  EXPECT_EQ(r.dv("ot"), 210);
}

// Trap 6: action_done sees the child's state of the previous tick; basic behaviors never count.
TEST(Semantics, ActionDoneLagsOneTickAndIgnoresBasicBehaviors) {
  Rig r;
  r.behavior("bb");
  r.load("0 0 2 child 0 root 0 "
         "2 w n done n w 0 0 t done 1 0 t done "
         "2 run n fin n run "
         "0 2 a bb 0 o child 0 i t t fin t run "
         "1 0 t fin "
         "1 ag root");
  r.engine.execute(0);  // child enters done in tick 0
  EXPECT_EQ(r.tree(), "root:run @bb child:done");
  r.engine.execute(10);  // parent sees it now
  EXPECT_EQ(r.tree(), "root:fin");
}

TEST(Semantics, ActionDoneFalseWithOnlyBasicBehaviors) {
  Rig r;
  r.behavior("bb");
  r.load("0 0 1 root 0 "
         "2 run n fin n run "
         "0 1 a bb 0 i t t fin t run "
         "1 0 t fin "
         "1 ag root");
  for (TimeMs t = 0; t < 50; t += 10) r.engine.execute(t);
  EXPECT_EQ(r.tree(), "root:run @bb");
}

// A condition that compares one enumerated input variable or state_time with a constant, or is
// action_done, runs as one instruction with its jump; a compared value that ends a conditional
// expression (a jump lands between it and the compare) does not.
TEST(Semantics, FusedConditionsAndAConditionalExpressionCompared) {
  Rig r;
  r.engine.registerEnumElement("E", "E.a", 0);
  r.engine.registerEnumElement("E", "E.b", 1);
  r.engine.registerEnumeratedInputSymbol("x", "E", &r.ev("x"));
  r.engine.registerEnumeratedInputSymbol("y", "E", &r.ev("y"));
  r.booleanInput("c");
  r.load("0 0 1 root 0 "
         "3 a n hit n miss n a "
         "0 0 i c q i c 0 i x 0 i y 0 v E.b t hit t miss "  // (c ? x : y) == E.b
         "0 0 i > q i c 0 s v 5 v 100 t miss t hit "       // (c ? state_time : 5) > 100
         "0 0 i c i x 0 v E.b t hit t miss "                // x == E.b
         "1 ag root");
  r.ev("x") = 0;
  r.ev("y") = 1;
  r.engine.execute(0);  // a: c is false, y == E.b
  EXPECT_EQ(r.tree(), "root:hit");
  r.bv("c") = true;
  r.engine.execute(10);  // hit: c, state_time 10 is not > 100
  EXPECT_EQ(r.tree(), "root:hit");
  r.engine.execute(200);  // state_time 200 > 100
  EXPECT_EQ(r.tree(), "root:miss");
  r.engine.execute(210);  // miss: x is E.a
  EXPECT_EQ(r.tree(), "root:miss");
  r.ev("x") = 1;
  r.engine.execute(220);
  EXPECT_EQ(r.tree(), "root:hit");
  r.bv("c") = false;
  r.engine.execute(230);  // hit: 5 is not > 100
  EXPECT_EQ(r.tree(), "root:hit");
  r.bv("c") = true;
  r.engine.execute(500);  // state_time 280 > 100
  EXPECT_EQ(r.tree(), "root:miss");
  r.ev("x") = 4;  // no element: reported by the fused compare, which is false
  r.engine.execute(510);
  EXPECT_EQ(r.tree(), "root:miss");
  ASSERT_EQ(r.rec.messages.size(), 1u);
  EXPECT_NE(r.rec.messages[0].message.find("'x' has the value 4"), std::string::npos);
}

// Trap 7: assignments write through immediately, the last one wins, `o` reads
// the current host value, unassigned symbols keep theirs.
TEST(Semantics, OutputsImmediateLastWinsAndReadBack) {
  Rig r;
  r.decimalOutput("x");
  r.decimalOutput("y");
  r.decimalOutput("untouched");
  r.load("0 0 2 child 0 root 0 "
         "1 s n s 0 1 d x v 5 t s "
         "1 s n s 0 4 d x v 1 o child 0 d y o x d x + o x v 10 t s "
         "1 ag root");
  r.dv("untouched") = 42;
  r.engine.execute(0);
  EXPECT_EQ(r.dv("y"), 5);   // read the child's assignment
  EXPECT_EQ(r.dv("x"), 15);  // parent's later assignment wins
  EXPECT_EQ(r.dv("untouched"), 42);
  EXPECT_FALSE(r.engine.outputSymbolWasSet(r.engine.findOutputSymbol("untouched", SymbolType::Decimal)));
}

TEST(Semantics, SetterCalledForEveryAssignment) {
  Rig r;
  std::vector<double> sets;
  double stored = 0;
  r.engine.registerDecimalOutputSymbol("x", std::function<void(double)>([&](double v) {
                                          sets.push_back(v);
                                          stored = v;
                                        }),
                                        std::function<double()>([&] { return stored; }));
  r.load("0 0 1 root 0 1 s n s 0 3 d x v 1 d x v 2 d x + o x v 1 t s 1 ag root");
  r.engine.execute(0);
  EXPECT_EQ(sets, (std::vector<double>{1, 2, 3}));
}

// Trap 8: inputs are re-read (parameters re-written) on every evaluation;
// short-circuit and untaken branches skip them.
TEST(Semantics, InputsReadOnEveryUseAndSkippedWhenNotEvaluated) {
  Rig r;
  int calls = 0;
  double arg = -1;
  int changed = 0;
  r.engine.registerDecimalInputSymbol("f", [&] {
    ++calls;
    return arg * 2;
  });
  r.engine.registerInputSymbolDecimalParameter("f", "f.a", &arg);
  r.engine.registerInputSymbolParametersChanged("f", [&] { ++changed; });
  r.booleanInput("no");
  r.decimalOutput("out");
  r.decimalOutput("out2");
  r.booleanOutput("out3");
  r.load("0 0 1 root 0 1 s n s 0 3 "
         "d out + i f 1 d f.a v 3 i f 1 d f.a v 4 "  // two reads
         "d out2 q i no 0 i f 1 d f.a v 7 v 1 "      // untaken branch: no read
         "b out3 & 2 i no 0 = i f 0 v 0 "            // short circuit: no read
         "t s 1 ag root");
  r.engine.execute(0);
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(r.dv("out"), 14);
  EXPECT_EQ(r.dv("out2"), 1);
  EXPECT_EQ(changed, 2);  // -1 -> 3 -> 4
  r.engine.execute(10);
  EXPECT_EQ(calls, 4);
  EXPECT_EQ(changed, 4);  // 4 -> 3 -> 4
}

// The same without a parameters-changed callback (the engine then writes the parameters
// and calls the function directly), and assignments to every kind of output storage.
TEST(Semantics, InputFunctionsWithoutCallbackAndEveryOutputStore) {
  Rig r;
  int fCalls = 0, gCalls = 0;
  double fa = -1, ga = -1;
  r.engine.registerDecimalInputSymbol("f", [&] { ++fCalls; return fa * 2; });
  r.engine.registerInputSymbolDecimalParameter("f", "f.a", &fa);
  r.engine.registerBooleanInputSymbol("g", [&] { ++gCalls; return ga > 1; });
  r.engine.registerInputSymbolDecimalParameter("g", "g.a", &ga);
  r.engine.registerEnumElement("E", "E.a", 0);
  r.engine.registerEnumElement("E", "E.b", 5);
  r.engine.registerEnumeratedOutputSymbol("oe", "E", &r.ev("oe"));
  r.decimalOutput("od");
  r.decimalOutput("od2");
  r.booleanOutput("ob");
  std::vector<double> sets;
  r.recordedDecimalOutput("os", sets);
  r.load("0 1 d kx 1 root 0 1 s n s 0 6 "
         "d od i f 1 d f.a v 3 "
         "b ob i g 1 d g.a v 2 "
         "e oe v E.b "
         "d os i f 1 d f.a v 4 "
         "d kx + i f 1 d f.a v 1 v 1 "
         "d od2 q i g 1 d g.a v 0 i f 1 d f.a v 9 v 7 "  // g(0) is false: f is not read
         "t s 1 ag root");
  r.engine.execute(0);
  EXPECT_EQ(r.dv("od"), 6);
  EXPECT_TRUE(r.bv("ob"));
  EXPECT_EQ(r.ev("oe"), 5);
  EXPECT_EQ(sets, (std::vector<double>{8}));
  EXPECT_EQ(r.engine.outputSymbolValue(r.engine.findOutputSymbol("kx", SymbolType::Decimal)), 3);
  EXPECT_EQ(r.dv("od2"), 7);
  EXPECT_EQ(fCalls, 3);
  EXPECT_EQ(gCalls, 2);
  EXPECT_EQ(fa, 1);  // the parameters hold the last call's values
  EXPECT_EQ(ga, 0);
  for (auto [name, type] : {std::pair{"od", SymbolType::Decimal}, {"ob", SymbolType::Boolean},
                            {"oe", SymbolType::Enumerated}, {"os", SymbolType::Decimal}, {"kx", SymbolType::Decimal}})
    EXPECT_TRUE(r.engine.outputSymbolWasSet(r.engine.findOutputSymbol(name, type))) << name;
  EXPECT_TRUE(r.rec.errors.empty());
}

// Arguments that are each a constant or a decimal input variable are read by the call itself
// (no instruction each): all of them before any parameter is written, as the pushes would.
TEST(Semantics, InputFunctionArgumentsThatAreConstantsOrVariables) {
  Rig r;
  double fa = 5, fb = 0, y = 7;
  std::vector<std::pair<double, double>> seen;
  r.engine.registerDecimalInputSymbol("f", [&] {
    seen.emplace_back(fa, fb);
    return fa * 10 + fb;
  });
  r.engine.registerInputSymbolDecimalParameter("f", "f.a", &fa);
  r.engine.registerInputSymbolDecimalParameter("f", "f.b", &fb);
  r.engine.registerDecimalInputSymbol("x", &fa);  // the variable of f's parameter f.a
  r.engine.registerDecimalInputSymbol("y", &y);
  for (const char* n : {"o1", "o2", "o3", "o4"}) r.decimalOutput(n);
  r.load("0 0 1 root 0 1 s n s 0 4 "
         "d o1 i f 2 d f.a v 1 d f.b i x 0 "                             // f(1, x): x is read before f.a is written
         "d o2 i f 1 d f.b i y 0 "                                       // f.a omitted: 0
         "d o3 i f 2 d f.b v 2 d f.a i f 2 d f.a i y 0 d f.b v 3 "       // f(f(y, 3), 2)
         "d o4 * i f 2 d f.a i y 0 d f.b v 4 v 2 "                       // f(y, 4) * 2
         "t s 1 ag root");
  r.engine.execute(0);
  EXPECT_EQ(seen, (std::vector<std::pair<double, double>>{{1, 5}, {0, 7}, {7, 3}, {73, 2}, {7, 4}}));
  EXPECT_EQ(r.dv("o1"), 15);
  EXPECT_EQ(r.dv("o2"), 7);
  EXPECT_EQ(r.dv("o3"), 732);
  EXPECT_EQ(r.dv("o4"), 148);
  EXPECT_TRUE(r.rec.errors.empty());
}

// An assignment of one constant or one input variable to an output bound to a variable runs as
// one instruction; to a setter or an internal output, as any other assignment.
TEST(Semantics, AssignmentsOfAConstantOrAnInputVariable) {
  Rig r;
  r.engine.registerEnumElement("E", "E.a", 0);
  r.engine.registerEnumElement("E", "E.b", 5);
  r.decimalInput("x");
  r.engine.registerEnumeratedInputSymbol("m", "E", &r.ev("m"));
  r.decimalOutput("od");
  r.decimalOutput("od2");
  r.booleanOutput("ob");
  r.engine.registerEnumeratedOutputSymbol("oe", "E", &r.ev("oe"));
  r.engine.registerEnumeratedOutputSymbol("oe2", "E", &r.ev("oe2"));
  std::vector<double> sets;
  r.recordedDecimalOutput("os", sets);
  r.load("0 1 d kx 1 root 0 1 s n s 0 8 "
         "d od i x 0 d od2 v -2.5 b ob v true e oe i m 0 e oe2 v E.b d os v 4 d kx v 6 d os i x 0 "
         "t s 1 ag root");
  r.dv("x") = 1.5;
  r.ev("m") = 5;
  r.engine.execute(0);
  EXPECT_EQ(r.dv("od"), 1.5);
  EXPECT_EQ(r.dv("od2"), -2.5);
  EXPECT_TRUE(r.bv("ob"));
  EXPECT_EQ(r.ev("oe"), 5);
  EXPECT_EQ(r.ev("oe2"), 5);
  EXPECT_EQ(sets, (std::vector<double>{4, 1.5}));
  const int kx = r.engine.findOutputSymbol("kx", SymbolType::Decimal);
  EXPECT_EQ(r.engine.outputSymbolValue(kx), 6);
  for (auto [name, type] : {std::pair{"od", SymbolType::Decimal}, {"od2", SymbolType::Decimal}, {"ob", SymbolType::Boolean},
                            {"oe", SymbolType::Enumerated}, {"oe2", SymbolType::Enumerated}, {"kx", SymbolType::Decimal}})
    EXPECT_TRUE(r.engine.outputSymbolWasSet(r.engine.findOutputSymbol(name, type))) << name;
  EXPECT_EQ(r.engine.outputSymbolValue(r.engine.findOutputSymbol("od", SymbolType::Decimal)), 1.5);  // the engine's copy too
  EXPECT_EQ(r.engine.outputSymbolValue(r.engine.findOutputSymbol("ob", SymbolType::Boolean)), 1);
  EXPECT_TRUE(r.rec.messages.empty());
  r.ev("m") = 9;  // no element of E: copied as it is, and reported
  r.engine.execute(10);
  EXPECT_EQ(r.ev("oe"), 9);
  ASSERT_EQ(r.rec.messages.size(), 1u);
  EXPECT_NE(r.rec.messages[0].message.find("'m' has the value 9"), std::string::npos);
}

// `b ? x : y` of a boolean input variable and two constants or decimal input variables selects
// without a jump, and a decimal input variable as the right operand of + - * is read by the
// operation; neither changes what is computed.
TEST(Semantics, SelectionsAndOperationsOnInputVariables) {
  Rig r;
  r.booleanInput("c");
  r.decimalInput("x");
  r.decimalInput("y");
  for (const char* n : {"s1", "s2", "s3", "add", "sub", "mul", "rsub", "nested"}) r.decimalOutput(n);
  r.load("0 0 1 root 0 1 s n s 0 8 "
         "d s1 q i c 0 i x 0 v 3 "             // c ? x : 3
         "d s2 q i c 0 v 2 i y 0 "             // c ? 2 : y
         "d s3 + q i c 0 i x 0 i y 0 v 1 "     // (c ? x : y) + 1: the 1 is no operand of the selection
         "d add + i x 0 i y 0 "
         "d sub - i x 0 i y 0 "
         "d mul * i x 0 i y 0 "
         "d rsub - v 1 i x 0 "                 // 1 - x
         "d nested - i x 0 q i c 0 i y 0 v 4 "  // x - (c ? y : 4)
         "t s 1 ag root");
  r.dv("x") = 10;
  r.dv("y") = 4;
  for (bool c : {true, false}) {
    r.bv("c") = c;
    r.engine.execute(c ? 0 : 10);
    EXPECT_EQ(r.dv("s1"), c ? 10 : 3);
    EXPECT_EQ(r.dv("s2"), c ? 2 : 4);
    EXPECT_EQ(r.dv("s3"), c ? 11 : 5);
    EXPECT_EQ(r.dv("add"), 14);
    EXPECT_EQ(r.dv("sub"), 6);
    EXPECT_EQ(r.dv("mul"), 40);
    EXPECT_EQ(r.dv("rsub"), -9);
    EXPECT_EQ(r.dv("nested"), 6);  // y is 4 too
  }
  r.dv("y") = 7;
  r.engine.execute(20);  // c is false
  EXPECT_EQ(r.dv("s2"), 7);
  EXPECT_EQ(r.dv("nested"), 6);
  r.bv("c") = true;
  r.engine.execute(30);
  EXPECT_EQ(r.dv("nested"), 3);
  EXPECT_TRUE(r.rec.errors.empty());
}

TEST(Semantics, OrShortCircuitsOnTrueAndEmptyOperandLists) {
  Rig r;
  int calls = 0;
  r.engine.registerBooleanInputSymbol("t", [&] { ++calls; return true; });
  r.booleanOutput("a");
  r.booleanOutput("b");
  r.booleanOutput("c");
  r.load("0 0 1 root 0 1 s n s 0 3 b a | 3 i t 0 i t 0 i t 0 b b & 0 b c | 0 t s 1 ag root");
  r.bv("c") = true;
  r.engine.execute(0);
  EXPECT_EQ(calls, 1);
  EXPECT_TRUE(r.bv("a"));
  EXPECT_TRUE(r.bv("b"));   // & 0 = true
  EXPECT_FALSE(r.bv("c"));  // | 0 = false
}

// Trap 9: division by zero yields a / 1e-7; modulo truncates; modulo by zero is 0 plus a message.
TEST(Semantics, DivisionAndModulo) {
  Rig r;
  r.decimalInput("zero");
  for (const char* n : {"div", "mod", "modneg", "modzero", "modbig"}) r.decimalOutput(n);
  r.load("0 0 1 root 0 1 s n s 0 5 "
         "d div d v 3 i zero 0 "
         "d mod % v 7.9 v 2.5 "
         "d modneg % v -7 v 3 "
         "d modzero % v 5 v 0.5 "
         "d modbig % v 1e300 v 3 "
         "t s 1 ag root");
  r.engine.execute(0);
  EXPECT_EQ(r.dv("div"), 3 / 1e-7);
  EXPECT_EQ(r.dv("mod"), 1);      // 7 % 2
  EXPECT_EQ(r.dv("modneg"), -1);  // sign follows the dividend
  EXPECT_EQ(r.dv("modzero"), 0);
  EXPECT_EQ(r.dv("modbig"), 0);
  EXPECT_EQ(r.rec.messages.size(), 2u);
  r.engine.execute(10);
  EXPECT_EQ(r.rec.messages.size(), 2u);  // once per expression site
  EXPECT_FALSE(r.engine.errorsOccurred());  // a message, execution continues
}

// Trap 10: boolean `q` is accepted (the reference cannot load it); a bare
// element cannot be the left operand of an enumerated comparison.
TEST(Semantics, BooleanConditionalIsAccepted) {
  Rig r;
  r.booleanInput("c");
  r.booleanOutput("out");
  r.load("0 0 1 root 0 1 s n s 0 1 b out q i c 0 v false v true t s 1 ag root");
  r.engine.execute(0);
  EXPECT_TRUE(r.bv("out"));
  r.bv("c") = true;
  r.engine.execute(1);
  EXPECT_FALSE(r.bv("out"));
}

TEST(Semantics, EnumeratedComparisonAndConditional) {
  Rig r;
  r.engine.registerEnumElement("E", "E.a", 3);
  r.engine.registerEnumElement("E", "E.b", 4);
  int in = 4, out = 0;
  r.engine.registerEnumeratedInputSymbol("in", "E", &in);
  r.engine.registerEnumeratedOutputSymbol("out", "E", &out);
  r.booleanOutput("eq");
  r.load("0 0 1 root 0 1 s n s 0 2 "
         "b eq c i in 0 v E.b "
         "e out q c i in 0 v E.a v E.b v E.a "
         "t s 1 ag root");
  r.engine.execute(0);
  EXPECT_TRUE(r.bv("eq"));
  EXPECT_EQ(out, 3);
  Rig bad;
  bad.engine.registerEnumElement("E", "E.a", 3);
  bad.engine.registerEnumeratedInputSymbol("in", "E", &in);
  bad.booleanOutput("eq");
  LoadResult lr = bad.engine.load("0 0 1 root 0 1 s n s 0 1 b eq c v E.a i in 0 t s 1 ag root");
  ASSERT_FALSE(lr.ok);
  EXPECT_EQ(lr.diagnostics.back().code, "enumeration-unknown");
}

// Trap 12: the same option twice in one tick is an error; the repeated call is skipped.
TEST(Semantics, OptionExecutedTwiceIsReportedAndSkipped) {
  Rig r;
  r.decimalOutput("count");
  r.load("0 0 2 child 1 d child.p root 0 "
         "1 s n s 0 1 d count + o count v 1 t s "
         "1 s n s 0 2 o child 1 d child.p v 1 o child 1 d child.p v 2 t s "
         "1 ag root");
  r.engine.execute(0);
  EXPECT_TRUE(r.rec.hasError("option-executed-twice"));
  EXPECT_TRUE(r.engine.errorsOccurred());
  EXPECT_EQ(r.dv("count"), 1);
  EXPECT_EQ(r.engine.optionParameterValue(r.engine.findOption("child"), 0), 1);
  r.engine.execute(10);  // execution continues, reported every tick
  EXPECT_EQ(r.dv("count"), 2);
  EXPECT_EQ(r.engine.runtimeErrorCount(), 2u);
}

TEST(Semantics, BasicBehaviorTwiceRunsTwiceWithItsParameters) {
  Rig r;
  double p = 0;
  std::vector<double> seen;
  int changes = 0;
  r.engine.registerBasicBehavior("bb", [&] { seen.push_back(p); }, [&] { ++changes; });
  r.engine.registerBasicBehaviorDecimalParameter("bb", "bb.p", &p);
  r.load("0 0 1 root 0 1 s n s 0 3 a bb 1 d bb.p v 1 a bb 1 d bb.p v 2 a bb 1 d bb.p v 2 t s 1 ag root");
  r.engine.execute(0);
  EXPECT_EQ(seen, (std::vector<double>{1, 2, 2}));
  EXPECT_EQ(changes, 2);
  EXPECT_FALSE(r.engine.errorsOccurred());
}

// A parameter is written only when its new value differs (!=) from the one stored, as the
// reference engine's ParameterAssignment::set() does: a zero keeps its sign when the other zero
// is passed, for option, basic-behavior and input-function parameters alike.
TEST(Semantics, ParameterKeepsItsZeroWhenTheOtherZeroIsPassed) {
  Rig r;
  double bbp = 0, fa = 0;
  r.engine.registerBasicBehavior("bb", [] {});
  r.engine.registerBasicBehaviorDecimalParameter("bb", "bb.p", &bbp);
  r.engine.registerDecimalInputSymbol("f", [&] { return fa; });
  r.engine.registerInputSymbolDecimalParameter("f", "f.a", &fa);
  r.decimalInput("z");
  r.decimalOutput("seen");  // child.x as the child stored it
  r.decimalOutput("fv");
  r.load("0 0 2 child 1 d child.x root 0 "
         "1 s n s 0 1 d seen p child.x t s "
         "1 s n s 0 3 o child 1 d child.x * v -1 i z 0 a bb 1 d bb.p * v -1 i z 0 "
         "d fv i f 1 d f.a * v -1 i z 0 t s "
         "1 ag root");
  auto signs = [&] {
    return std::vector<bool>{std::signbit(r.dv("seen")), std::signbit(bbp), std::signbit(fa), std::signbit(r.dv("fv"))};
  };
  r.dv("z") = 0;  // -1 * 0 = -0 against the stored +0: nothing is written
  r.engine.execute(0);
  EXPECT_EQ(signs(), (std::vector<bool>{false, false, false, false}));
  EXPECT_EQ(r.engine.activationGraph().values[0], 0);
  EXPECT_FALSE(std::signbit(r.engine.activationGraph().values[0]));
  r.dv("z") = 1;
  r.engine.execute(10);
  EXPECT_EQ(r.dv("seen"), -1);
  EXPECT_EQ(bbp, -1);
  EXPECT_EQ(fa, -1);
  r.dv("z") = 0;  // -0 against -1: written
  r.engine.execute(20);
  EXPECT_EQ(signs(), (std::vector<bool>{true, true, true, true}));
  r.dv("z") = -0.0;  // +0 against the stored -0: kept
  r.engine.execute(30);
  EXPECT_EQ(signs(), (std::vector<bool>{true, true, true, true}));
  for (double v : r.engine.activationGraph().values) EXPECT_TRUE(std::signbit(v));  // what was stored, not passed
}

// Where a parameter expression calls the host, the list runs as in the reference engine's
// ParameterAssignment::set(): decimals first, then booleans, then enumerations, each value written
// as soon as it is evaluated. So a nested call of the same input function overwrites the
// parameters its outer call has written already.
TEST(Semantics, NestedInputFunctionOverwritesTheParametersWrittenBeforeIt) {
  Rig r;
  double fa = 0, fb = 0;
  std::vector<std::pair<double, double>> seen;
  r.engine.registerDecimalInputSymbol("f", [&] {
    seen.emplace_back(fa, fb);
    return fa * 10 + fb;
  });
  r.engine.registerInputSymbolDecimalParameter("f", "f.a", &fa);
  r.engine.registerInputSymbolDecimalParameter("f", "f.b", &fb);
  r.decimalOutput("out");
  r.load("0 0 1 root 0 1 s n s 0 1 d out i f 2 d f.a v 1 d f.b i f 2 d f.a v 2 d f.b v 3 t s 1 ag root");
  r.engine.execute(0);
  // outer f.a = 1; inner f(2, 3) = 23 (and leaves f.a = 2); outer f.b = 23; outer f(2, 23).
  EXPECT_EQ(seen, (std::vector<std::pair<double, double>>{{2, 3}, {2, 23}}));
  EXPECT_EQ(r.dv("out"), 43);
}

TEST(Semantics, ParametersThatCallTheHostAreEvaluatedDecimalsFirst) {
  Rig r;
  std::vector<std::string> calls;
  r.engine.registerDecimalInputSymbol("f", [&] { calls.push_back("f"); return 7.0; });
  r.engine.registerBooleanInputSymbol("g", [&] { calls.push_back("g"); return true; });
  r.engine.registerEnumElement("E", "E.a", 0);
  r.engine.registerEnumElement("E", "E.b", 1);
  r.engine.registerEnumeratedInputSymbol("h", "E", [&] { calls.push_back("h"); return 1; });
  // Declared (registered) enumerated, boolean, decimal; one omitted.
  int mode = 0;
  bool on = false;
  double x = 0, y = 5;
  int changes = 0;
  r.engine.registerBasicBehavior("bb", [&] { calls.push_back("bb"); }, [&] { ++changes; });
  r.engine.registerBasicBehaviorEnumeratedParameter("bb", "bb.mode", "E", &mode);
  r.engine.registerBasicBehaviorBooleanParameter("bb", "bb.on", &on);
  r.engine.registerBasicBehaviorDecimalParameter("bb", "bb.x", &x);
  r.engine.registerBasicBehaviorDecimalParameter("bb", "bb.y", &y);
  r.decimalOutput("cx");
  r.booleanOutput("con");
  r.load("0 0 2 child 2 b child.on d child.x root 0 "
         "1 s n s 0 2 d cx p child.x b con p child.on t s "
         "1 s n s 0 2 a bb 3 e E bb.mode i h 0 b bb.on i g 0 d bb.x i f 0 "
         "o child 2 b child.on i g 0 d child.x i f 0 t s "
         "1 ag root");
  r.engine.execute(0);
  EXPECT_EQ(calls, (std::vector<std::string>{"f", "g", "h", "bb", "f", "g"}));
  EXPECT_EQ(x, 7);
  EXPECT_EQ(y, 0);  // the omitted parameter is written its default
  EXPECT_TRUE(on);
  EXPECT_EQ(mode, 1);
  EXPECT_EQ(changes, 1);
  EXPECT_EQ(r.dv("cx"), 7);
  EXPECT_TRUE(r.bv("con"));
  r.engine.execute(10);
  EXPECT_EQ(changes, 1);  // the same values again: nothing changed
}

// Trap 13: internal symbols and enumerations are created by the loader and
// must not be registered by the host.
TEST(Semantics, InternalSymbolsAreEngineOwned) {
  Rig r;
  r.load("1 I 2 I.x I.y 2 e I mode d val 1 root 0 1 s n s 0 2 e mode v I.y d val + o val v 1 t s 1 ag root");
  int mode = r.engine.findOutputSymbol("mode", SymbolType::Enumerated);
  int val = r.engine.findOutputSymbol("val", SymbolType::Decimal);
  ASSERT_GE(mode, 0);
  EXPECT_TRUE(r.engine.outputSymbolInfo(mode).internal);
  EXPECT_EQ(r.engine.outputSymbolValue(mode), 0);  // first element I.x = 0
  r.engine.execute(0);
  r.engine.execute(1);
  EXPECT_EQ(r.engine.outputSymbolValue(mode), 1);
  EXPECT_EQ(r.engine.outputSymbolValue(val), 2);  // persists across ticks
  EXPECT_EQ(r.engine.enumerationElementName(r.engine.outputSymbolInfo(mode).enumeration, 1), "I.y");

  Rig clash;
  clash.decimalOutput("val");
  LoadResult lr = clash.engine.load("0 1 d val 1 root 0 1 s n s 0 0 t s 1 ag root");
  ASSERT_FALSE(lr.ok);
  EXPECT_EQ(lr.diagnostics.back().code, "duplicate-symbol");
  Rig clashEnum;
  clashEnum.engine.registerEnumElement("I", "I.x", 0);
  EXPECT_FALSE(clashEnum.engine.load("1 I 1 I.x 0 1 root 0 1 s n s 0 0 t s 1 ag root").ok);
}

// Trap 14: errorsOccurred is sticky until reset()/clearErrors().
TEST(Semantics, ErrorFlagIsStickyAndResetRestartsOptions) {
  Rig r;
  r.decimalOutput("st");
  // Root action 2 calls `root` a second time in the tick: a behavior error.
  r.load("0 0 1 root 0 2 a n b n a 0 0 t b 0 1 d st t t b 1 ag root");
  ASSERT_TRUE(r.engine.addRootOption("root"));
  r.engine.execute(0);
  EXPECT_TRUE(r.engine.errorsOccurred());
  r.engine.resetRootActions();
  r.engine.reset();
  r.engine.execute(100);
  r.engine.execute(300);
  EXPECT_EQ(r.dv("st"), 200);
  EXPECT_FALSE(r.engine.errorsOccurred());  // reset() cleared it
  ASSERT_TRUE(r.engine.addRootOption("root"));
  r.engine.execute(350);
  r.engine.resetRootActions();
  EXPECT_TRUE(r.engine.errorsOccurred());
  r.engine.execute(360);
  EXPECT_TRUE(r.engine.errorsOccurred());  // sticky
  r.engine.reset();
  EXPECT_FALSE(r.engine.errorsOccurred());
  r.engine.execute(400);  // restarted: option time from 0 again
  EXPECT_EQ(r.dv("st"), 0);
  EXPECT_EQ(r.tree(), "root:b");
}

// Trap 16: time is whatever the host passes (ms), sampled once per tick;
// timers wrap like unsigned arithmetic.
TEST(Semantics, TimersUseUnsignedWraparound) {
  Rig r;
  r.decimalOutput("ot");
  r.load("0 0 1 root 0 1 s n s 0 1 d ot t t s 1 ag root");
  r.engine.execute(0xFFFFFF00u);
  r.engine.execute(0x00000100u);
  EXPECT_EQ(r.dv("ot"), 512);
}

TEST(Semantics, ParametersOfTheOwningOptionAndCallerContext) {
  Rig r;
  r.decimalOutput("seen");
  // root passes its own parameter (+1) to child; child copies its parameter to `seen`
  r.load("0 0 2 child 1 d child.p root 1 d root.q "
         "1 s n s 0 1 d seen p child.p t s "
         "1 s n s 0 1 o child 1 d child.p + p root.q v 1 t s "
         "1 ag root");
  ASSERT_TRUE(r.engine.setRootDecimalParameter(0, "root.q", 41));
  r.engine.execute(0);
  EXPECT_EQ(r.dv("seen"), 42);
  const ActivationNode* child = r.node("child");
  ASSERT_NE(child, nullptr);
  EXPECT_EQ(r.engine.activationGraph().values[child->firstValue], 42);
}

TEST(Semantics, RootOptionWithManyParametersFitsTheStack) {
  Rig r;
  std::string ic = "0 0 1 root 40";
  for (int i = 0; i < 40; ++i) ic += " d root.p" + std::to_string(i);
  ic += " 1 s n s 0 0 t s 1 ag root";
  r.load(ic);
  ASSERT_TRUE(r.engine.setRootDecimalParameter(0, "root.p39", 7));
  r.engine.execute(0);
  EXPECT_EQ(r.engine.optionParameterValue(0, 39), 7);
  EXPECT_EQ(r.engine.activationGraph().values.size(), 40u);
}

TEST(Semantics, CommonDecisionUsesTheCurrentStatesTimer) {
  Rig r;
  r.booleanInput("stop");
  // Compiled common decision "if (state_time > 100) goto b" copied into both states.
  r.load("0 0 1 root 0 2 a n b n a "
         "0 0 i > s v 100 t b t a "
         "0 0 i > s v 100 t b t b "
         "1 ag root");
  r.engine.execute(0);
  r.engine.execute(150);
  EXPECT_EQ(r.tree(), "root:b");
}

}  // namespace
}  // namespace xabsl::test
