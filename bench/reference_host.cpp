// A host for the reference XABSL engine (xabsl::Engine of the NaoTH / GermanTeam sources), driven by
// the input model of docs/engine-trace.md, so that bench/engine_speed.py --reference-engine DIR can
// run it side by side with ours on the same intermediate code. Built by that script against the
// engine sources in DIR; it needs nothing of this project.
//
//   reference_host IC SYMS TICKS HOLD [AGENT]
//                                         prints the last tick's outputs as "N | name=value ..."
//                                         and the summary checksum of the run as "checksum=HEX"
//
// Each tick it folds the summary checksum of docs/engine-trace.md, as a trace driver's summary mode
// does, through the engine's public activation data (root actions, an option's active state and
// that state's actions); names are hashed once after loading, not per tick. The checksum must equal
// `xabsl-run --summary`'s for the same run, which shows that both drivers do the same work.
//
// It understands what bench/realistic_behavior.py and bench/synthetic.py declare: enumerations,
// plain input symbols and input functions, outputs, and basic behaviors; parameters of any type
// (pd, pb, pe) for input functions and basic behaviors. The engine
// calls host functions without a context argument, so each input function gets its own entry of a
// table of instantiated trampolines.
#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "XabslEngine.h"

namespace {

std::uint64_t mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
std::uint64_t nextWord(std::uint64_t& s) { return mix(s += 0x9E3779B97F4A7C15ULL); }
std::uint64_t fnv1a64(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}
double decimalFrom(std::uint64_t h, double lo, double span) {
  return lo + span * static_cast<double>((h >> 32) % 1001) / 1000.0;
}

enum class Kind { Decimal, Boolean, Enumerated };

struct PlainInput {
  std::uint64_t state;
  double lo, span;
  std::uint64_t elements;
  Kind kind;
  void* value;
};

struct InputFunction {
  std::uint64_t state = 0, r = 0;
  double lo = -1000, span = 2000;
  std::uint64_t elements = 1;  // of an enumerated function's enumeration
  double decimals[8] = {};
  int count = 0;
  bool decimalOnly = true;
  Kind kinds[8] = {};
  bool booleans[8] = {};
  int enumerated[8] = {};
  __attribute__((always_inline)) std::uint64_t hash() const {  // the bits of docs/engine-trace.md
    if (!decimalOnly) return mixedHash();
    std::uint64_t h = r;  // the common case, without a type switch, as our host has it
    for (int i = 0; i < count; ++i) {
      std::uint64_t bits;
      std::memcpy(&bits, &decimals[i], sizeof bits);
      h = mix(h ^ bits);
    }
    return h;
  }
  __attribute__((noinline)) std::uint64_t mixedHash() const {
    std::uint64_t h = r;
    for (int i = 0; i < count; ++i) {
      std::uint64_t bits;
      if (kinds[i] == Kind::Decimal) std::memcpy(&bits, &decimals[i], sizeof bits);
      else if (kinds[i] == Kind::Boolean) bits = booleans[i] ? 1 : 0;
      else bits = static_cast<std::uint64_t>(static_cast<std::int64_t>(enumerated[i]));
      h = mix(h ^ bits);
    }
    return h;
  }
};

// Stable addresses: the engine keeps pointers into these.
std::deque<double> doubles;
std::deque<bool> bools;
std::deque<int> ints;
std::deque<std::string> names;
std::vector<PlainInput> plainInputs;
std::vector<InputFunction> functions;  // reserved before registration
// Output symbols by name: the host's variable, or for an internal symbol (declared in the
// intermediate code, not registered) the engine's symbol object.
struct Output {
  Kind kind;
  const void* variable;
  const void* symbol;
  double value() const {
    if (kind == Kind::Decimal)
      return variable ? *static_cast<const double*>(variable)
                      : static_cast<const xabsl::DecimalOutputSymbol*>(symbol)->getValue();
    if (kind == Kind::Boolean)
      return (variable ? *static_cast<const bool*>(variable)
                       : static_cast<const xabsl::BooleanOutputSymbol*>(symbol)->getValue()) ? 1 : 0;
    return variable ? *static_cast<const int*>(variable)
                    : static_cast<const xabsl::EnumeratedOutputSymbol*>(symbol)->getValue();
  }
};
std::vector<std::pair<std::string, Output>> outputs;
unsigned now = 0;

constexpr int kMaxFunctions = 256;
template <int I> double decimalFunction() {
  const InputFunction& f = functions[I];
  return decimalFrom(f.hash(), f.lo, f.span);
}
template <int I> bool booleanFunction() { return (functions[I].hash() >> 63) != 0; }
template <int I> int enumeratedFunction() {
  return static_cast<int>((functions[I].hash() >> 32) % functions[I].elements);
}
template <int... I> constexpr auto decimalTable(std::integer_sequence<int, I...>) {
  return std::array<double (*)(), sizeof...(I)>{&decimalFunction<I>...};
}
template <int... I> constexpr auto booleanTable(std::integer_sequence<int, I...>) {
  return std::array<bool (*)(), sizeof...(I)>{&booleanFunction<I>...};
}
template <int... I> constexpr auto enumeratedTable(std::integer_sequence<int, I...>) {
  return std::array<int (*)(), sizeof...(I)>{&enumeratedFunction<I>...};
}
const auto kDecimalFunctions = decimalTable(std::make_integer_sequence<int, kMaxFunctions>{});
const auto kBooleanFunctions = booleanTable(std::make_integer_sequence<int, kMaxFunctions>{});
const auto kEnumeratedFunctions = enumeratedTable(std::make_integer_sequence<int, kMaxFunctions>{});

unsigned timeNow() { return now; }

class Errors : public xabsl::ErrorHandler {
 public:
  void printError(const char* text) override { std::fprintf(stderr, "error: %s\n", text); }
  void printMessage(const char*) override {}
};

// Whitespace-separated tokens; "//" starts a comment line.
class TextInput : public xabsl::InputSource {
 public:
  explicit TextInput(std::string text) : text_(std::move(text)) {}
  bool open() override {
    pos_ = 0;
    return true;
  }
  void close() override {}
  double readValue() override { return std::strtod(token().c_str(), nullptr); }
  bool readString(char* destination, int maxLength) override {  // maxLength characters and the terminator
    std::string t = token();
    std::strncpy(destination, t.c_str(), static_cast<std::size_t>(maxLength));
    destination[maxLength] = 0;
    return !t.empty();
  }

 private:
  std::string token() {
    for (;;) {
      while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
      if (text_.compare(pos_, 2, "//") != 0) break;
      while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    }
    std::size_t start = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    return text_.substr(start, pos_ - start);
  }
  std::string text_;
  std::size_t pos_ = 0;
};

class RecordingBehavior : public xabsl::BasicBehavior {
 public:
  RecordingBehavior(const char* name, xabsl::ErrorHandler& e) : xabsl::BasicBehavior(name, e) {}
  struct Parameter {
    Kind kind;
    const char* name;
    const char* enumeration;
  };
  std::vector<Parameter> declared;
  std::deque<double> decimals;
  std::deque<bool> booleans;
  std::deque<int> enumerated;
  void registerParameters() override {
    for (const Parameter& p : declared) {
      if (p.kind == Kind::Decimal) parameters->registerDecimal(p.name, decimals.emplace_back(0));
      else if (p.kind == Kind::Boolean) parameters->registerBoolean(p.name, booleans.emplace_back(false));
      else parameters->registerEnumerated(p.name, p.enumeration, enumerated.emplace_back(0));
    }
  }
  void execute() override {}
};

// The summary checksum's view of the loaded option graph: each action that calls an option or a
// basic behavior, with its name's hash; output-symbol actions are not in the tree.
struct TreeNode {
  const xabsl::Option* option;  // nullptr: a basic behavior
  std::uint64_t hash;           // fnv1a64(name), ^ 0x5bd1e995 for a basic behavior
};
std::unordered_map<const xabsl::Action*, TreeNode> treeNodes;
std::unordered_map<const xabsl::State*, std::uint64_t> stateHashes;

void indexTree(const xabsl::Engine& engine) {
  const auto& options = engine.getOptions();
  for (int o = 0; o < options.getSize(); ++o)
    for (int s = 0; s < options[o]->states.getSize(); ++s) {
      const xabsl::State* state = options[o]->states[s];
      stateHashes[state] = fnv1a64(state->n);
      for (int a = 0; a < state->actions.getSize(); ++a) {
        const xabsl::Action* action = state->actions[a];
        if (const xabsl::Option* option = action->getOption()) treeNodes[action] = {option, fnv1a64(option->n)};
        else if (const xabsl::BasicBehavior* b = action->getBasicBehavior())
          treeNodes[action] = {nullptr, fnv1a64(b->n) ^ 0x5bd1e995ULL};
      }
    }
  const auto& roots = engine.getRootActions();
  for (int r = 0; r < roots.getSize(); ++r)
    if (const xabsl::Option* option = roots[r]->getOption()) treeNodes[roots[r]] = {option, fnv1a64(option->n)};
}

std::uint64_t foldTree(const xabsl::Action* action, std::uint64_t c) {
  auto it = treeNodes.find(action);
  if (it == treeNodes.end()) return c;
  c = mix(c ^ it->second.hash);
  const xabsl::Option* option = it->second.option;
  if (option && option->activeState) {
    const xabsl::State* state = option->activeState;
    c = mix(c ^ stateHashes.at(state));
    for (int a = 0; a < state->actions.getSize(); ++a) c = foldTree(state->actions[a], c);
  }
  return c;
}

std::string readFile(const char* path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

const char* keep(const std::string& s) {
  names.push_back(s);
  return names.back().c_str();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5 && argc != 6) {
    std::fprintf(stderr, "usage: reference_host IC SYMS TICKS HOLD [AGENT]\n");
    return 2;
  }
  const std::string ic = readFile(argv[1]), syms = readFile(argv[2]);
  const long ticks = std::atol(argv[3]);
  const int hold = std::max(1, std::atoi(argv[4]));
  const std::uint64_t seed = 1;
  Errors errors;
  xabsl::Engine engine(errors, &timeNow);
  std::vector<std::vector<std::string>> lines;
  for (std::istringstream s(syms); !s.eof();) {
    std::string line, word;
    std::getline(s, line);
    std::istringstream w(line);
    lines.emplace_back();
    while (w >> word) lines.back().push_back(word);
  }
  functions.reserve(kMaxFunctions);
  std::map<std::string, std::uint64_t> enumSize;
  std::vector<std::unique_ptr<RecordingBehavior>> behaviors;
  const char* symbol = nullptr;
  InputFunction* function = nullptr;
  RecordingBehavior* behavior = nullptr;
  Kind functionKind = Kind::Decimal;  // of the input symbol whose parameters follow
  for (std::size_t l = 0; l < lines.size(); ++l) {
    const std::vector<std::string>& w = lines[l];
    if (w.empty()) continue;
    const std::string& k = w[0];
    const bool parameter = k == "pd" || k == "pb" || k == "pe";
    if (!parameter) function = nullptr, behavior = nullptr;
    if (k == "enum") {
      const char* e = keep(w[1]);
      for (std::size_t j = 2; j < w.size(); ++j) engine.registerEnumElement(e, keep(w[j]), static_cast<int>(j - 2));
      enumSize[w[1]] = w.size() - 2;
    } else if (k == "din" || k == "bin" || k == "ein") {
      // din NAME MIN MAX, bin NAME, ein ENUM NAME; followed by parameters for an input function.
      const std::string& n = k == "ein" ? w[2] : w[1];
      symbol = keep(n);
      functionKind = k == "din" ? Kind::Decimal : k == "bin" ? Kind::Boolean : Kind::Enumerated;
      double lo = -1000, hi = 1000;
      if (k == "din" && w.size() > 3 && w[2] != "-") lo = std::atof(w[2].c_str()), hi = std::atof(w[3].c_str());
      const std::uint64_t elements = k == "ein" ? std::max<std::uint64_t>(1, enumSize[w[1]]) : 1;
      const std::uint64_t state = fnv1a64(n) ^ (seed * 0x9E3779B97F4A7C15ULL);
      const bool parameterised = l + 1 < lines.size() && !lines[l + 1].empty() &&
                                 (lines[l + 1][0] == "pd" || lines[l + 1][0] == "pb" || lines[l + 1][0] == "pe");
      if (parameterised) {
        if (functions.size() == kMaxFunctions) return std::fprintf(stderr, "too many input functions\n"), 2;
        functions.emplace_back();
        function = &functions.back();
        function->state = state;
        function->lo = lo;
        function->span = hi - lo;
        function->elements = elements;
        const int index = static_cast<int>(functions.size()) - 1;
        if (k == "din") engine.registerDecimalInputSymbol(symbol, kDecimalFunctions[index]);
        else if (k == "bin") engine.registerBooleanInputSymbol(symbol, kBooleanFunctions[index]);
        else engine.registerEnumeratedInputSymbol(symbol, keep(w[1]), kEnumeratedFunctions[index]);
      } else if (k == "din") {
        doubles.push_back(0);
        engine.registerDecimalInputSymbol(symbol, &doubles.back());
        plainInputs.push_back({state, lo, hi - lo, 1, Kind::Decimal, &doubles.back()});
      } else if (k == "bin") {
        bools.push_back(false);
        engine.registerBooleanInputSymbol(symbol, &bools.back());
        plainInputs.push_back({state, 0, 0, 1, Kind::Boolean, &bools.back()});
      } else {
        ints.push_back(0);
        engine.registerEnumeratedInputSymbol(symbol, keep(w[1]), &ints.back());
        plainInputs.push_back({state, 0, 0, elements, Kind::Enumerated, &ints.back()});
      }
    } else if (parameter && behavior) {
      const Kind kind = k == "pd" ? Kind::Decimal : k == "pb" ? Kind::Boolean : Kind::Enumerated;
      behavior->declared.push_back({kind, keep(k == "pe" ? w[2] : w[1]), k == "pe" ? keep(w[1]) : nullptr});
    } else if (parameter && function) {
      if (function->count == 8) return std::fprintf(stderr, "more than 8 parameters\n"), 2;
      const int i = function->count++;
      if (k == "pd") {
        function->kinds[i] = Kind::Decimal;
        double* p = &function->decimals[i];
        if (functionKind == Kind::Decimal) engine.registerDecimalInputSymbolDecimalParameter(symbol, keep(w[1]), p);
        else if (functionKind == Kind::Boolean) engine.registerBooleanInputSymbolDecimalParameter(symbol, keep(w[1]), p);
        else engine.registerEnumeratedInputSymbolDecimalParameter(symbol, keep(w[1]), p);
      } else if (k == "pb") {
        function->decimalOnly = false;
        function->kinds[i] = Kind::Boolean;
        bool* p = &function->booleans[i];
        if (functionKind == Kind::Decimal) engine.registerDecimalInputSymbolBooleanParameter(symbol, keep(w[1]), p);
        else if (functionKind == Kind::Boolean) engine.registerBooleanInputSymbolBooleanParameter(symbol, keep(w[1]), p);
        else engine.registerEnumeratedInputSymbolBooleanParameter(symbol, keep(w[1]), p);
      } else {
        function->decimalOnly = false;
        function->kinds[i] = Kind::Enumerated;
        int* p = &function->enumerated[i];
        const char* name = keep(w[2]);
        const char* enumeration = keep(w[1]);
        if (functionKind == Kind::Decimal) engine.registerDecimalInputSymbolEnumeratedParameter(symbol, name, enumeration, p);
        else if (functionKind == Kind::Boolean)
          engine.registerBooleanInputSymbolEnumeratedParameter(symbol, name, enumeration, p);
        else engine.registerEnumeratedInputSymbolEnumeratedParameter(symbol, name, enumeration, p);
      }
    } else if (k == "dout") {
      doubles.push_back(0);
      engine.registerDecimalOutputSymbol(keep(w[1]), &doubles.back());
      outputs.push_back({w[1], {Kind::Decimal, &doubles.back(), nullptr}});
    } else if (k == "bout") {
      bools.push_back(false);
      engine.registerBooleanOutputSymbol(keep(w[1]), &bools.back());
      outputs.push_back({w[1], {Kind::Boolean, &bools.back(), nullptr}});
    } else if (k == "eout") {
      ints.push_back(0);
      engine.registerEnumeratedOutputSymbol(keep(w[2]), keep(w[1]), &ints.back());
      outputs.push_back({w[2], {Kind::Enumerated, &ints.back(), nullptr}});
    } else if (k == "bb") {
      behaviors.push_back(std::make_unique<RecordingBehavior>(keep(w[1]), errors));
      behavior = behaviors.back().get();
    } else {
      std::fprintf(stderr, "unsupported declaration: %s\n", k.c_str());
      return 2;
    }
  }
  for (auto& b : behaviors) engine.registerBasicBehavior(*b);
  TextInput input(ic);
  engine.createOptionGraph(input);
  if (errors.errorsOccurred) return 3;
  if (argc == 6 && !engine.setSelectedAgent(argv[5])) return std::fprintf(stderr, "unknown agent %s\n", argv[5]), 4;
  indexTree(engine);
  auto addInternal = [&](const auto& symbols, Kind kind) {
    for (int i = 0; i < symbols.getSize(); ++i) {
      const std::string name = symbols[i]->n;
      if (std::none_of(outputs.begin(), outputs.end(), [&](const auto& o) { return o.first == name; }))
        outputs.push_back({name, {kind, nullptr, symbols[i]}});
    }
  };
  addInternal(engine.decimalOutputSymbols, Kind::Decimal);
  addInternal(engine.booleanOutputSymbols, Kind::Boolean);
  addInternal(engine.enumeratedOutputSymbols, Kind::Enumerated);
  std::sort(outputs.begin(), outputs.end(), [](const auto& a, const auto& b) { return a.first < b.first; });  // OUT order
  std::uint64_t checksum = 0xC0FFEE;
  for (long t = 0; t < ticks; ++t) {
    now = static_cast<unsigned>(33 * t);
    if (t % hold == 0) {
      for (PlainInput& p : plainInputs) {
        const std::uint64_t h = nextWord(p.state);
        if (p.kind == Kind::Decimal) *static_cast<double*>(p.value) = decimalFrom(h, p.lo, p.span);
        else if (p.kind == Kind::Boolean) *static_cast<bool*>(p.value) = (h >> 63) != 0;
        else *static_cast<int*>(p.value) = static_cast<int>((h >> 32) % p.elements);
      }
      for (InputFunction& f : functions) f.r = nextWord(f.state);
    }
    engine.execute();
    const auto& roots = engine.getRootActions();
    for (int r = 0; r < roots.getSize(); ++r) checksum = foldTree(roots[r], checksum);
    for (const auto& [name, output] : outputs) {
      std::uint64_t x;
      if (output.kind == Kind::Decimal && output.variable) {
        std::memcpy(&x, output.variable, sizeof x);
      } else {
        const double v = output.value();
        if (output.kind == Kind::Decimal) std::memcpy(&x, &v, sizeof x);
        else x = static_cast<std::uint64_t>(static_cast<std::int64_t>(v));
      }
      checksum = mix(checksum ^ x);
    }
  }
  std::printf("%ld |", ticks - 1);
  for (const auto& [name, output] : outputs) {
    if (output.kind == Kind::Decimal) std::printf(" %s=%.17g", name.c_str(), output.value());
    else if (output.kind == Kind::Boolean) std::printf(" %s=%d", name.c_str(), static_cast<int>(output.value()));
    else std::printf(" %s=#%d", name.c_str(), static_cast<int>(output.value()));
  }
  std::printf("\nchecksum=%016llx\n", static_cast<unsigned long long>(checksum));
  return 0;
}
