// Basic value types of the xabsl engine API: time, symbol kinds, diagnostics,
// the error handler interface and the team message (docs/engine.md §2.1, §2.9, §11).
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
  /// Who made the mistake: the behavior (its intermediate code, or what it did
  /// while executing) or the host program (a registration mistake, a call with
  /// an unknown name or in the wrong phase, a refused state blob).
  enum class Origin : std::uint8_t { Behavior, Host };
  Severity severity = Severity::Error;
  Origin origin = Origin::Behavior;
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

/// How Engine::load() reads intermediate code. The defaults behave like the
/// reference engine: every symbol and basic behavior the code uses must be registered.
struct LoadOptions {
  /// Agents the host will run. Empty: all of them. Otherwise only options that
  /// one of these agents' root options reaches need their symbols and basic
  /// behaviors registered; options with missing bindings stay loaded but are
  /// refused as root actions and as agents' roots. The first one is selected.
  std::vector<std::string> agents;
  /// Lower-case hex SHA-256 of the exact intermediate-code bytes (as `xabsl
  /// compile` writes to FILE.ic.sha256). Empty: not checked. A mismatch refuses
  /// the load with "digest-mismatch" before anything is read.
  std::string expectedSha256;
};

/// Optional sink for errors and messages. The engine also keeps a sticky
/// errorsOccurred() flag, so a handler is only needed for the texts.
class ErrorHandler {
 public:
  virtual ~ErrorHandler() = default;
  /// An error: a load failure, a registration mistake, a host-API misuse or a
  /// run-time error (Diagnostic::origin tells the host's from the behavior's).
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
