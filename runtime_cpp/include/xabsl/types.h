// Basic value types of the xabsl engine API: time, symbol kinds, diagnostics,
// the error handler interface and the team message (spec engine.md §2.1, §2.9, §11).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace xabsl {

/// Time in milliseconds. Timers are differences of these values and wrap
/// after 2^32 ms like the reference engine (engine.md §2.3).
using TimeMs = std::uint32_t;

/// The three value types of symbols, parameters and expressions.
enum class SymbolType : std::uint8_t { Decimal, Boolean, Enumerated };

/// One problem found while registering, loading or executing.
struct Diagnostic {
  enum class Severity : std::uint8_t { Error, Message };
  Severity severity = Severity::Error;
  /// Stable kebab-case identifier, e.g. "unknown-symbol", "unexpected-end".
  std::string code;
  /// Human-readable text naming the element involved.
  std::string message;
  /// Position of the offending intermediate-code token (1-based); 0 if not from the IC.
  std::size_t line = 0;
  std::size_t column = 0;
  /// Element being built, outermost first: "option 'a' > state 's' > action 2 > decimal expression".
  std::string context;

  /// "line:col: error[code]: message (in context)".
  [[nodiscard]] std::string toString() const;
};

/// Result of Engine::load(). Converts to true on success.
struct LoadResult {
  bool ok = false;
  std::vector<Diagnostic> diagnostics;
  explicit operator bool() const { return ok; }
  /// All diagnostics, one per line.
  [[nodiscard]] std::string toString() const;
};

/// Optional sink for errors and messages. The engine also keeps a sticky
/// errorsOccurred() flag, so a handler is only needed for the texts.
class ErrorHandler {
 public:
  virtual ~ErrorHandler() = default;
  /// An error: a load failure, a registration mistake or a run-time error.
  virtual void onError(const Diagnostic& d) = 0;
  /// A message that is not an error (e.g. a capacity conflict, a modulo by zero).
  virtual void onMessage(const Diagnostic& d) { (void)d; }
};

/// What one agent tells its teammates each tick about cooperative states
/// (engine.md §9.2). Ids index Engine::cooperativeStateCount(); transport is the host's business.
struct TeamMessage {
  std::vector<int> coopStatesExecuted;
  std::vector<int> coopStatesEntering;
  std::vector<int> coopStatesOptionExecuted;
  int agentPriority = 0;
};

}  // namespace xabsl
