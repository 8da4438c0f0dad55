// Reference-style API (engine.md §2) over xabsl::Engine, so host code written
// for the reference engine (symbol modules calling registerDecimalInputSymbol
// with plain function pointers, an ErrorHandler with printError, an
// InputSource, createOptionGraph, execute() with a time function) ports
// mechanically. Header-only; new code should use xabsl/engine.h directly.
//
// Differences from the reference, on purpose: loading stops at the first error
// with one message naming the token position (no cascade); the InputSource must
// make readString() return false at the end of the input; messages are not
// truncated; the time function is sampled once per execute().
#pragma once

#include <cstdarg>
#include <cstdio>
#include <string>
#include <vector>

#include "xabsl/engine.h"

namespace xabsl::compat {

/// The reference's error handler: implement printError / printMessage.
class ErrorHandler {
 public:
  virtual ~ErrorHandler() = default;
  virtual void printError(const char* text) = 0;
  virtual void printMessage(const char* text) = 0;

  /// printf-style; sets errorsOccurred.
  void error(const char* format, ...) {
    va_list args;
    va_start(args, format);
    printError(format_(format, args).c_str());
    va_end(args);
    errorsOccurred = true;
  }
  /// printf-style; does not touch errorsOccurred.
  void message(const char* format, ...) {
    va_list args;
    va_start(args, format);
    printMessage(format_(format, args).c_str());
    va_end(args);
  }
  /// Sticky; the host clears it (the engine clears it only in reset()).
  bool errorsOccurred = false;

 private:
  static std::string format_(const char* format, va_list args) {
    va_list copy;
    va_copy(copy, args);
    int n = std::vsnprintf(nullptr, 0, format, copy);
    va_end(copy);
    std::string s(n > 0 ? static_cast<std::size_t>(n) : 0, '\0');
    if (n > 0) std::vsnprintf(&s[0], s.size() + 1, format, args);
    return s;
  }
};

/// The reference's token source (IC §1.2). readString must return false at the end.
class InputSource {
 public:
  virtual ~InputSource() = default;
  virtual bool open() = 0;
  virtual void close() = 0;
  virtual double readValue() = 0;
  virtual bool readString(char* destination, int maxLength) = 0;
};

/// A basic behavior in the reference style: override execute() and registerParameters().
class BasicBehavior {
 public:
  BasicBehavior(const char* name, ErrorHandler& errorHandler) : n(name), errorHandler_(errorHandler) {}
  virtual ~BasicBehavior() = default;
  virtual void execute() = 0;
  /// Bind members here with parameters->registerDecimal("bb.p", member) ...
  virtual void registerParameters() {}
  /// Called before execute() when a parameter value changed.
  virtual void parametersChanged() {}

  struct Parameters {
    xabsl::Engine* engine = nullptr;
    std::string behavior;
    void registerDecimal(const char* name, double& v) { engine->registerBasicBehaviorDecimalParameter(behavior, name, &v); }
    void registerBoolean(const char* name, bool& v) { engine->registerBasicBehaviorBooleanParameter(behavior, name, &v); }
    void registerEnumerated(const char* name, const char* enumeration, int& v) {
      engine->registerBasicBehaviorEnumeratedParameter(behavior, name, enumeration, &v);
    }
  };
  Parameters* parameters = &parameters_;
  std::string n;

 private:
  ErrorHandler& errorHandler_;
  Parameters parameters_;
};

/// The reference engine's operations with the reference names.
class Engine {
 public:
  Engine(ErrorHandler& e, unsigned (*time)()) : bridge_(e), engine_(&bridge_), time_(time) {}

  void registerEnumElement(const char* enumeration, const char* element, int value) {
    engine_.registerEnumElement(enumeration, element, value);
  }
  void registerDecimalInputSymbol(const char* name, const double* v) { engine_.registerDecimalInputSymbol(name, v); }
  void registerDecimalInputSymbol(const char* name, double (*f)()) {
    engine_.registerDecimalInputSymbol(name, std::function<double()>(f));
  }
  void registerBooleanInputSymbol(const char* name, const bool* v) { engine_.registerBooleanInputSymbol(name, v); }
  void registerBooleanInputSymbol(const char* name, bool (*f)()) {
    engine_.registerBooleanInputSymbol(name, std::function<bool()>(f));
  }
  void registerEnumeratedInputSymbol(const char* name, const char* enumeration, const int* v) {
    engine_.registerEnumeratedInputSymbol(name, enumeration, v);
  }
  void registerEnumeratedInputSymbol(const char* name, const char* enumeration, int (*f)()) {
    engine_.registerEnumeratedInputSymbol(name, enumeration, std::function<int()>(f));
  }
  void registerDecimalInputSymbolDecimalParameter(const char* s, const char* p, double* v) {
    engine_.registerInputSymbolDecimalParameter(s, p, v);
  }
  void registerDecimalInputSymbolBooleanParameter(const char* s, const char* p, bool* v) {
    engine_.registerInputSymbolBooleanParameter(s, p, v);
  }
  void registerDecimalInputSymbolEnumeratedParameter(const char* s, const char* p, const char* e, int* v) {
    engine_.registerInputSymbolEnumeratedParameter(s, p, e, v);
  }
  void registerBooleanInputSymbolDecimalParameter(const char* s, const char* p, double* v) {
    engine_.registerInputSymbolDecimalParameter(s, p, v);
  }
  void registerBooleanInputSymbolBooleanParameter(const char* s, const char* p, bool* v) {
    engine_.registerInputSymbolBooleanParameter(s, p, v);
  }
  void registerBooleanInputSymbolEnumeratedParameter(const char* s, const char* p, const char* e, int* v) {
    engine_.registerInputSymbolEnumeratedParameter(s, p, e, v);
  }
  void registerEnumeratedInputSymbolDecimalParameter(const char* s, const char* p, double* v) {
    engine_.registerInputSymbolDecimalParameter(s, p, v);
  }
  void registerEnumeratedInputSymbolBooleanParameter(const char* s, const char* p, bool* v) {
    engine_.registerInputSymbolBooleanParameter(s, p, v);
  }
  void registerEnumeratedInputSymbolEnumeratedParameter(const char* s, const char* p, const char* e, int* v) {
    engine_.registerInputSymbolEnumeratedParameter(s, p, e, v);
  }
  void registerDecimalInputSymbolParametersChanged(const char* s, void (*f)()) {
    engine_.registerInputSymbolParametersChanged(s, f);
  }
  void registerBooleanInputSymbolParametersChanged(const char* s, void (*f)()) {
    engine_.registerInputSymbolParametersChanged(s, f);
  }
  void registerEnumeratedInputSymbolParametersChanged(const char* s, void (*f)()) {
    engine_.registerInputSymbolParametersChanged(s, f);
  }
  void registerDecimalOutputSymbol(const char* name, double* v) { engine_.registerDecimalOutputSymbol(name, v); }
  void registerDecimalOutputSymbol(const char* name, void (*set)(double), double (*get)()) {
    engine_.registerDecimalOutputSymbol(name, std::function<void(double)>(set), std::function<double()>(get));
  }
  void registerBooleanOutputSymbol(const char* name, bool* v) { engine_.registerBooleanOutputSymbol(name, v); }
  void registerBooleanOutputSymbol(const char* name, void (*set)(bool), bool (*get)()) {
    engine_.registerBooleanOutputSymbol(name, std::function<void(bool)>(set), std::function<bool()>(get));
  }
  void registerEnumeratedOutputSymbol(const char* name, const char* enumeration, int* v) {
    engine_.registerEnumeratedOutputSymbol(name, enumeration, v);
  }
  void registerEnumeratedOutputSymbol(const char* name, const char* enumeration, void (*set)(int), int (*get)()) {
    engine_.registerEnumeratedOutputSymbol(name, enumeration, std::function<void(int)>(set), std::function<int()>(get));
  }
  /// Stores a pointer; the behavior must outlive the engine.
  void registerBasicBehavior(BasicBehavior& bb) {
    engine_.registerBasicBehavior(bb.n, [&bb] { bb.execute(); }, [&bb] { bb.parametersChanged(); });
    bb.parameters->engine = &engine_;
    bb.parameters->behavior = bb.n;
    bb.registerParameters();
  }

  /// Reads every token from `input` and loads it; success only through errorsOccurred, as in the reference.
  void createOptionGraph(InputSource& input) {
    if (!input.open()) {
      bridge_.owner.error("could not open the intermediate code");
      return;
    }
    std::string text;
    std::vector<char> buf(1 << 16);
    while (input.readString(buf.data(), static_cast<int>(buf.size()) - 1)) {
      buf.back() = '\0';
      if (buf[0] == '\0') break;
      text += buf.data();
      text += '\n';  // a stray "//" token then swallows only itself
    }
    input.close();
    (void)engine_.load(text);  // errors reach the handler through the bridge
  }
  /// One tick at the time function's current value.
  void execute() { engine_.execute(time_()); }
  bool setSelectedAgent(const char* name) { return engine_.selectAgent(name); }
  std::string getSelectedAgentName() const { return engine_.selectedAgent(); }
  void reset() {
    engine_.reset();
    bridge_.owner.errorsOccurred = false;
  }
  void setAgentPriority(int p) { engine_.setAgentPriority(p); }
  void setSynchronizationTicks(int t) { engine_.setSynchronizationTicks(t); }
  void prepareIncomingMessages() { engine_.prepareIncomingMessages(); }
  void processIncomingMessage(const TeamMessage& m) { engine_.processIncomingMessage(m); }
  void generateOutgoingMessage(TeamMessage& m) { engine_.generateOutgoingMessage(m); }

  /// The modern engine underneath (debug data, activation graph, ...).
  xabsl::Engine& engine() { return engine_; }

 private:
  struct Bridge : xabsl::ErrorHandler {
    explicit Bridge(compat::ErrorHandler& o) : owner(o) {}
    void onError(const Diagnostic& d) override { owner.error("%s", d.toString().c_str()); }
    void onMessage(const Diagnostic& d) override { owner.message("%s", d.toString().c_str()); }
    compat::ErrorHandler& owner;
  };
  Bridge bridge_;
  xabsl::Engine engine_;
  unsigned (*time_)();
};

}  // namespace xabsl::compat
