// Shared helpers for the engine tests: a recording error handler and a small
// host with named variables.
#pragma once

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "xabsl/engine.h"

namespace xabsl::test {

struct Recorder : ErrorHandler {
  std::vector<Diagnostic> errors, messages;
  void onError(const Diagnostic& d) override { errors.push_back(d); }
  void onMessage(const Diagnostic& d) override { messages.push_back(d); }
  bool hasError(const std::string& code) const {
    for (const auto& d : errors)
      if (d.code == code) return true;
    return false;
  }
};

inline std::string readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

/// An engine plus host variables created on demand by name.
struct Rig {
  Recorder rec;
  Engine engine{&rec};
  std::map<std::string, std::unique_ptr<double>> d;
  std::map<std::string, std::unique_ptr<bool>> b;
  std::map<std::string, std::unique_ptr<int>> e;
  std::vector<std::string> log;  // basic behavior calls

  double& dv(const std::string& n) { auto& p = d[n]; if (!p) p = std::make_unique<double>(0); return *p; }
  bool& bv(const std::string& n) { auto& p = b[n]; if (!p) p = std::make_unique<bool>(false); return *p; }
  int& ev(const std::string& n) { auto& p = e[n]; if (!p) p = std::make_unique<int>(0); return *p; }

  void decimalOutput(const std::string& n) { engine.registerDecimalOutputSymbol(n, &dv(n)); }
  void booleanOutput(const std::string& n) { engine.registerBooleanOutputSymbol(n, &bv(n)); }
  void decimalInput(const std::string& n) { engine.registerDecimalInputSymbol(n, &dv(n)); }
  void booleanInput(const std::string& n) { engine.registerBooleanInputSymbol(n, &bv(n)); }
  /// A decimal output bound to a setter that appends each value to `sets` (read back: the last one).
  void recordedDecimalOutput(const std::string& n, std::vector<double>& sets) {
    engine.registerDecimalOutputSymbol(n, std::function<void(double)>([&sets](double v) { sets.push_back(v); }),
                                       std::function<double()>([&sets] { return sets.empty() ? 0 : sets.back(); }));
  }
  void behavior(const std::string& n) {
    engine.registerBasicBehavior(n, [this, n] { log.push_back(n); });
  }
  void load(const std::string& ic) {
    LoadResult r = engine.load(ic);
    ASSERT_TRUE(r.ok) << r.toString();
  }
  /// "root:state" of every option node of the last tick, in pre-order.
  std::string tree() const {
    std::string s;
    const ActivationGraph& g = engine.activationGraph();
    for (const auto& n : g.nodes) {
      if (!s.empty()) s += " ";
      if (n.kind == ActivationNode::Kind::BasicBehavior) {
        s += "@" + engine.basicBehaviorInfo(n.index).name;
      } else {
        const OptionInfo& o = engine.optionInfo(n.index);
        s += o.name + ":" + o.states[n.activeState].name;
      }
    }
    return s;
  }
  const ActivationNode* node(const std::string& option) const {
    for (const auto& n : engine.activationGraph().nodes)
      if (n.kind == ActivationNode::Kind::Option && engine.optionInfo(n.index).name == option) return &n;
    return nullptr;
  }
};

}  // namespace xabsl::test
