// Reference-style host code against xabsl/compat.h: the worked example.
#include <cstring>
#include <sstream>

#include "test_support.h"
#include "xabsl/compat.h"

namespace xabsl::test {
namespace {

unsigned g_now = 0;
unsigned now() { return g_now; }
double g_distance = 3000;
double distanceTo() { return g_distance; }
bool g_ballSeen = true;
double g_speed = 0;
int g_mode = 0;
double g_px = 0, g_py = 0;

struct Errors : compat::ErrorHandler {
  std::vector<std::string> errors;
  void printError(const char* t) override { errors.emplace_back(t); }
  void printMessage(const char*) override {}
};

// A token source like NaoTH's file source: skips leading comment lines,
// returns false at the end.
struct StringSource : compat::InputSource {
  std::istringstream in;
  explicit StringSource(const std::string& s) : in(skipComments(s)) {}
  static std::string skipComments(const std::string& s) {
    std::size_t pos = 0;
    while (pos < s.size() && (s[pos] == '/' || s[pos] == '#' || s[pos] == '\r' || s[pos] == '\n')) {
      std::size_t eol = s.find('\n', pos);
      pos = eol == std::string::npos ? s.size() : eol + 1;
    }
    return s.substr(pos);
  }
  bool open() override { return true; }
  void close() override {}
  double readValue() override {
    double v = 0;
    in >> v;
    return v;
  }
  bool readString(char* d, int max) override {
    std::string t;
    if (!(in >> t)) return false;
    std::strncpy(d, t.c_str(), static_cast<std::size_t>(max));
    d[max - 1] = '\0';
    return true;
  }
};

struct Stand : compat::BasicBehavior {
  int calls = 0;
  explicit Stand(compat::ErrorHandler& e) : BasicBehavior("example_stand", e) {}
  void execute() override { ++calls; }
};

TEST(Compat, WorkedExampleWithReferenceStyleHost) {
  Errors errors;
  compat::Engine engine(errors, &now);
  engine.registerEnumElement("example.mode", "example.mode.idle", 10);
  engine.registerEnumElement("example.mode", "example.mode.approach", 20);
  engine.registerEnumElement("example.mode", "example.mode.done", 30);
  engine.registerBooleanInputSymbol("example.ball_seen", &g_ballSeen);
  engine.registerDecimalInputSymbol("example.distance_to", &distanceTo);
  engine.registerDecimalInputSymbolDecimalParameter("example.distance_to", "example.distance_to.x", &g_px);
  engine.registerDecimalInputSymbolDecimalParameter("example.distance_to", "example.distance_to.y", &g_py);
  engine.registerDecimalOutputSymbol("example.speed", &g_speed);
  engine.registerEnumeratedOutputSymbol("example.mode", "example.mode", &g_mode);
  Stand stand(errors);
  engine.registerBasicBehavior(stand);
  StringSource source(readFile(XABSL_TEST_DATA "/worked_example.ic"));
  engine.createOptionGraph(source);
  ASSERT_FALSE(errors.errorsOccurred) << (errors.errors.empty() ? "" : errors.errors[0]);
  EXPECT_EQ(engine.getSelectedAgentName(), "example_agent");
  for (unsigned t : {0u, 500u, 1200u}) {
    g_now = t;
    engine.execute();
  }
  EXPECT_EQ(g_speed, 200);
  EXPECT_EQ(g_mode, 20);
  EXPECT_EQ(stand.calls, 2);
  g_distance = 400;
  for (unsigned t : {1300u, 1400u}) {
    g_now = t;
    engine.execute();
  }
  EXPECT_EQ(g_mode, 30);
  EXPECT_EQ(stand.calls, 3);
}

TEST(Compat, LoadErrorsReachThePrintErrorSink) {
  Errors errors;
  compat::Engine engine(errors, &now);
  StringSource source("0 0 1 root 0 1 s n nowhere");
  engine.createOptionGraph(source);
  ASSERT_TRUE(errors.errorsOccurred);
  EXPECT_NE(errors.errors.at(0).find("unknown-state"), std::string::npos);
  engine.reset();
  EXPECT_FALSE(errors.errorsOccurred);
}

}  // namespace
}  // namespace xabsl::test
