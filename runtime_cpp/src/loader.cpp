// Intermediate-code loader (docs/intermediate-code.md §1-§10, docs/engine.md §3).
//
// Reads the 2024 IC token by token and builds the index-based program of
// engine_impl.h. Every check of engine.md §11.2 and IC §10 is a load error with
// the token position and the element being built; nothing is skipped
// silently. Inputs are untrusted: counts are bounded by the remaining input,
// nesting is bounded, and the option graph must be loop-free and shallow, so a
// later execute() cannot recurse without bound.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>

#include "engine_impl.h"

namespace xabsl {

namespace {

constexpr int kMaxNesting = 256;         // expression / decision-tree nesting
constexpr int kMaxOptionDepth = 1000;    // longest option call chain
// Every call site expands to one value per callee parameter, so a small hostile
// file could otherwise describe gigabytes of code (real behaviors: ~10^4-10^5).
constexpr std::size_t kMaxInstructions = std::size_t{1} << 22;
// Enumeration of an expression whose symbol, parameter or enumeration is not
// registered: already reported, so nothing is checked against it.
constexpr int kUnresolved = -2;

struct Token {
  std::string_view text;
  std::size_t line = 0, column = 0;
};

/// Splits IC into whitespace-separated tokens. Skips `/`-to-end-of-line
/// comments anywhere between tokens (no IC token starts with `/`) and `#` lines
/// before the first token (IC §1.2 recommendation).
class Lexer {
 public:
  explicit Lexer(std::string_view s) : src_(s) {}

  bool atEnd() {
    skip();
    return pos_ >= src_.size();
  }
  bool next(Token& t) {
    skip();
    if (pos_ >= src_.size()) return false;
    std::size_t start = pos_;
    while (pos_ < src_.size() && !isSpace(src_[pos_])) ++pos_;
    t.text = src_.substr(start, pos_ - start);
    t.line = line_;
    t.column = start - lineStart_ + 1;
    sawToken_ = true;
    return true;
  }
  std::size_t remaining() const { return src_.size() - pos_; }
  std::size_t line() const { return line_; }
  std::size_t column() const { return pos_ - lineStart_ + 1; }

 private:
  static bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }
  void skip() {
    for (;;) {
      while (pos_ < src_.size() && isSpace(src_[pos_])) {
        if (src_[pos_] == '\n') {
          ++line_;
          lineStart_ = pos_ + 1;
        }
        ++pos_;
      }
      if (pos_ < src_.size() && (src_[pos_] == '/' || (!sawToken_ && src_[pos_] == '#'))) {
        while (pos_ < src_.size() && src_[pos_] != '\n') ++pos_;
        continue;
      }
      return;
    }
  }
  std::string_view src_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
  std::size_t lineStart_ = 0;
  bool sawToken_ = false;
};

/// A code fragment with its stack effect, so fragments can be reordered
/// (parameter lists are written in call-site order but run in declaration order).
struct Code {
  std::vector<Instr> ins;
  int depth = 0;
  int maxDepth = 0;
  /// Position that the last patched jump points to (a label); no fusion across it.
  std::size_t label = static_cast<std::size_t>(-1);

  std::size_t emit(Op op, int delta, std::int32_t a = 0) {
    Instr i;
    i.op = op;
    i.a = a;
    ins.push_back(i);
    adjust(delta);
    return ins.size() - 1;
  }
  void emitConst(double k) {
    Instr i;
    i.op = Op::PushConst;
    i.k = k;
    ins.push_back(i);
    adjust(1);
  }
  void adjust(int delta) {
    depth += delta;
    maxDepth = std::max(maxDepth, depth);
  }
  void append(const Code& c) {
    maxDepth = std::max(maxDepth, depth + c.maxDepth);
    depth += c.depth;
    ins.insert(ins.end(), c.ins.begin(), c.ins.end());
    if (c.label == c.ins.size()) label = ins.size();
  }
  /// Points the jump at `pos` to the end of the code.
  void patchToHere(std::size_t pos) {
    ins[pos].a = static_cast<std::int32_t>(ins.size() - (pos + 1));
    label = ins.size();
  }
  /// Emits binary `op`; `PushConst k; op` becomes `opK k` unless a jump lands between them.
  /// Emits JumpIfFalsePop, fused with the condition just emitted where possible. Returns its position.
  std::size_t emitBranch() {
    if (!ins.empty() && label != ins.size()) {
      Instr& last = ins.back();
      Op fused = Op::End;
      switch (last.op) {
        case Op::EqK: fused = Op::JumpUnlessEqK; break;
        case Op::NeK: fused = Op::JumpUnlessNeK; break;
        case Op::LtK: fused = Op::JumpUnlessLtK; break;
        case Op::LeK: fused = Op::JumpUnlessLeK; break;
        case Op::GtK: fused = Op::JumpUnlessGtK; break;
        case Op::GeK: fused = Op::JumpUnlessGeK; break;
        case Op::EnumEqK: fused = Op::JumpUnlessEnumEqK; break;
        case Op::Not: fused = Op::JumpIfTruePop; break;
        case Op::InputVarB: fused = Op::JumpUnlessVarB; break;
        case Op::ActionDone:
          fused = Op::JumpUnlessActionDone;
          last.b = last.a;  // the state
          break;
        default: break;
      }
      if (fused != Op::End) {
        last.op = fused;
        last.a = 0;  // patched later
        adjust(-1);  // the condition's value is consumed by the jump
        // The value compared, when it is one instruction that no jump lands after, joins in.
        const std::size_t n = ins.size();
        if (n >= 2 && label != n - 1) {
          Op& value = ins[n - 2].op;
          if (value == Op::InputVarE && fused == Op::JumpUnlessEnumEqK) value = Op::JumpUnlessVarEEqK;
          else if (value == Op::StateTime && fused == Op::JumpUnlessGtK) value = Op::JumpUnlessStateTimeGtK;
        }
        return n - 1;
      }
    }
    return emit(Op::JumpIfFalsePop, -1);
  }
  /// With a decimal input variable as the right operand, `InputVarD; op` becomes `withVariable`
  /// (where there is one; it keeps ptr).
  void emitBinary(Op op, Op fused, Op withVariable = Op::End) {
    if (!ins.empty() && ins.back().op == Op::PushConst && label != ins.size()) {
      ins.back().op = fused;  // keeps k
      adjust(-1);
      return;
    }
    if (withVariable != Op::End && !ins.empty() && ins.back().op == Op::InputVarD && label != ins.size()) {
      ins.back().op = withVariable;
      adjust(-1);
      return;
    }
    emit(op, -1);
  }
};

/// Where a parameter's value goes when its list is written as it is evaluated (Op::SetParamD ...).
struct ParamWrite {
  Op op;
  std::int32_t slot;     // SetOptionParam
  const void* variable;  // SetParam*
};

/// The writes into the host variables of input-function or basic-behavior parameters.
template <class Param>
std::vector<ParamWrite> hostWrites(const std::vector<Param>& params) {
  std::vector<ParamWrite> w;
  for (const Param& p : params)
    w.push_back({p.type == SymbolType::Decimal ? Op::SetParamD : p.type == SymbolType::Boolean ? Op::SetParamB
                                                                                                : Op::SetParamE,
                 0, p.variable});
  return w;
}

struct LoadFailure {
  Diagnostic d;
};

const char* typeWord(SymbolType t) {
  switch (t) {
    case SymbolType::Decimal: return "decimal";
    case SymbolType::Boolean: return "boolean";
    case SymbolType::Enumerated: return "enumerated";
  }
  return "?";
}

/// One use of something the host did not register (a missing binding). Loading
/// goes on after it, so one load reports every missing name.
struct MissingUse {
  std::string key;  // what is missing, e.g. "input symbol 'ball.x'": uses with one key are reported once
  int option;       // option whose declaration or definition uses it; -1 outside options
  Diagnostic d;
};

class Loader {
 public:
  Loader(Engine::Impl& e, std::string_view ic) : E(e), lex_(ic) {}

  void run();
  int maxStack = 0;
  int modSites = 0;
  std::vector<MissingUse> missing;

 private:
  Diagnostic here(const char* code, std::string message, bool atToken = true) const {
    Diagnostic d;
    d.code = code;
    d.message = std::move(message);
    if (atToken) {
      d.line = last_.line;
      d.column = last_.column;
    }
    for (std::size_t i = 0; i < ctx_.size(); ++i) {
      if (i) d.context += " > ";
      d.context += ctx_[i];
    }
    return d;
  }
  // Internal failure path: thrown here, caught in Engine::Impl::load (never leaves loader.cpp).
  [[noreturn]] void fail(const char* code, std::string message, bool atToken = true) {
    throw LoadFailure{here(code, std::move(message), atToken)};
  }
  /// A missing binding at the last token: recorded, and reading goes on.
  void missingBinding(const char* code, std::string key, std::string message) {
    missing.push_back({std::move(key), option_, here(code, std::move(message))});
  }
  /// " (registered as boolean)" when `name` is an input/output symbol of another type.
  std::string otherTypeHint(bool input, const std::string& n, SymbolType wanted) const {
    for (SymbolType t : {SymbolType::Decimal, SymbolType::Boolean, SymbolType::Enumerated})
      if (t != wanted && (input ? E.inputByName : E.outputByName)[static_cast<int>(t)].count(n))
        return std::string(" (it is registered as ") + typeWord(t) + ")";
    return "";
  }

  struct Ctx {
    Loader& l;
    Ctx(Loader& loader, std::string what) : l(loader) { l.ctx_.push_back(std::move(what)); }
    ~Ctx() { l.ctx_.pop_back(); }
  };
  struct Nest {
    Loader& l;
    explicit Nest(Loader& loader) : l(loader) {
      if (++l.nesting_ > kMaxNesting) l.fail("nesting-too-deep", "expression or decision tree nested deeper than " + std::to_string(kMaxNesting) + " levels");
    }
    ~Nest() { --l.nesting_; }
  };

  std::string_view token(const char* what) {
    Token t;
    if (!lex_.next(t)) {
      last_.line = lex_.line();
      last_.column = lex_.column();
      last_.text = {};
      fail("unexpected-end", std::string("input ended, expected ") + what);
    }
    last_ = t;
    return t.text;
  }
  std::string quoted() const { return "'" + std::string(last_.text) + "'"; }

  std::string name(const char* what) {
    std::string_view t = token(what);
    bool ok = !t.empty() && (std::isalpha(static_cast<unsigned char>(t[0])) || t[0] == '_');
    for (char c : t)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.')) ok = false;
    if (!ok) fail("invalid-name", std::string("expected ") + what + ", found " + quoted());
    return std::string(t);
  }
  char code(const char* what) {
    std::string_view t = token(what);
    if (t.size() != 1) fail("invalid-code", std::string("expected ") + what + ", found " + quoted());
    return t[0];
  }
  int count(const char* what) {
    std::string_view t = token(what);
    unsigned long long v = 0;
    auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size())
      fail("invalid-count", std::string("expected ") + what + " (a non-negative integer), found " + quoted());
    // Each counted item takes at least two bytes: bounds memory for hostile input.
    if (v > lex_.remaining() / 2 + 1)
      fail("count-too-large", std::string(what) + " " + quoted() + " exceeds what the rest of the input can hold");
    return static_cast<int>(v);
  }
  double number(const char* what) {
    std::string_view t = token(what);
    std::string_view n = t;
    if (!n.empty() && n[0] == '+') n.remove_prefix(1);
    double v = 0;
    auto r = std::from_chars(n.data(), n.data() + n.size(), v);
    if (n.empty() || r.ec != std::errc() || r.ptr != n.data() + n.size() || !std::isfinite(v))
      fail("invalid-number", std::string("expected ") + what + " (a finite number), found " + quoted());
    return v;
  }

  /// The enumeration's index, or kUnresolved (reported as a missing binding)
  /// when it is not registered or, with `needElements`, has no elements.
  int enumerationNamed(const std::string& n, bool needElements) {
    auto it = E.enumerationByName.find(n);
    if (it == E.enumerationByName.end()) {
      missingBinding("unknown-enumeration", "enumeration '" + n + "'", "unknown enumeration '" + n + "'");
      return kUnresolved;
    }
    if (needElements && E.enumerations[it->second].info.elements.empty()) {
      missingBinding("empty-enumeration", "elements of enumeration '" + n + "'",
                     "enumeration '" + n + "' has no elements");
      return kUnresolved;
    }
    return it->second;
  }
  /// Value of the enumeration's first element (initial value of enumerated storage).
  double firstValue(int enumeration) const {
    return enumeration < 0 ? 0 : E.enumerations[enumeration].info.elements.front().second;
  }

  void internalEnumerations();
  void internalSymbols();
  void optionDeclarations();
  void optionDefinition(int option);
  void agents();
  void checkOptionGraph();

  void action(std::size_t number, Code& body);
  /// Emits the code of a parameter list. True if it writes the values as they are evaluated
  /// (then a flag is left on the stack for the call's Written op), false if it leaves the values.
  bool parameterList(Code& out, const std::vector<ParameterInfo>* params, const std::string& callee,
                     bool hostCallee, const std::vector<ParamWrite>& writes);
  void statement(Code& c);
  void decimal(Code& c);
  void boolean(Code& c);
  int enumerated(Code& c, int expected);
  void conditional(Code& c, int& enumeration, SymbolType type);
  void appendProgram(Code& c, std::uint32_t& start);
  int inputSymbol(SymbolType type, Code& c);
  void fuseSimpleArguments(Code& c, std::size_t args);
  void pointAtValue(Instr& in);
  int optionParam(SymbolType type);
  int outputSymbol(SymbolType type, const std::string& n);

  Engine::Impl& E;
  Lexer lex_;
  Token last_;
  std::vector<std::string> ctx_;
  int nesting_ = 0;
  int option_ = -1;  // option whose block is being read (context of p, t)
  int state_ = -1;   // global index of the state being read (context of s, t, x)
  int leaf_ = 0;     // next decision leaf id of this state
  std::vector<std::unordered_map<std::string, int>> stateByName_;
  // Name -> position indices, built on first use so lookups stay O(1) on any input.
  std::unordered_map<const void*, std::unordered_map<std::string, std::size_t>> paramIndex_;
  std::unordered_map<int, std::unordered_map<std::string, std::size_t>> elementIndex_;
  std::vector<int> childMark_;  // per option: last state that listed it as a child

  const std::unordered_map<std::string, std::size_t>& paramIndex(const std::vector<ParameterInfo>& ps) {
    auto [it, fresh] = paramIndex_.try_emplace(&ps);
    if (fresh)
      for (std::size_t j = 0; j < ps.size(); ++j) it->second.emplace(ps[j].name, j);
    return it->second;
  }
  const std::unordered_map<std::string, std::size_t>& elementIndex(int enumeration) {
    auto [it, fresh] = elementIndex_.try_emplace(enumeration);
    if (fresh) {
      const auto& els = E.enumerations[enumeration].info.elements;
      for (std::size_t j = 0; j < els.size(); ++j) it->second.emplace(els[j].first, j);  // first wins
    }
    return it->second;
  }
};

void Loader::appendProgram(Code& c, std::uint32_t& start) {
  if (E.code.size() + c.ins.size() >= kMaxInstructions)
    fail("code-too-large", "the behavior expands to more than " + std::to_string(kMaxInstructions) +
                               " instructions");
  if (!c.ins.empty() && c.label != c.ins.size()) {  // no jump lands on the End
    Op& last = c.ins.back().op;
    if (last == Op::CallOption) last = Op::CallOptionEnd;
    else if (last == Op::CallOptionWritten) last = Op::CallOptionWrittenEnd;
  }
  c.emit(Op::End, 0);
  start = static_cast<std::uint32_t>(E.code.size());
  E.code.insert(E.code.end(), c.ins.begin(), c.ins.end());
  maxStack = std::max(maxStack, c.maxDepth);
}

void Loader::run() {
  internalEnumerations();
  internalSymbols();
  optionDeclarations();
  for (int o = 0; o < static_cast<int>(E.options.size()); ++o) optionDefinition(o);
  agents();
  if (!lex_.atEnd()) {
    Token t;
    lex_.next(t);
    last_ = t;
    fail("trailing-input", "unexpected " + quoted() + " after the agent list");
  }
  checkOptionGraph();
}

void Loader::internalEnumerations() {
  Ctx c(*this, "internal enumerations");
  int n = count("number of internal enumerations");
  for (int i = 0; i < n; ++i) {
    std::string en = name("enumeration name");
    Ctx c2(*this, "internal enumeration '" + en + "'");
    if (E.enumerationByName.count(en))
      fail("duplicate-enumeration", "internal enumeration '" + en +
                                        "' is already registered (internal enumerations must not be registered by the host)");
    int idx = E.enumerationFor(en, true);
    E.enumerations[idx].info.internal = true;
    int m = count("number of elements");
    std::unordered_map<std::string, int> seen;
    for (int j = 0; j < m; ++j) {
      std::string el = name("element name");
      if (!seen.emplace(el, j).second) fail("duplicate-element", "element '" + el + "' appears twice");
      E.enumerations[idx].info.elements.emplace_back(el, j);
    }
  }
}

void Loader::internalSymbols() {
  Ctx c(*this, "internal symbols");
  int n = count("number of internal symbols");
  for (int i = 0; i < n; ++i) {
    char t = code("internal symbol type (d, b or e)");
    SymbolType type;
    int en = -1;
    std::string enName;
    if (t == 'd') type = SymbolType::Decimal;
    else if (t == 'b') type = SymbolType::Boolean;
    else if (t == 'e') {
      type = SymbolType::Enumerated;
      enName = name("enumeration name");
      en = enumerationNamed(enName, true);
    } else {
      fail("unknown-type-code", "unknown internal symbol type " + quoted() + " (expected d, b or e)");
    }
    std::string sym = name("internal symbol name");
    if (!E.addOutput(sym, type, enName, BindingKind::Internal, nullptr, nullptr, nullptr, nullptr))
      fail("duplicate-symbol", std::string(typeWord(type)) + " internal symbol '" + sym +
                                   "' is already registered (internal symbols must not be registered by the host)");
    if (type == SymbolType::Enumerated) E.outputs.back().internalValue = firstValue(en);
  }
}

void Loader::optionDeclarations() {
  Ctx c(*this, "option declarations");
  int n = count("number of options");
  E.options.reserve(n);
  for (int i = 0; i < n; ++i) {
    option_ = i;  // the option a missing enumeration belongs to
    std::string on = name("option name");
    Ctx c2(*this, "option '" + on + "'");
    if (E.optionByName.count(on)) fail("duplicate-option", "option '" + on + "' declared twice");
    Option o;
    o.info.name = on;
    o.firstParam = static_cast<int>(E.paramValues.size());
    int p = count("number of option parameters");
    std::unordered_map<std::string, int> seen;
    for (int j = 0; j < p; ++j) {
      char t = code("parameter type (d, b or e)");
      ParameterInfo pi;
      double initial = 0;
      if (t == 'd') pi.type = SymbolType::Decimal;
      else if (t == 'b') pi.type = SymbolType::Boolean;
      else if (t == 'e') {
        pi.type = SymbolType::Enumerated;
        pi.enumeration = enumerationNamed(name("enumeration name"), true);
        initial = firstValue(pi.enumeration);
      } else {
        fail("unknown-type-code", "unknown parameter type " + quoted() + " (expected d, b or e)");
      }
      pi.name = name("parameter name");
      if (!seen.emplace(pi.name, j).second) fail("duplicate-parameter", "parameter '" + pi.name + "' declared twice");
      o.paramTypes.push_back(pi.type);
      o.info.parameters.push_back(pi);
      E.paramValues.push_back(initial);
    }
    o.paramCount = p;
    E.optionByName.emplace(on, static_cast<int>(E.options.size()));
    E.options.push_back(std::move(o));
  }
  option_ = -1;
  stateByName_.resize(E.options.size());
  childMark_.assign(E.options.size(), -1);
}

void Loader::optionDefinition(int oi) {
  option_ = oi;
  Ctx c(*this, "option '" + E.options[oi].info.name + "'");
  int n = count("number of states");
  if (n == 0) fail("no-states", "option has no states");
  Option& o = E.options[oi];
  o.firstState = static_cast<int>(E.states.size());
  o.stateCount = n;
  auto& byName = stateByName_[oi];
  for (int i = 0; i < n; ++i) {
    std::string sn = name("state name");
    if (byName.count(sn)) fail("duplicate-state", "state '" + sn + "' declared twice");
    byName.emplace(sn, i);
    StateInfo si;
    si.name = sn;
    char k = code("state kind (n, c or s)");
    if (k == 'c' || k == 's') {
      double v = number("number of agents");
      if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
        fail("invalid-number", "number of agents " + quoted() + " is out of range");
      si.coop = k == 'c' ? StateInfo::Coop::Capacity : StateInfo::Coop::Synchronized;
      si.coopNumber = static_cast<int>(v);
    } else if (k != 'n') {
      fail("unknown-state-kind", "unknown state kind " + quoted() + " of state '" + sn + "' (expected n, c or s)");
    }
    State s;
    s.option = oi;
    E.states.push_back(s);
    E.options[oi].info.states.push_back(si);
  }
  std::string init = name("initial state name");
  auto it = byName.find(init);
  if (it == byName.end()) fail("unknown-state", "initial state '" + init + "' is not a state of the option");
  E.options[oi].initialState = E.options[oi].firstState + it->second;
  E.options[oi].info.initialState = it->second;
  E.options[oi].activeState = E.options[oi].initialState;

  for (int i = 0; i < n; ++i) {
    state_ = E.options[oi].firstState + i;
    leaf_ = 0;
    Ctx c2(*this, "state '" + E.options[oi].info.states[i].name + "'");
    std::string_view flag = token("target flag (0 or 1)");
    if (flag != "0" && flag != "1") fail("invalid-target-flag", "expected target flag 0 or 1, found " + quoted());
    E.states[state_].target = flag == "1";
    E.options[oi].info.states[i].target = flag == "1";
    int ac = count("number of actions");
    E.states[state_].firstAction = static_cast<std::uint32_t>(E.actions.size());
    E.states[state_].firstChild = static_cast<std::uint32_t>(E.stateChildren.size());
    Code body;
    for (int a = 0; a < ac; ++a) action(static_cast<std::size_t>(a) + 1, body);
    if (ac > 0) appendProgram(body, E.states[state_].body);
    E.states[state_].actionCount = static_cast<std::uint32_t>(ac);
    E.states[state_].childCount =
        static_cast<std::uint32_t>(E.stateChildren.size()) - E.states[state_].firstChild;
    Ctx c3(*this, "decision tree");
    Code d;
    statement(d);
    appendProgram(d, E.states[state_].decision);
  }
}

void Loader::action(std::size_t number, Code& body) {
  char k = code("action code (o, a, d, b or e)");
  Ctx c(*this, "action " + std::to_string(number));
  Action act{};
  Code code;
  bool written = false;  // the parameter list wrote its values (Loader::parameterList)
  switch (k) {
    case 'o': {
      std::string on = name("option name");
      auto it = E.optionByName.find(on);
      if (it == E.optionByName.end()) fail("unknown-option", "unknown option '" + on + "'");
      act.kind = ActionKind::CallOption;
      act.target = it->second;
      const Option& callee = E.options[it->second];
      std::vector<ParamWrite> writes;
      for (int j = 0; j < callee.paramCount; ++j) writes.push_back({Op::SetOptionParam, callee.firstParam + j, nullptr});
      written = parameterList(code, &callee.info.parameters, "option '" + on + "'", false, writes);
      if (childMark_[it->second] != state_) {  // each called option once per state
        childMark_[it->second] = state_;
        E.stateChildren.push_back(it->second);
      }
      break;
    }
    case 'a': {
      std::string bn = name("basic behavior name");
      auto it = E.behaviorByName.find(bn);
      act.kind = ActionKind::CallBB;
      if (it == E.behaviorByName.end()) {
        missingBinding("unknown-behavior", "basic behavior '" + bn + "'", "basic behavior '" + bn + "' is not registered");
        act.target = -1;  // never runs: the load fails or the option is not runnable
        parameterList(code, nullptr, "basic behavior '" + bn + "'", true, {});
        break;
      }
      act.target = it->second;
      const BasicBehavior& callee = E.behaviors[it->second];
      written = parameterList(code, &callee.info.parameters, "basic behavior '" + bn + "'", true,
                              hostWrites(callee.params));
      break;
    }
    case 'd':
    case 'b':
    case 'e': {
      SymbolType t = k == 'd' ? SymbolType::Decimal : k == 'b' ? SymbolType::Boolean : SymbolType::Enumerated;
      std::string sn = name("output symbol name");
      int s = outputSymbol(t, sn);
      act.kind = k == 'd' ? ActionKind::AssignD : k == 'b' ? ActionKind::AssignB : ActionKind::AssignE;
      act.target = s;
      Ctx c2(*this, "assignment to '" + sn + "'");
      if (t == SymbolType::Decimal) decimal(code);
      else if (t == SymbolType::Boolean) boolean(code);
      else enumerated(code, s < 0 ? kUnresolved : E.outputs[s].enumeration);
      break;
    }
    default:
      fail("unknown-action-code", "unknown action code " + quoted() + " (expected o, a, d, b or e)");
  }
  // The action's code, then what consumes its values (all of them: the body's depth stays 0).
  body.append(code);
  if (act.kind == ActionKind::AssignD || act.kind == ActionKind::AssignB || act.kind == ActionKind::AssignE) {
    std::size_t at = body.emit(Op::Assign, -1, act.target);
    body.ins[at].b = code.ins.size() == 1;  // a value of one instruction: no jump lands between it and here
  } else {
    Op op = act.kind == ActionKind::CallOption ? (written ? Op::CallOptionWritten : Op::CallOption)
                                               : (written ? Op::CallBBWritten : Op::CallBB);
    std::size_t at = body.emit(op, -code.depth, act.target);
    body.ins[at].b = code.depth;
  }
  E.actions.push_back(act);
}

int Loader::outputSymbol(SymbolType t, const std::string& n) {
  auto& m = E.outputByName[static_cast<int>(t)];
  auto it = m.find(n);
  if (it == m.end()) {
    missingBinding("unknown-symbol", std::string(typeWord(t)) + " output symbol '" + n + "'",
                   std::string("no ") + typeWord(t) + " output symbol '" + n + "' is registered" +
                       otherTypeHint(false, n, t));
    return -1;  // never read or written: the load fails or the option is not runnable
  }
  return it->second;
}

// `params` is null when the callee itself is missing (already reported): the
// values are read and dropped. For host callees (input symbols, basic
// behaviors) an unregistered or differently typed parameter is a missing
// binding; for options it is an error of the intermediate code.
bool Loader::parameterList(Code& out, const std::vector<ParameterInfo>* params, const std::string& callee,
                           bool hostCallee, const std::vector<ParamWrite>& writes) {
  Ctx c(*this, "parameters of " + callee);
  int n = count("number of parameters");
  const std::size_t declared = params ? params->size() : 0;
  std::vector<Code> frags(declared);
  std::vector<bool> given(declared, false);
  for (int i = 0; i < n; ++i) {
    char t = code("parameter type (d, b or e)");
    SymbolType type;
    std::string enName;
    if (t == 'd') type = SymbolType::Decimal;
    else if (t == 'b') type = SymbolType::Boolean;
    else if (t == 'e') {
      type = SymbolType::Enumerated;
      enName = name("enumeration name");
    } else {
      fail("unknown-type-code", "unknown parameter type " + quoted() + " (expected d, b or e)");
    }
    std::string pn = name("parameter name");
    Code dropped;
    Code* target = &dropped;
    int expected = kUnresolved;
    if (params) {
      const auto& index = paramIndex(*params);
      auto found = index.find(pn);
      if (found == index.end()) {
        if (!hostCallee) fail("unknown-parameter", callee + " has no parameter '" + pn + "'");
        missingBinding("unknown-parameter", "parameter '" + pn + "' of " + callee,
                       callee + " has no registered parameter '" + pn + "'");
      } else {
        std::size_t idx = found->second;
        const ParameterInfo& p = (*params)[idx];
        if (given[idx]) fail("duplicate-parameter", "parameter '" + pn + "' is given twice");
        if (p.type != type) {
          std::string msg = "parameter '" + pn + "' is " + typeWord(p.type) + ", not " + typeWord(type);
          if (!hostCallee) fail("parameter-type-mismatch", msg);
          missingBinding("parameter-type-mismatch", "parameter '" + pn + "' of " + callee,
                         msg + " (as registered for " + callee + ")");
        } else {
          given[idx] = true;
          target = &frags[idx];
          expected = p.enumeration;
        }
      }
    }
    Ctx c2(*this, "parameter '" + pn + "'");
    if (type == SymbolType::Decimal) decimal(*target);
    else if (type == SymbolType::Boolean) boolean(*target);
    else {
      int en = enumerationNamed(enName, false);
      if (target != &dropped && en != kUnresolved && expected != kUnresolved && en != expected)
        fail("enumeration-mismatch", "parameter '" + pn + "' has enumeration '" +
                                         E.enumerations[expected].info.name + "', not '" + enName + "'");
      enumerated(*target, en);
    }
  }
  // The reference engine evaluates decimal parameters first, then booleans, then enumerations
  // (each in declaration order), and writes each value as soon as it is evaluated. That shows
  // only where an expression calls the host: a getter may count its calls, and a nested call of
  // the same input function overwrites the parameters written before it. Such lists run that
  // way; the others leave their values in declaration order for the call to write, which is
  // faster and gives the same result. Omitted parameters get 0 / false / raw integer 0 (§6.1).
  auto callsHost = [](const Code& c) {
    return std::any_of(c.ins.begin(), c.ins.end(), [](const Instr& i) {
      return (i.op >= Op::InputD && i.op <= Op::InputE) || (i.op >= Op::InputFnD && i.op <= Op::InputFnArgsB) ||
             (i.op >= Op::OutputD && i.op <= Op::OutputE) || (i.op >= Op::InputWrittenD && i.op <= Op::InputWrittenE);
    });
  };
  const bool inOrder = declared >= 2 && writes.size() == declared && std::any_of(frags.begin(), frags.end(), callsHost);
  if (!inOrder) {
    for (std::size_t j = 0; j < declared; ++j) {
      if (given[j]) out.append(frags[j]);
      else out.emitConst(0);
    }
    return false;
  }
  out.emitConst(0);  // "a value changed"
  for (SymbolType type : {SymbolType::Decimal, SymbolType::Boolean, SymbolType::Enumerated})
    for (std::size_t j = 0; j < declared; ++j) {
      if ((*params)[j].type != type) continue;
      if (given[j]) out.append(frags[j]);
      else out.emitConst(0);
      std::size_t at = out.emit(writes[j].op, -1, writes[j].slot);
      out.ins[at].ptr = writes[j].variable;
    }
  return true;
}

void Loader::statement(Code& c) {
  Nest guard(*this);
  char k = code("decision code (t or i)");
  if (k == 't') {
    std::string sn = name("state name");
    auto& byName = stateByName_[option_];
    auto it = byName.find(sn);
    if (it == byName.end()) fail("unknown-state", "transition to unknown state '" + sn + "'");
    std::size_t pos = c.emit(Op::Goto, 0, E.options[option_].firstState + it->second);
    c.ins[pos].b = leaf_++;
  } else if (k == 'i') {
    boolean(c);
    std::size_t jump = c.emitBranch();
    statement(c);
    c.patchToHere(jump);
    statement(c);
  } else {
    fail("unknown-statement-code", "unknown decision code " + quoted() + " (expected t or i)");
  }
}

int Loader::inputSymbol(SymbolType type, Code& c) {
  std::string sn = name("input symbol name");
  auto& m = E.inputByName[static_cast<int>(type)];
  auto it = m.find(sn);
  if (it == m.end()) {
    missingBinding("unknown-symbol", std::string(typeWord(type)) + " input symbol '" + sn + "'",
                   std::string("no ") + typeWord(type) + " input symbol '" + sn + "' is registered" +
                       otherTypeHint(true, sn, type));
    parameterList(c, nullptr, "input symbol '" + sn + "'", true, {});
    c.emitConst(0);  // placeholder of the right stack effect; never runs
    return -1;
  }
  const InputSymbol& s = E.inputs[it->second];
  const std::size_t args = c.ins.size();
  if (parameterList(c, &s.info.parameters, "input symbol '" + sn + "'", true, hostWrites(s.params))) {
    c.emit(type == SymbolType::Decimal ? Op::InputWrittenD : type == SymbolType::Boolean ? Op::InputWrittenB
                                                                                         : Op::InputWrittenE,
           0, it->second);
    return it->second;
  }
  Op op = type == SymbolType::Decimal ? Op::InputD : type == SymbolType::Boolean ? Op::InputB : Op::InputE;
  bool fn = s.kind == BindingKind::Function && s.decimalParamsOnly && !s.parametersChanged;
  if (s.params.empty() && s.kind == BindingKind::Variable)  // the common case: one load, no call
    op = type == SymbolType::Decimal ? Op::InputVarD : type == SymbolType::Boolean ? Op::InputVarB : Op::InputVarE;
  else if (fn && type != SymbolType::Enumerated)  // the next most common: a call without readInput()
    op = type == SymbolType::Decimal ? Op::InputFnD : Op::InputFnB;
  std::size_t pos = c.emit(op, 1 - static_cast<int>(s.params.size()), it->second);
  if (op == Op::InputVarD || op == Op::InputVarB || op == Op::InputVarE) c.ins[pos].ptr = s.variable;
  else if (op == Op::InputFnD || op == Op::InputFnB) c.ins[pos].ptr = &s;
  else c.ins[pos].b = static_cast<std::int32_t>(s.params.size());
  if ((op == Op::InputFnD || op == Op::InputFnB) && !s.params.empty()) fuseSimpleArguments(c, args);
  return it->second;
}

// A decimal that a fused instruction can read through a pointer: a constant or an input variable.
bool isPlainDecimal(const Instr& in) { return in.op == Op::PushConst || in.op == Op::InputVarD; }

// A PushConst or InputVarD that a fused instruction reads: ptr is where its value is.
void Loader::pointAtValue(Instr& in) {
  if (in.op != Op::PushConst) return;  // an InputVarD points at its variable already
  E.fusedConstants.push_back(in.k);
  in.ptr = &E.fusedConstants.back();
}

// An input function's arguments that are each one instruction (each argument has at least one,
// so as many instructions as parameters means one each) and a constant or a decimal input
// variable: the call moves in front of them as InputFnArgs*, and they keep only where their
// value is. No jump lands among them: none of them jumps.
void Loader::fuseSimpleArguments(Code& c, std::size_t args) {
  const std::size_t call = c.ins.size() - 1;
  if (call - args != static_cast<const InputSymbol*>(c.ins[call].ptr)->params.size()) return;
  for (std::size_t i = args; i < call; ++i)
    if (!isPlainDecimal(c.ins[i])) return;
  for (std::size_t i = args; i < call; ++i) pointAtValue(c.ins[i]);
  c.ins[call].op = c.ins[call].op == Op::InputFnD ? Op::InputFnArgsD : Op::InputFnArgsB;
  std::rotate(c.ins.begin() + static_cast<std::ptrdiff_t>(args), c.ins.begin() + static_cast<std::ptrdiff_t>(call),
              c.ins.end());
  c.label = c.ins.size();  // the last argument is data now: no peephole may fuse it with what follows
}

int Loader::optionParam(SymbolType type) {
  std::string pn = name("option parameter name");
  const Option& o = E.options[option_];
  const auto& index = paramIndex(o.info.parameters);
  auto found = index.find(pn);
  if (found == index.end()) fail("unknown-parameter", "option '" + o.info.name + "' has no parameter '" + pn + "'");
  int j = static_cast<int>(found->second);
  if (o.paramTypes[j] != type)
    fail("parameter-type-mismatch", "parameter '" + pn + "' is " + typeWord(o.paramTypes[j]) + ", not " + typeWord(type));
  return j;
}

void Loader::conditional(Code& c, int& enumeration, SymbolType type) {
  boolean(c);
  std::size_t toElse = c.emitBranch();
  int ea = -1;
  if (type == SymbolType::Decimal) decimal(c);
  else if (type == SymbolType::Boolean) boolean(c);
  else ea = enumerated(c, enumeration);
  std::size_t toEnd = c.emit(Op::Jump, 0);
  c.adjust(-1);  // the else branch starts at the depth before the then branch
  c.patchToHere(toElse);
  if (type == SymbolType::Decimal) decimal(c);
  else if (type == SymbolType::Boolean) boolean(c);
  else enumeration = enumerated(c, enumeration >= 0 ? enumeration : ea);
  c.patchToHere(toEnd);
  // JumpUnlessVarB, x, Jump, y with x and y constants or decimal variables: one SelectVarB,
  // which has no branch to mispredict, then x and y as data.
  if (type == SymbolType::Decimal && c.ins[toElse].op == Op::JumpUnlessVarB && toEnd == toElse + 2 &&
      c.ins.size() == toEnd + 2 && isPlainDecimal(c.ins[toElse + 1]) && isPlainDecimal(c.ins[toEnd + 1])) {
    c.ins[toElse].op = Op::SelectVarB;
    pointAtValue(c.ins[toElse + 1]);
    pointAtValue(c.ins[toEnd + 1]);
    c.ins.erase(c.ins.begin() + static_cast<std::ptrdiff_t>(toEnd));
    c.label = c.ins.size();  // x and y are data now: no peephole may fuse y with what follows
  }
}

void Loader::decimal(Code& c) {
  Nest guard(*this);
  char k = code("decimal expression code");
  switch (k) {
    case 'v':
    case 'c': c.emitConst(number("decimal value")); break;
    case 'i': inputSymbol(SymbolType::Decimal, c); break;
    case 'o': c.emit(Op::OutputD, 1, outputSymbol(SymbolType::Decimal, name("output symbol name"))); break;
    case 'p': c.emit(Op::Param, 1, E.options[option_].firstParam + optionParam(SymbolType::Decimal)); break;
    case '+':
    case '-':
    case '*':
    case 'd':
    case '%': {
      decimal(c);
      decimal(c);
      if (k == '%') {
        std::size_t pos = c.emit(Op::Mod, -1);
        c.ins[pos].b = modSites++;
      } else if (k == '+') c.emitBinary(Op::Add, Op::AddK, Op::AddV);
      else if (k == '-') c.emitBinary(Op::Sub, Op::SubK, Op::SubV);
      else if (k == '*') c.emitBinary(Op::Mul, Op::MulK, Op::MulV);
      else c.emitBinary(Op::Div, Op::DivK);
      break;
    }
    case 's': c.emit(Op::StateTime, 1, state_); break;
    case 't': c.emit(Op::OptionTime, 1, option_); break;
    case 'q': {
      int none = -1;
      conditional(c, none, SymbolType::Decimal);
      break;
    }
    default: fail("unknown-expression-code", "unknown decimal expression code " + quoted());
  }
}

void Loader::boolean(Code& c) {
  Nest guard(*this);
  char k = code("boolean expression code");
  switch (k) {
    case 'v': {
      std::string_view t = token("boolean value");
      if (t != "true" && t != "false") fail("invalid-boolean", "expected true or false, found " + quoted());
      c.emitConst(t == "true" ? 1 : 0);
      break;
    }
    case 'i': inputSymbol(SymbolType::Boolean, c); break;
    case 'o': c.emit(Op::OutputB, 1, outputSymbol(SymbolType::Boolean, name("output symbol name"))); break;
    case 'p': c.emit(Op::Param, 1, E.options[option_].firstParam + optionParam(SymbolType::Boolean)); break;
    case 't': c.emit(Op::ActionDone, 1, state_); break;
    case 'x': c.emit(Op::Conflict, 1, state_); break;
    case 'c': {
      int left = enumerated(c, -1);
      enumerated(c, left);
      c.emitBinary(Op::EnumEq, Op::EnumEqK);
      break;
    }
    case '&':
    case '|': {
      int n = count("number of operands");
      if (n == 0) {
        c.emitConst(k == '&' ? 1 : 0);
        break;
      }
      std::vector<std::size_t> jumps;
      for (int i = 0; i < n; ++i) {
        boolean(c);
        if (i + 1 < n) jumps.push_back(c.emit(k == '&' ? Op::JumpIfFalseKeep : Op::JumpIfTrueKeep, -1));
      }
      for (std::size_t j : jumps) c.patchToHere(j);
      break;
    }
    case '!': boolean(c); c.emit(Op::Not, 0); break;
    case '=':
    case 'n':
    case '<':
    case 'l':
    case '>':
    case 'g': {
      decimal(c);
      decimal(c);
      if (k == '=') c.emitBinary(Op::Eq, Op::EqK);
      else if (k == 'n') c.emitBinary(Op::Ne, Op::NeK);
      else if (k == '<') c.emitBinary(Op::Lt, Op::LtK);
      else if (k == 'l') c.emitBinary(Op::Le, Op::LeK);
      else if (k == '>') c.emitBinary(Op::Gt, Op::GtK);
      else c.emitBinary(Op::Ge, Op::GeK);
      break;
    }
    case 'q': {
      // Not loadable by the reference engine (IC §7.2); a harmless superset here.
      int none = -1;
      conditional(c, none, SymbolType::Boolean);
      break;
    }
    default: fail("unknown-expression-code", "unknown boolean expression code " + quoted());
  }
}

int Loader::enumerated(Code& c, int expected) {
  Nest guard(*this);
  char k = code("enumerated expression code");
  int en = -1;
  auto check = [&](int actual, const std::string& what) {
    if (expected >= 0 && actual >= 0 && actual != expected)
      fail("enumeration-mismatch", what + " has enumeration '" + E.enumerations[actual].info.name +
                                       "', expected '" + E.enumerations[expected].info.name + "'");
  };
  switch (k) {
    case 'v': {
      std::string el = name("enumeration element");
      if (expected == kUnresolved) {  // its enumeration is missing (reported): any element will do
        c.emitConst(0);
        en = kUnresolved;
        break;
      }
      if (expected < 0)
        fail("enumeration-unknown", "element '" + el +
                                        "' cannot be resolved: its enumeration is not known here (a bare element cannot be the left operand of a comparison)");
      const auto& index = elementIndex(expected);
      auto it = index.find(el);
      if (it == index.end()) {
        const std::string& en_name = E.enumerations[expected].info.name;
        if (E.enumerations[expected].info.internal)  // internal elements come with the code itself
          fail("unknown-element", "'" + el + "' is not an element of enumeration '" + en_name + "'");
        missingBinding("unknown-element", "element '" + el + "' of enumeration '" + en_name + "'",
                       "'" + el + "' is not a registered element of enumeration '" + en_name + "'");
        c.emitConst(0);
      } else {
        c.emitConst(E.enumerations[expected].info.elements[it->second].second);
      }
      en = expected;
      break;
    }
    case 'i': {
      int s = inputSymbol(SymbolType::Enumerated, c);
      if (s < 0) {
        en = kUnresolved;
        break;
      }
      en = E.inputs[s].enumeration;
      check(en, "input symbol '" + E.inputs[s].name + "'");
      break;
    }
    case 'o': {
      std::string sn = name("output symbol name");
      int s = outputSymbol(SymbolType::Enumerated, sn);
      en = s < 0 ? kUnresolved : E.outputs[s].enumeration;
      check(en, "output symbol '" + sn + "'");
      c.emit(Op::OutputE, 1, s);
      break;
    }
    case 'p': {
      int j = optionParam(SymbolType::Enumerated);
      const Option& o = E.options[option_];
      en = o.info.parameters[j].enumeration;
      check(en, "parameter '" + o.info.parameters[j].name + "'");
      c.emit(Op::Param, 1, o.firstParam + j);
      break;
    }
    case 'q': {
      en = expected;
      conditional(c, en, SymbolType::Enumerated);
      break;
    }
    default: fail("unknown-expression-code", "unknown enumerated expression code " + quoted());
  }
  return en;
}

void Loader::agents() {
  Ctx c(*this, "agents");
  int n = count("number of agents");
  if (n == 0) fail("no-agents", "the intermediate code defines no agent");
  std::unordered_map<std::string, int> seen;
  for (int i = 0; i < n; ++i) {
    Agent a;
    a.name = name("agent name");
    if (!seen.emplace(a.name, i).second) fail("duplicate-agent", "agent '" + a.name + "' defined twice");
    std::string root = name("root option name");
    auto it = E.optionByName.find(root);
    if (it == E.optionByName.end()) fail("unknown-option", "root option '" + root + "' of agent '" + a.name + "' does not exist");
    a.rootOption = it->second;
    E.agents.push_back(std::move(a));
  }
}

// Every option (reachable or not) is checked, because the debug API can make
// any option a root action. Iterative, so hostile graphs cannot overflow the stack.
void Loader::checkOptionGraph() {
  ctx_.clear();
  const int n = static_cast<int>(E.options.size());
  std::vector<std::vector<int>> calls(n);
  for (int o = 0; o < n; ++o) {
    const Option& op = E.options[o];
    for (int s = op.firstState; s < op.firstState + op.stateCount; ++s) {
      const State& st = E.states[s];
      for (std::uint32_t a = st.firstAction; a < st.firstAction + st.actionCount; ++a)
        if (E.actions[a].kind == ActionKind::CallOption) calls[o].push_back(E.actions[a].target);
    }
  }
  std::vector<std::uint8_t> color(n, 0);  // 0 new, 1 on path, 2 done
  std::vector<int> height(n, 1);
  std::vector<std::pair<int, std::size_t>> path;
  for (int root = 0; root < n; ++root) {
    if (color[root]) continue;
    path.push_back({root, 0});
    color[root] = 1;
    while (!path.empty()) {
      auto& [o, next] = path.back();
      if (next < calls[o].size()) {
        int child = calls[o][next++];
        if (color[child] == 1) {
          std::string cycle;
          bool on = false;
          for (const auto& p : path) {
            if (p.first == child) on = true;
            if (on) cycle += E.options[p.first].info.name + " > ";
          }
          cycle += E.options[child].info.name;
          fail("option-graph-loop", "the option graph contains a loop: " + cycle, false);
        }
        if (color[child] == 0) {
          color[child] = 1;
          path.push_back({child, 0});
        }
      } else {
        int h = 1;
        for (int ch : calls[o]) h = std::max(h, height[ch] + 1);
        height[o] = h;
        if (h > kMaxOptionDepth)
          fail("option-graph-too-deep", "option '" + E.options[o].info.name + "' starts a call chain of more than " +
                                            std::to_string(kMaxOptionDepth) + " options", false);
        color[o] = 2;
        path.pop_back();
      }
    }
  }
}

}  // namespace

namespace {

/// Options that the root options `roots` reach, themselves included.
std::vector<std::uint8_t> reachableOptions(const Engine::Impl& e, const std::vector<int>& roots) {
  std::vector<std::uint8_t> seen(e.options.size(), 0);
  std::vector<int> todo(roots.begin(), roots.end());
  while (!todo.empty()) {
    int o = todo.back();
    todo.pop_back();
    if (seen[o]) continue;
    seen[o] = 1;
    const Option& op = e.options[o];
    for (int s = op.firstState; s < op.firstState + op.stateCount; ++s)
      for (std::uint32_t a = e.states[s].firstAction; a < e.states[s].firstAction + e.states[s].actionCount; ++a)
        if (e.actions[a].kind == ActionKind::CallOption && !seen[e.actions[a].target]) todo.push_back(e.actions[a].target);
  }
  return seen;
}

/// One diagnostic per missing name (its first use), in input order, with the number of uses.
std::vector<Diagnostic> missingBindingDiagnostics(const std::vector<const MissingUse*>& uses) {
  std::unordered_map<std::string, std::size_t> first;  // key -> index into out
  std::vector<Diagnostic> out;
  std::vector<std::size_t> useCount;
  for (const MissingUse* u : uses) {
    auto [it, fresh] = first.try_emplace(u->key, out.size());
    if (fresh) {
      out.push_back(u->d);
      out.back().origin = Diagnostic::Origin::Host;
      useCount.push_back(1);
    } else {
      ++useCount[it->second];
    }
  }
  for (std::size_t i = 0; i < out.size(); ++i)
    if (useCount[i] > 1) out[i].message += " (first of " + std::to_string(useCount[i]) + " uses)";
  return out;
}

}  // namespace

void Engine::Impl::markRunnableOptions() {
  // An option that is not bound makes every option that reaches it unrunnable:
  // walk the callers from the unbound ones (each option visited once).
  std::vector<std::vector<int>> callers(options.size());
  for (std::size_t o = 0; o < options.size(); ++o) {
    const Option& op = options[o];
    for (int s = op.firstState; s < op.firstState + op.stateCount; ++s)
      for (std::uint32_t a = states[s].firstAction; a < states[s].firstAction + states[s].actionCount; ++a)
        if (actions[a].kind == ActionKind::CallOption) callers[actions[a].target].push_back(static_cast<int>(o));
  }
  std::vector<int> todo;
  for (std::size_t o = 0; o < options.size(); ++o) {
    options[o].runnable = options[o].bound;
    if (!options[o].bound) todo.push_back(static_cast<int>(o));
  }
  while (!todo.empty()) {
    int o = todo.back();
    todo.pop_back();
    for (int c : callers[o])
      if (options[c].runnable) {
        options[c].runnable = false;
        todo.push_back(c);
      }
  }
}

LoadResult Engine::Impl::load(std::string_view ic, const LoadOptions& opts) {
  LoadResult result;
  auto report = [&](Diagnostic d) {
    if (d.origin == Diagnostic::Origin::Host) hostErrorsOccurred = true;
    errorsOccurred = true;  // a failed load: the engine cannot run
    if (errors) errors->onError(d);
    result.diagnostics.push_back(std::move(d));
  };
  auto hostError = [](const char* code, std::string message) {
    Diagnostic d;
    d.code = code;
    d.message = std::move(message);
    d.origin = Diagnostic::Origin::Host;
    return d;
  };
  if (loadAttempted) {
    report(hostError("already-loaded", "load() may be called only once per engine; create a new engine to reload"));
    return result;
  }
  loadAttempted = true;
  if (!registrationErrors.empty()) {
    result.diagnostics = registrationErrors;
    report(hostError("registration-failed", "not loading: symbol or behavior registration reported errors"));
    return result;
  }
  if (!opts.expectedSha256.empty()) {
    std::string actual = sha256Hex(ic);
    std::string expected = opts.expectedSha256;
    for (char& ch : expected) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (actual != expected) {
      Diagnostic d;
      d.code = "digest-mismatch";
      d.message = "the intermediate code's SHA-256 is " + actual + ", not the expected " + expected +
                  ": the file is damaged or is not the one compiled";
      report(d);
      return result;
    }
  }
  auto discard = [&] {  // leave no half-built behavior behind
    code.clear();
    fusedConstants.clear();
    options.clear();
    optionByName.clear();
    states.clear();
    actions.clear();
    agents.clear();
  };
  Loader loader(*this, ic);
  try {
    loader.run();
  } catch (const LoadFailure& f) {
    // Missing bindings found before the structural error, then the error itself.
    std::vector<const MissingUse*> all;
    for (const MissingUse& u : loader.missing) all.push_back(&u);
    for (Diagnostic& d : missingBindingDiagnostics(all)) report(std::move(d));
    report(f.d);
    discard();
    return result;
  } catch (const std::bad_alloc&) {
    Diagnostic d;
    d.code = "out-of-memory";
    d.message = "out of memory while loading";
    report(d);
    discard();
    return result;
  }
  // The agents the host will run, and the options they reach.
  std::vector<int> roots;
  int firstAgent = 0;
  for (const std::string& name : opts.agents) {
    auto it = std::find_if(agents.begin(), agents.end(), [&](const Agent& a) { return a.name == name; });
    if (it == agents.end()) {
      report(hostError("unknown-agent", "LoadOptions::agents names agent '" + name +
                                            "', which the intermediate code does not define"));
      continue;
    }
    if (roots.empty()) firstAgent = static_cast<int>(it - agents.begin());
    roots.push_back(it->rootOption);
  }
  if (!result.diagnostics.empty()) {
    discard();
    return result;
  }
  if (opts.agents.empty())
    for (const Agent& a : agents) roots.push_back(a.rootOption);
  std::vector<std::uint8_t> needed = reachableOptions(*this, roots);
  std::vector<const MissingUse*> neededUses;
  for (const MissingUse& u : loader.missing) {
    if (u.option < 0 || needed[u.option]) neededUses.push_back(&u);
    else options[u.option].bound = false;
  }
  if (!neededUses.empty()) {
    for (Diagnostic& d : missingBindingDiagnostics(neededUses)) report(std::move(d));
    discard();
    return result;
  }
  markRunnableOptions();
  indexEnumerationValues();
  specializeAssignments();
  for (Option& o : options)  // the public OptionInfo says -1 for an enumeration the host did not register
    for (ParameterInfo& p : o.info.parameters)
      if (p.enumeration == kUnresolved) p.enumeration = -1;
  for (std::size_t s = 0; s < states.size(); ++s) {
    const StateInfo& si = options[states[s].option].info.states[s - options[states[s].option].firstState];
    if (si.coop == StateInfo::Coop::Normal) continue;
    CoopState cs;
    cs.state = static_cast<int>(s);
    cs.capacity = si.coop == StateInfo::Coop::Capacity;
    cs.number = si.coopNumber;
    states[s].coop = static_cast<int>(coopStates.size());
    options[states[s].option].info.states[s - options[states[s].option].firstState].coopId = states[s].coop;
    coopStates.push_back(cs);
  }
  // Root actions push all parameters of their callee (any option or basic behavior).
  std::size_t depth = static_cast<std::size_t>(loader.maxStack);
  for (const Option& o : options) depth = std::max(depth, o.info.parameters.size());
  for (const BasicBehavior& b : behaviors) depth = std::max(depth, b.params.size());
  stack.assign(depth + 8, 0.0);
  modReported.assign(static_cast<std::size_t>(loader.modSites), 0);
  loaded = true;
  selectedAgent = firstAgent;
  installAgentRoot();
  result.ok = true;
  return result;
}

}  // namespace xabsl
