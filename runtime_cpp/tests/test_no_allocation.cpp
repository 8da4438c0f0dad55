// execute() performs no heap allocation once loaded, also after restoreState()
// (restore may allocate; the ticks after it may not): the global operator new
// is replaced by a counting one (style: the hot path is allocation-free).
#include <atomic>
#include <cstdlib>
#include <new>

#include "test_support.h"
#include "xabsl/trace.h"

namespace {
std::atomic<long> allocations{0};
}

void* operator new(std::size_t n) {
  ++allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace xabsl::test {
namespace {

TEST(NoAllocation, TinySoccerTicks) {
  trace::SymbolTable table;
  std::string err;
  ASSERT_TRUE(table.parse(readFile(XABSL_TINY_SOCCER "/tiny_soccer.syms"), err));
  std::string ic = readFile(XABSL_TINY_SOCCER "/tiny_soccer.ic");
  for (const char* agent : {"soccer", "striker_test", "profiled"}) {
    Engine engine;
    trace::RandomHost host(table, 1, 1);
    ASSERT_TRUE(host.registerWith(engine));
    ASSERT_TRUE(engine.load(ic).ok);
    bool profiled = agent == std::string("profiled");
    engine.setProfiling(profiled);
    ASSERT_TRUE(engine.selectAgent(profiled ? "striker_test" : agent));
    TeamMessage msg;
    // Warm-up tick so the team message vectors have their capacity.
    engine.execute(0);
    engine.generateOutgoingMessage(msg);
    long inExecute = 0;
    for (int t = 1; t < 2000; ++t) {
      host.beginTick(t);
      engine.prepareIncomingMessages();
      engine.processIncomingMessage(msg);
      long before = allocations.load();
      engine.execute(static_cast<TimeMs>(33 * t));
      inExecute += allocations.load() - before;
      engine.generateOutgoingMessage(msg);
    }
    EXPECT_EQ(inExecute, 0) << agent;
    EXPECT_FALSE(engine.errorsOccurred());
  }
}

TEST(NoAllocation, WorkedExampleWithFunctionsAndInternalSymbols) {
  Engine engine;
  bool ballSeen = true;
  double distance = 3000, px = 0, py = 0, speed = 0;
  int mode = 0, stands = 0;
  engine.registerEnumElement("example.mode", "example.mode.idle", 10);
  engine.registerEnumElement("example.mode", "example.mode.approach", 20);
  engine.registerEnumElement("example.mode", "example.mode.done", 30);
  engine.registerEnumeratedOutputSymbol("example.mode", "example.mode", &mode);
  engine.registerDecimalOutputSymbol("example.speed", std::function<void(double)>([&](double v) { speed = v; }),
                                     std::function<double()>([&] { return speed; }));
  engine.registerBooleanInputSymbol("example.ball_seen", &ballSeen);
  engine.registerDecimalInputSymbol("example.distance_to", [&] { return distance; });
  engine.registerInputSymbolDecimalParameter("example.distance_to", "example.distance_to.x", &px);
  engine.registerInputSymbolDecimalParameter("example.distance_to", "example.distance_to.y", &py);
  engine.registerBasicBehavior("example_stand", [&] { ++stands; });
  ASSERT_TRUE(engine.load(readFile(XABSL_TEST_DATA "/worked_example.ic")).ok);
  engine.execute(0);
  long before = allocations.load();
  for (int t = 1; t < 3000; ++t) {
    ballSeen = (t / 40) % 5 != 0;
    distance = 3000 - (t % 70) * 40;
    engine.execute(static_cast<TimeMs>(t * 100));
  }
  EXPECT_EQ(allocations.load() - before, 0);
  EXPECT_GT(stands, 0);
  EXPECT_FALSE(engine.errorsOccurred());
}

TEST(NoAllocation, CooperativeStatesWithTeamMessages) {
  const char* ic =
      "0 0 1 root 0 3 wait n cap c 1 sync s 2 wait "
      "0 0 i g s v 100 t cap t wait 0 0 i x t wait i g s v 300 t sync t cap 0 0 t sync 1 ag root";
  Engine a, b;
  ASSERT_TRUE(a.load(ic).ok);
  ASSERT_TRUE(b.load(ic).ok);
  a.setAgentPriority(1);
  b.setAgentPriority(2);
  a.setSynchronizationTicks(2);
  b.setSynchronizationTicks(2);
  TeamMessage ma, mb;
  a.generateOutgoingMessage(ma);  // gives the messages their capacity
  b.generateOutgoingMessage(mb);
  long inExecute = 0;
  for (int t = 0; t < 2000; ++t) {
    a.prepareIncomingMessages();
    b.prepareIncomingMessages();
    a.processIncomingMessage(mb);
    b.processIncomingMessage(ma);
    long before = allocations.load();
    a.execute(static_cast<TimeMs>(t * 100));
    b.execute(static_cast<TimeMs>(t * 100));
    inExecute += allocations.load() - before;
    a.generateOutgoingMessage(ma);
    b.generateOutgoingMessage(mb);
  }
  EXPECT_EQ(inExecute, 0);
}

// A fresh engine restored from a blob, and the same engine rewound.
TEST(NoAllocation, TicksAfterRestore) {
  trace::SymbolTable table;
  std::string err;
  ASSERT_TRUE(table.parse(readFile(XABSL_TINY_SOCCER "/tiny_soccer.syms"), err));
  std::string ic = readFile(XABSL_TINY_SOCCER "/tiny_soccer.ic");
  for (const char* agent : {"soccer", "striker_test"}) {
    Engine a, b;
    trace::RandomHost hostA(table, 1, 1), hostB(table, 1, 1);
    ASSERT_TRUE(hostA.registerWith(a));
    ASSERT_TRUE(hostB.registerWith(b));
    ASSERT_TRUE(a.load(ic).ok);
    ASSERT_TRUE(b.load(ic).ok);
    ASSERT_TRUE(a.selectAgent(agent));
    for (int t = 0; t < 300; ++t) {
      hostA.beginTick(t);
      a.execute(static_cast<TimeMs>(33 * t));
    }
    std::string blob = a.saveState();
    ASSERT_TRUE(b.restoreState(blob));  // a fresh engine, still on the default agent
    ASSERT_TRUE(a.restoreState(blob));  // the same engine, rewound
    long inExecute = 0;
    for (int t = 300; t < 2000; ++t) {
      hostA.beginTick(t);
      hostB.beginTick(t);
      long before = allocations.load();
      a.execute(static_cast<TimeMs>(33 * t));
      b.execute(static_cast<TimeMs>(33 * t));
      inExecute += allocations.load() - before;
    }
    EXPECT_EQ(inExecute, 0) << agent;
    EXPECT_FALSE(a.errorsOccurred());
    EXPECT_FALSE(b.errorsOccurred());
  }
}

TEST(NoAllocation, CounterWorks) {
  long before = allocations.load();
  void* p = ::operator new(16);  // a direct call cannot be elided
  ::operator delete(p);
  EXPECT_EQ(allocations.load() - before, 1);
}

}  // namespace
}  // namespace xabsl::test
