// execute() stays free of heap allocation after restoreState(), also in a
// fresh engine (restore may allocate; the ticks after it may not). Separate
// binary: it replaces the global operator new to count allocations.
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

}  // namespace
}  // namespace xabsl::test
