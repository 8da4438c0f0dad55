// The trace driver (in process) against the 8 reference traces of tiny_soccer,
// and the summary line.
#include <sstream>

#include "test_support.h"
#include "xabsl/trace.h"

namespace xabsl::test {
namespace {

std::string withoutHeader(const std::string& s) {
  std::istringstream in(s);
  std::string line, out;
  while (std::getline(in, line))
    if (line.empty() || line[0] != '#') out += line + "\n";
  return out;
}

struct TraceCase {
  const char* agent;
  int seed;
  int hold;
};

class FixtureTrace : public ::testing::TestWithParam<TraceCase> {};

TEST_P(FixtureTrace, MatchesReference) {
  const TraceCase& c = GetParam();
  std::ostringstream out, err;
  std::string dir = XABSL_TINY_SOCCER "/";
  int rc = trace::runDriver({"--ic", dir + "tiny_soccer.ic", "--agent", c.agent, "--ticks", "500", "--seed",
                             std::to_string(c.seed), "--hold", std::to_string(c.hold)},
                            out, err);
  ASSERT_EQ(rc, 0) << err.str();
  std::string expected = readFile(dir + c.agent + ".seed" + std::to_string(c.seed) + ".hold" +
                                  std::to_string(c.hold) + ".txt");
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(withoutHeader(out.str()), expected);
}

INSTANTIATE_TEST_SUITE_P(TinySoccer, FixtureTrace,
                         ::testing::Values(TraceCase{"soccer", 1, 1}, TraceCase{"soccer", 1, 30},
                                           TraceCase{"soccer", 2, 1}, TraceCase{"soccer", 2, 30},
                                           TraceCase{"striker_test", 1, 1}, TraceCase{"striker_test", 1, 30},
                                           TraceCase{"striker_test", 2, 1}, TraceCase{"striker_test", 2, 30}),
                         [](const auto& info) {
                           return std::string(info.param.agent) + "_seed" + std::to_string(info.param.seed) +
                                  "_hold" + std::to_string(info.param.hold);
                         });

TEST(Summary, IsOneLineWithStableChecksum) {
  std::string dir = XABSL_TINY_SOCCER "/";
  std::string sums[2];
  for (auto& s : sums) {
    std::ostringstream out, err;
    ASSERT_EQ(trace::runDriver({"--ic", dir + "tiny_soccer.ic", "--ticks", "200", "--summary"}, out, err), 0);
    s = out.str();
    ASSERT_EQ(s.rfind("summary ticks=200 seed=1 load_ms=", 0), 0u) << s;
    ASSERT_EQ(std::count(s.begin(), s.end(), '\n'), 1);
  }
  auto checksum = [](const std::string& s) { return s.substr(s.find("checksum=")); };
  EXPECT_EQ(checksum(sums[0]), checksum(sums[1]));
}

TEST(Format, ShortestRoundTrip) {
  EXPECT_EQ(trace::formatNumber(4000), "4000");
  EXPECT_EQ(trace::formatNumber(0.5), "0.5");
  EXPECT_EQ(trace::formatNumber(-1e-7), "-1e-07");
  EXPECT_EQ(trace::formatNumber(1e21), "1e+21");
  EXPECT_EQ(trace::formatNumber(-55.44), "-55.44");
}

TEST(InputModel, SplitmixAndFnv) {
  EXPECT_EQ(trace::fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(trace::fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(trace::mix(0), 0u);
}

}  // namespace
}  // namespace xabsl::test
