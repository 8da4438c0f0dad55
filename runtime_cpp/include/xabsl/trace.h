// The symbol-table file, the pseudo-random input model and the trace format of
// docs/engine-trace.md, shared by the xabsl-run driver and the Python binding.
#pragma once

#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "xabsl/engine.h"

namespace xabsl::trace {

/// One declaration of a .syms file.
struct SymbolDecl {
  enum class Kind : std::uint8_t { Enum, DecimalInput, BooleanInput, EnumInput, DecimalOutput, BooleanOutput,
                                   EnumOutput, BasicBehavior };
  Kind kind;
  std::string name;
  std::string enumeration;             // Enum*: the enumeration's name
  std::vector<std::string> elements;   // Enum: element names, values 0..n-1
  double min = -1000, max = 1000;      // DecimalInput range
  std::vector<ParameterInfo> parameters;  // enumeration index unused; see parameterEnums
  std::vector<std::string> parameterEnums;
};

/// A parsed .syms file (declaration order kept).
struct SymbolTable {
  std::vector<SymbolDecl> decls;
  /// Parses the text; on failure returns false and sets `error` ("line N: ...").
  bool parse(const std::string& text, std::string& error);
};

/// splitmix64 finalizer and FNV-1a 64 (docs/engine-trace.md "Input model").
/// mix() is inline: the input model and the checksum call it per symbol and tick.
inline std::uint64_t mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
std::uint64_t fnv1a64(const std::string& s);

/// The host of the input model: plain variables for outputs and basic-behavior
/// parameters, seeded generators for inputs. Must outlive the engine it is
/// registered with.
class RandomHost {
 public:
  RandomHost(const SymbolTable& table, std::uint64_t seed, int hold);
  ~RandomHost();
  RandomHost(const RandomHost&) = delete;
  RandomHost& operator=(const RandomHost&) = delete;

  /// Registers enumerations, symbols and basic behaviors with `engine`.
  /// Returns false if a registration failed (the engine reports why).
  bool registerWith(Engine& engine);
  /// Draws new random words for tick `t` when `t % hold == 0`.
  void beginTick(std::int64_t t);
  /// The variable registered for external output symbol `name` (a double, bool or int
  /// by its type), or nullptr if there is none (unknown or internal symbol).
  [[nodiscard]] const void* outputVariable(const std::string& name) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// C++17 std::to_chars shortest form ("4000", "0.5", "-1e-07").
std::string formatNumber(double v);

/// The trace line "TICK | TREE | BB | OUT" of the engine's last tick.
std::string traceLine(const Engine& engine, std::int64_t tick);

/// The summary checksum of docs/engine-trace.md. Built once after load (it
/// hashes every name and sorts the outputs then), so folding a tick does no
/// string work.
class SummaryChecksum {
 public:
  /// With `host`, external outputs are read from the host's own variables (as a robot
  /// program reads them) rather than through the engine; the checksum is the same.
  explicit SummaryChecksum(const Engine& loaded, const RandomHost* host = nullptr);
  /// Folds the engine's last tick into `c` (start with 0xC0FFEE).
  [[nodiscard]] std::uint64_t fold(const Engine& engine, std::uint64_t c) const;

 private:
  struct OutputRead {
    const void* variable;  // the host's variable, or nullptr: ask the engine
    int symbol;
    SymbolType type;
  };
  std::vector<std::uint64_t> optionHash_, stateHash_, behaviorHash_;  // behaviors: ^ 0x5bd1e995 included
  std::vector<std::uint32_t> firstState_;  // per option: its first entry in stateHash_
  std::vector<OutputRead> outputs_;        // sorted by name
};

/// The whole xabsl-run program: parses `args` (without the program name),
/// writes the trace to `out` and errors to `err`, returns the exit status
/// (0 ok, 2 bad arguments / unreadable file, 3 load failure, 4 unknown agent,
/// 5 run-time error).
int runDriver(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace xabsl::trace
