// execute() performs no heap allocation once loaded: the global operator new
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
  ASSERT_TRUE(table.parse(readFile(XABSL_TEST_DATA "/tiny_soccer/tiny_soccer.syms"), err));
  std::string ic = readFile(XABSL_TEST_DATA "/tiny_soccer/tiny_soccer.ic");
  for (const char* agent : {"soccer", "striker_test"}) {
    Engine engine;
    trace::RandomHost host(table, 1, 1);
    ASSERT_TRUE(host.registerWith(engine));
    ASSERT_TRUE(engine.load(ic).ok);
    ASSERT_TRUE(engine.selectAgent(agent));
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

TEST(NoAllocation, CounterWorks) {
  long before = allocations.load();
  void* p = ::operator new(16);  // a direct call cannot be elided
  ::operator delete(p);
  EXPECT_EQ(allocations.load() - before, 1);
}

}  // namespace
}  // namespace xabsl::test
