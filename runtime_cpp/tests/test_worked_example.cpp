// The conformance scenario of engine.md §14 on the worked example of IC §13.
#include "test_support.h"

namespace xabsl::test {
namespace {

struct WorkedExample : ::testing::Test {
  Recorder rec;
  Engine engine{&rec};
  bool ballSeen = true;
  double distance = 3000;
  double px = 0, py = 0;
  int getterCalls = 0;
  double speed = -1;
  int mode = -1;
  std::vector<TimeMs> standTimes;

  void SetUp() override {
    engine.registerEnumElement("example.mode", "example.mode.idle", 10);
    engine.registerEnumElement("example.mode", "example.mode.approach", 20);
    engine.registerEnumElement("example.mode", "example.mode.done", 30);
    engine.registerEnumeratedOutputSymbol("example.mode", "example.mode", &mode);
    engine.registerDecimalOutputSymbol("example.speed", &speed);
    engine.registerBooleanInputSymbol("example.ball_seen", &ballSeen);
    engine.registerDecimalInputSymbol("example.distance_to", [this] {
      ++getterCalls;
      return distance;
    });
    engine.registerInputSymbolDecimalParameter("example.distance_to", "example.distance_to.x", &px);
    engine.registerInputSymbolDecimalParameter("example.distance_to", "example.distance_to.y", &py);
    engine.registerBasicBehavior("example_stand", [] {});
    LoadResult r = engine.load(readFile(XABSL_TEST_DATA "/worked_example.ic"));
    ASSERT_TRUE(r.ok) << r.toString();
  }

  void tick(TimeMs t, bool ball, double d) {
    ballSeen = ball;
    distance = d;
    speed = -1;
    mode = -1;
    getterCalls = 0;
    engine.execute(t);
  }
  std::string tree() {
    std::string s;
    for (const auto& n : engine.activationGraph().nodes) {
      if (!s.empty()) s += " ";
      if (n.kind == ActivationNode::Kind::BasicBehavior) {
        s += "@" + engine.basicBehaviorInfo(n.index).name + "(" + std::to_string(n.behaviorTime) + ")";
      } else {
        const OptionInfo& o = engine.optionInfo(n.index);
        s += o.name + ":" + o.states[n.activeState].name + "(" + std::to_string(n.stateTime) + "," +
             std::to_string(n.behaviorTime) + ")";
      }
    }
    return s;
  }
  bool wasClose() {
    int s = engine.findOutputSymbol("example.was_close", SymbolType::Boolean);
    return engine.outputSymbolValue(s) != 0;
  }
};

TEST_F(WorkedExample, ConformanceTable) {
  tick(0, true, 3000);
  EXPECT_EQ(tree(), "ex_root:idle(0,0) @example_stand(0)");
  EXPECT_EQ(speed, 0);
  EXPECT_EQ(mode, 10);

  tick(500, true, 3000);
  EXPECT_EQ(tree(), "ex_root:idle(500,500) @example_stand(500)");

  tick(1200, true, 3000);
  EXPECT_EQ(tree(), "ex_root:approaching(0,1200) ex_approach:walk(0,0)");
  EXPECT_EQ(getterCalls, 2);
  EXPECT_EQ(speed, 200);
  EXPECT_EQ(mode, 20);
  const auto& g = engine.activationGraph();
  ASSERT_EQ(g.nodes[1].valueCount, 1u);
  EXPECT_EQ(g.values[g.nodes[1].firstValue], 200);

  tick(1300, true, 800);
  EXPECT_EQ(tree(), "ex_root:approaching(100,1300) ex_approach:walk(100,100)");
  EXPECT_EQ(speed, 100);
  EXPECT_EQ(mode, 20);

  tick(1400, true, 400);  // the child transitions; the parent's action_done is still false
  EXPECT_EQ(tree(), "ex_root:approaching(200,1400) ex_approach:arrived(0,200)");
  EXPECT_EQ(getterCalls, 1);
  EXPECT_EQ(speed, 0);
  EXPECT_EQ(mode, -1);

  tick(1500, true, 400);  // action_done now true
  EXPECT_EQ(tree(), "ex_root:finished(0,1500) @example_stand(0)");
  EXPECT_EQ(speed, -1);
  EXPECT_FALSE(engine.outputSymbolWasSet(engine.findOutputSymbol("example.speed", SymbolType::Decimal)));
  EXPECT_EQ(mode, 30);
  EXPECT_TRUE(wasClose());

  tick(1600, false, 400);  // common decision
  EXPECT_EQ(tree(), "ex_root:idle(0,1600) @example_stand(100)");
  EXPECT_EQ(speed, 0);
  EXPECT_EQ(mode, 10);

  tick(1700, true, 400);
  EXPECT_EQ(tree(), "ex_root:idle(100,1700) @example_stand(200)");
  EXPECT_TRUE(wasClose());  // internal symbols persist
  EXPECT_FALSE(engine.errorsOccurred());
}

TEST_F(WorkedExample, DecisionLeafAndTransitionAreReported) {
  tick(0, true, 3000);
  const ActivationNode& root = engine.activationGraph().nodes[0];
  EXPECT_FALSE(root.transitioned);
  EXPECT_EQ(root.decisionLeaf, 2);  // leaves of idle: t idle (common), t approaching, t idle
  tick(1200, true, 3000);
  const ActivationNode& r2 = engine.activationGraph().nodes[0];
  EXPECT_TRUE(r2.transitioned);
  EXPECT_EQ(r2.decisionLeaf, 1);
  EXPECT_EQ(engine.optionInfo(r2.index).states[r2.previousState].name, "idle");
}

}  // namespace
}  // namespace xabsl::test
