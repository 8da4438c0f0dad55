// Symbol table, input model, trace and summary of docs/engine-trace.md.
#include "xabsl/trace.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <unordered_map>

namespace xabsl::trace {

std::uint64_t fnv1a64(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

// ------------------------------------------------------------------ .syms

bool SymbolTable::parse(const std::string& text, std::string& error) {
  decls.clear();
  std::istringstream in(text);
  std::string line;
  int lineNo = 0;
  SymbolDecl* owner = nullptr;
  auto bad = [&](const std::string& msg) {
    error = "line " + std::to_string(lineNo) + ": " + msg;
    return false;
  };
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::vector<std::string> t;
    for (std::string w; ls >> w;) t.push_back(w);
    if (t.empty() || t[0][0] == '#') continue;
    const std::string& k = t[0];
    auto need = [&](std::size_t n) { return t.size() == n; };
    SymbolDecl d;
    if (k == "enum") {
      if (t.size() < 2) return bad("enum needs a name");
      d.kind = SymbolDecl::Kind::Enum;
      d.name = t[1];
      d.elements.assign(t.begin() + 2, t.end());
    } else if (k == "din") {
      if (!need(4)) return bad("din needs NAME MIN MAX");
      d.kind = SymbolDecl::Kind::DecimalInput;
      d.name = t[1];
      if (t[2] != "-" || t[3] != "-") {
        auto num = [](const std::string& s, double& v) {
          auto r = std::from_chars(s.data(), s.data() + s.size(), v);
          return r.ec == std::errc() && r.ptr == s.data() + s.size();
        };
        if (!num(t[2], d.min) || !num(t[3], d.max)) {
          d.min = -1000;  // a range that is not numeric counts as none
          d.max = 1000;
        }
      }
    } else if (k == "bin" || k == "dout" || k == "bout" || k == "bb") {
      if (!need(2)) return bad(k + " needs NAME");
      d.kind = k == "bin" ? SymbolDecl::Kind::BooleanInput : k == "dout" ? SymbolDecl::Kind::DecimalOutput
               : k == "bout" ? SymbolDecl::Kind::BooleanOutput : SymbolDecl::Kind::BasicBehavior;
      d.name = t[1];
    } else if (k == "ein" || k == "eout") {
      if (!need(3)) return bad(k + " needs ENUM NAME");
      d.kind = k == "ein" ? SymbolDecl::Kind::EnumInput : SymbolDecl::Kind::EnumOutput;
      d.enumeration = t[1];
      d.name = t[2];
    } else if (k == "pd" || k == "pb" || k == "pe") {
      if (!owner) return bad(k + " without a preceding din/bin/ein/bb line");
      ParameterInfo p;
      std::string en;
      if (k == "pe") {
        if (!need(3)) return bad("pe needs ENUM NAME");
        p.type = SymbolType::Enumerated;
        en = t[1];
        p.name = t[2];
      } else {
        if (!need(2)) return bad(k + " needs NAME");
        p.type = k == "pd" ? SymbolType::Decimal : SymbolType::Boolean;
        p.name = t[1];
      }
      owner->parameters.push_back(p);
      owner->parameterEnums.push_back(en);
      continue;
    } else {
      return bad("unknown declaration '" + k + "'");
    }
    decls.push_back(std::move(d));
    auto kind = decls.back().kind;
    bool canOwn = kind == SymbolDecl::Kind::DecimalInput || kind == SymbolDecl::Kind::BooleanInput ||
                  kind == SymbolDecl::Kind::EnumInput || kind == SymbolDecl::Kind::BasicBehavior;
    // Re-taken after every push_back, so it never dangles.
    owner = canOwn ? &decls.back() : nullptr;
  }
  return true;
}

// ------------------------------------------------------------------ input model

namespace {

struct Value {
  double d = 0;
  bool b = false;
  int i = 0;
};

// The random input model of the trace format: a symbol's generator gives the
// next word, and a value is made from a word (hashed with the parameters first,
// for an input function).
std::uint64_t nextWord(std::uint64_t& state) {
  state += 0x9E3779B97F4A7C15ULL;
  return mix(state);
}
double decimalFrom(std::uint64_t h, double lo, double span) {
  // (h >> 32) % 1001 in 32 bits, the same integer, so that drawDecimals() vectorises.
  return lo + span * static_cast<double>(static_cast<std::uint32_t>(h >> 32) % 1001u) / 1000.0;
}
bool booleanFrom(std::uint64_t h) { return (h >> 63) != 0; }
// The 32-bit modulo gives the same integer as a 64-bit one (h >> 32 fits), and is cheaper.
int enumeratedFrom(std::uint64_t h, std::uint32_t elements) {
  return static_cast<int>(static_cast<std::uint32_t>(h >> 32) % elements);
}

// An input function: its value is made from its word of the tick, hashed with the parameters.
struct InputState {
  double lo = -1000, span = 2000;  // decimal: lo + span * k / 1000
  std::uint32_t elements = 1;
  const std::uint64_t* r = nullptr;  // the word of this tick, in RandomHost::Impl::functionWord
  std::vector<SymbolType> paramTypes;
  bool decimalParamsOnly = true;
  std::vector<Value> params;

  std::uint64_t hash() const {
    std::uint64_t h = *r;
    if (decimalParamsOnly) {  // the common case, without the type switch
      for (const Value& p : params) {
        std::uint64_t bits;
        std::memcpy(&bits, &p.d, sizeof bits);
        h = mix(h ^ bits);
      }
      return h;
    }
    for (std::size_t i = 0; i < params.size(); ++i) {
      std::uint64_t bits = 0;
      switch (paramTypes[i]) {
        case SymbolType::Decimal: std::memcpy(&bits, &params[i].d, sizeof bits); break;
        case SymbolType::Boolean: bits = params[i].b ? 1 : 0; break;
        case SymbolType::Enumerated: bits = static_cast<std::uint64_t>(static_cast<std::int64_t>(params[i].i)); break;
      }
      h = mix(h ^ bits);
    }
    return h;
  }
  static double decimal(void* c) {
    auto* s = static_cast<InputState*>(c);
    return decimalFrom(s->hash(), s->lo, s->span);
  }
  static bool boolean(void* c) { return booleanFrom(static_cast<InputState*>(c)->hash()); }
  static int enumerated(void* c) {
    auto* s = static_cast<InputState*>(c);
    return enumeratedFrom(s->hash(), s->elements);
  }
};

}  // namespace

struct RandomHost::Impl {
  SymbolTable table;
  std::uint64_t seed;
  int hold;
  std::vector<std::unique_ptr<InputState>> functions;
  // Every generator lives in an array of its kind, and beginTick() draws each kind in one loop
  // that vectorises (one generator per symbol, so the order of the draws does not matter). A
  // plain symbol's value (its own type only) is the array element the engine reads; an input
  // function keeps its word of the tick and computes its value when called. The arrays are
  // sized before registration and never resized: the engine points into them.
  std::vector<std::uint64_t> decimalState, booleanState, booleanWord, enumeratedState, functionState, functionWord;
  std::vector<double> decimalLo, decimalSpan, decimalValue;
  std::vector<std::uint32_t> enumeratedElements;
  std::vector<int> enumeratedValue;
  std::unique_ptr<bool[]> booleanValue;
  std::vector<std::unique_ptr<Value>> storage;  // outputs and basic-behavior parameters
  std::unordered_map<std::string, const void*> outputVariables;
};

RandomHost::RandomHost(const SymbolTable& table, std::uint64_t seed, int hold) : impl_(std::make_unique<Impl>()) {
  impl_->table = table;
  impl_->seed = seed;
  impl_->hold = hold < 1 ? 1 : hold;
}
RandomHost::~RandomHost() = default;

bool RandomHost::registerWith(Engine& e) {
  Impl& h = *impl_;
  bool ok = true;
  std::unordered_map<std::string, std::size_t> enumSize;
  for (const auto& d : h.table.decls)
    if (d.kind == SymbolDecl::Kind::Enum) {
      enumSize[d.name] = d.elements.size();
      for (std::size_t j = 0; j < d.elements.size(); ++j)
        ok &= e.registerEnumElement(d.name, d.elements[j], static_cast<int>(j));
    }
  auto value = [&] {
    h.storage.push_back(std::make_unique<Value>());
    return h.storage.back().get();
  };
  std::size_t plainDecimals = 0, plainBooleans = 0, plainEnumerated = 0, functions = 0;
  for (const auto& d : h.table.decls) {
    using K = SymbolDecl::Kind;
    bool input = d.kind == K::DecimalInput || d.kind == K::BooleanInput || d.kind == K::EnumInput;
    if (input && !d.parameters.empty()) ++functions;
    else if (d.kind == K::DecimalInput) ++plainDecimals;
    else if (d.kind == K::BooleanInput) ++plainBooleans;
    else if (d.kind == K::EnumInput) ++plainEnumerated;
  }
  h.decimalValue.assign(plainDecimals, 0.0);
  h.booleanValue = std::make_unique<bool[]>(plainBooleans);
  h.booleanWord.assign(plainBooleans, 0);
  h.enumeratedValue.assign(plainEnumerated, 0);
  h.functionWord.assign(functions, 0);
  for (const auto& d : h.table.decls) {
    using K = SymbolDecl::Kind;
    switch (d.kind) {
      case K::Enum: break;
      case K::DecimalInput:
      case K::BooleanInput:
      case K::EnumInput: {
        const std::uint64_t state = fnv1a64(d.name) ^ (h.seed * 0x9E3779B97F4A7C15ULL);
        const std::size_t elements = d.kind == K::EnumInput ? std::max<std::size_t>(1, enumSize[d.enumeration]) : 1;
        if (d.parameters.empty()) {  // the value depends only on the draw: a plain variable
          if (d.kind == K::DecimalInput) {
            std::size_t j = h.decimalState.size();
            h.decimalState.push_back(state);
            h.decimalLo.push_back(d.min);
            h.decimalSpan.push_back(d.max - d.min);
            ok &= e.registerDecimalInputSymbol(d.name, &h.decimalValue[j]);
          } else if (d.kind == K::BooleanInput) {
            std::size_t j = h.booleanState.size();
            h.booleanState.push_back(state);
            ok &= e.registerBooleanInputSymbol(d.name, &h.booleanValue[j]);
          } else {
            std::size_t j = h.enumeratedState.size();
            h.enumeratedState.push_back(state);
            h.enumeratedElements.push_back(static_cast<std::uint32_t>(elements));
            ok &= e.registerEnumeratedInputSymbol(d.name, d.enumeration, &h.enumeratedValue[j]);
          }
          break;
        }
        h.functions.push_back(std::make_unique<InputState>());
        InputState* p = h.functions.back().get();
        p->lo = d.min;
        p->span = d.max - d.min;
        p->elements = static_cast<std::uint32_t>(elements);
        p->r = &h.functionWord[h.functionState.size()];
        h.functionState.push_back(state);
        p->params.resize(d.parameters.size());
        if (d.kind == K::DecimalInput) ok &= e.registerDecimalInputSymbol(d.name, &InputState::decimal, p);
        else if (d.kind == K::BooleanInput) ok &= e.registerBooleanInputSymbol(d.name, &InputState::boolean, p);
        else ok &= e.registerEnumeratedInputSymbol(d.name, d.enumeration, &InputState::enumerated, p);
        for (std::size_t i = 0; i < d.parameters.size(); ++i) {
          const auto& pi = d.parameters[i];
          p->paramTypes.push_back(pi.type);
          if (pi.type != SymbolType::Decimal) p->decimalParamsOnly = false;
          if (pi.type == SymbolType::Decimal) ok &= e.registerInputSymbolDecimalParameter(d.name, pi.name, &p->params[i].d);
          else if (pi.type == SymbolType::Boolean) ok &= e.registerInputSymbolBooleanParameter(d.name, pi.name, &p->params[i].b);
          else ok &= e.registerInputSymbolEnumeratedParameter(d.name, pi.name, d.parameterEnums[i], &p->params[i].i);
        }
        break;
      }
      case K::DecimalOutput: {
        double* v = &value()->d;
        if (e.registerDecimalOutputSymbol(d.name, v)) h.outputVariables[d.name] = v;
        else ok = false;
        break;
      }
      case K::BooleanOutput: {
        bool* v = &value()->b;
        if (e.registerBooleanOutputSymbol(d.name, v)) h.outputVariables[d.name] = v;
        else ok = false;
        break;
      }
      case K::EnumOutput: {
        int* v = &value()->i;
        if (e.registerEnumeratedOutputSymbol(d.name, d.enumeration, v)) h.outputVariables[d.name] = v;
        else ok = false;
        break;
      }
      case K::BasicBehavior: {
        ok &= e.registerBasicBehavior(d.name, std::function<void()>([] {}));
        for (std::size_t i = 0; i < d.parameters.size(); ++i) {
          const auto& pi = d.parameters[i];
          Value* v = value();
          if (pi.type == SymbolType::Decimal) ok &= e.registerBasicBehaviorDecimalParameter(d.name, pi.name, &v->d);
          else if (pi.type == SymbolType::Boolean) ok &= e.registerBasicBehaviorBooleanParameter(d.name, pi.name, &v->b);
          else ok &= e.registerBasicBehaviorEnumeratedParameter(d.name, pi.name, d.parameterEnums[i], &v->i);
        }
        break;
      }
    }
  }
  return ok;
}

namespace {
// The draws of one kind: the next word of every generator in `state`, and the value it gives.
// The loops vectorise; on x86-64 with GCC or Clang they are also built for AVX2, which has four
// 64-bit lanes, and the CPU picks the build when the program starts.
#if defined(__x86_64__) && defined(__GNUC__) && defined(__linux__)
#define XABSL_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define XABSL_VECTOR_CLONES
#endif
XABSL_VECTOR_CLONES
void drawDecimals(std::uint64_t* __restrict state, const double* __restrict lo, const double* __restrict span,
                  double* __restrict value, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) value[i] = decimalFrom(nextWord(state[i]), lo[i], span[i]);
}
XABSL_VECTOR_CLONES
void drawWords(std::uint64_t* __restrict state, std::uint64_t* __restrict word, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) word[i] = nextWord(state[i]);
}
}  // namespace

void RandomHost::beginTick(std::int64_t t) {
  if (t % impl_->hold != 0) return;
  Impl& h = *impl_;
  // Without parameters the hash is the word itself.
  drawDecimals(h.decimalState.data(), h.decimalLo.data(), h.decimalSpan.data(), h.decimalValue.data(),
               h.decimalState.size());
  // Booleans in two loops: drawn as words (vectorised), then reduced to their top bit, because
  // a single loop storing bytes vectorises badly.
  drawWords(h.booleanState.data(), h.booleanWord.data(), h.booleanState.size());
  for (std::size_t i = 0; i < h.booleanState.size(); ++i) h.booleanValue[i] = booleanFrom(h.booleanWord[i]);
  for (std::size_t i = 0; i < h.enumeratedState.size(); ++i)  // an integer modulo per lane: not vectorised
    h.enumeratedValue[i] = enumeratedFrom(nextWord(h.enumeratedState[i]), h.enumeratedElements[i]);
  drawWords(h.functionState.data(), h.functionWord.data(), h.functionState.size());
}

const void* RandomHost::outputVariable(const std::string& name) const {
  auto it = impl_->outputVariables.find(name);
  return it == impl_->outputVariables.end() ? nullptr : it->second;
}

// ------------------------------------------------------------------ formatting

std::string formatNumber(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

namespace {

std::string formatValue(const Engine& e, SymbolType t, int enumeration, double v) {
  switch (t) {
    case SymbolType::Decimal: return formatNumber(v);
    case SymbolType::Boolean: return v != 0 ? "1" : "0";
    case SymbolType::Enumerated: {
      std::string_view n = e.enumerationElementName(enumeration, static_cast<int>(v));
      if (n.empty()) return "#" + std::to_string(static_cast<int>(v));
      return std::string(n);
    }
  }
  return "";
}

struct Tree {
  std::vector<std::vector<int>> children;
  std::vector<int> roots;
  explicit Tree(const ActivationGraph& g) : children(g.nodes.size()) {
    for (std::size_t i = 0; i < g.nodes.size(); ++i) {
      int p = g.nodes[i].parent;
      if (p < 0) roots.push_back(static_cast<int>(i));
      else children[p].push_back(static_cast<int>(i));
    }
  }
};

void formatNode(const Engine& e, const ActivationGraph& g, const Tree& t, int i, std::string& out) {
  const ActivationNode& n = g.nodes[i];
  if (n.kind == ActivationNode::Kind::BasicBehavior) {
    out += "@" + e.basicBehaviorInfo(n.index).name;
    return;
  }
  const OptionInfo& o = e.optionInfo(n.index);
  out += o.name;
  if (!o.parameters.empty()) {
    out += "(";
    bool first = true;
    for (SymbolType type : {SymbolType::Decimal, SymbolType::Boolean, SymbolType::Enumerated})
      for (std::size_t p = 0; p < o.parameters.size(); ++p) {
        if (o.parameters[p].type != type) continue;
        if (!first) out += ",";
        first = false;
        out += o.parameters[p].name + "=" +
               formatValue(e, type, o.parameters[p].enumeration, g.values[n.firstValue + p]);
      }
    out += ")";
  }
  out += ":" + o.states[n.activeState].name;
  if (!t.children[i].empty()) {
    out += "{";
    for (std::size_t c = 0; c < t.children[i].size(); ++c) {
      if (c) out += ",";
      formatNode(e, g, t, t.children[i][c], out);
    }
    out += "}";
  }
}

/// Output symbols sorted by name (byte order), the OUT order of the trace.
std::vector<int> sortedOutputs(const Engine& e) {
  std::vector<int> idx(e.outputSymbolCount());
  for (int i = 0; i < e.outputSymbolCount(); ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(),
            [&](int a, int b) { return e.outputSymbolInfo(a).name < e.outputSymbolInfo(b).name; });
  return idx;
}

}  // namespace

std::string traceLine(const Engine& e, std::int64_t tick) {
  const ActivationGraph& g = e.activationGraph();
  Tree t(g);
  std::string out = std::to_string(tick) + " | ";
  for (std::size_t r = 0; r < t.roots.size(); ++r) {
    if (r) out += ",";
    formatNode(e, g, t, t.roots[r], out);
  }
  out += " | ";
  bool first = true;
  for (const ActivationNode& n : g.nodes) {
    if (n.kind != ActivationNode::Kind::BasicBehavior) continue;
    if (!first) out += ";";
    first = false;
    const BasicBehaviorInfo& b = e.basicBehaviorInfo(n.index);
    out += b.name + "(";
    for (std::size_t p = 0; p < b.parameters.size(); ++p) {
      if (p) out += ",";
      out += b.parameters[p].name + "=" +
             formatValue(e, b.parameters[p].type, b.parameters[p].enumeration, g.values[n.firstValue + p]);
    }
    out += ")";
  }
  out += " |";
  for (int s : sortedOutputs(e)) {
    const OutputSymbolInfo& info = e.outputSymbolInfo(s);
    out += " " + info.name + "=" + formatValue(e, info.type, info.enumeration, e.outputSymbolValue(s));
  }
  return out;
}

SummaryChecksum::SummaryChecksum(const Engine& e, const RandomHost* host) {
  for (int o = 0; o < e.optionCount(); ++o) {
    const OptionInfo& info = e.optionInfo(o);
    optionHash_.push_back(fnv1a64(info.name));
    firstState_.push_back(static_cast<std::uint32_t>(stateHash_.size()));
    for (const StateInfo& st : info.states) stateHash_.push_back(fnv1a64(st.name));
  }
  for (int b = 0; b < e.basicBehaviorCount(); ++b)
    behaviorHash_.push_back(fnv1a64(e.basicBehaviorInfo(b).name) ^ 0x5bd1e995ULL);
  for (int s : sortedOutputs(e)) {
    const OutputSymbolInfo& info = e.outputSymbolInfo(s);
    const void* variable = host && !info.internal ? host->outputVariable(info.name) : nullptr;
    outputs_.push_back({variable, s, info.type});
  }
}

std::uint64_t SummaryChecksum::fold(const Engine& e, std::uint64_t c) const {
  // Pre-order node order equals the recursive fold order of docs/engine-trace.md.
  for (const ActivationNode& n : e.activationGraph().nodes) {
    if (n.kind == ActivationNode::Kind::Option) {
      c = mix(c ^ optionHash_[n.index]);
      if (n.activeState >= 0) c = mix(c ^ stateHash_[firstState_[n.index] + n.activeState]);
    } else {
      c = mix(c ^ behaviorHash_[n.index]);
    }
  }
  for (const OutputRead& o : outputs_) {
    std::uint64_t x;
    if (o.type == SymbolType::Decimal) {
      double v = o.variable ? *static_cast<const double*>(o.variable) : e.outputSymbolValue(o.symbol);
      std::memcpy(&x, &v, sizeof x);
    } else if (!o.variable) {  // the engine reads booleans as 0/1 and enumerations as integers
      x = static_cast<std::uint64_t>(static_cast<std::int64_t>(e.outputSymbolValue(o.symbol)));
    } else if (o.type == SymbolType::Boolean) {
      x = *static_cast<const bool*>(o.variable) ? 1 : 0;
    } else {
      x = static_cast<std::uint64_t>(static_cast<std::int64_t>(*static_cast<const int*>(o.variable)));
    }
    c = mix(c ^ x);
  }
  return c;
}

// ------------------------------------------------------------------ driver

namespace {

class StreamErrors : public ErrorHandler {
 public:
  explicit StreamErrors(std::ostream& err) : err_(err) {}
  void onError(const Diagnostic& d) override { err_ << d.toString() << "\n"; }
  void onMessage(const Diagnostic& d) override { err_ << d.toString() << "\n"; }

 private:
  std::ostream& err_;
};

bool readFile(const std::string& path, std::string& text) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::ostringstream s;
  s << f.rdbuf();
  text = s.str();
  return !f.bad();
}

bool parseInt(const std::string& s, long long& v) {
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

int runDriver(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const char* usage =
      "usage: xabsl-run --ic FILE [--syms FILE] [--agent NAME] [--ticks N] [--seed S] [--hold H] [--summary]\n";
  std::string ic, syms, agent;
  long long ticks = 1000, seed = 1, hold = 1;
  bool summary = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](std::string& v) {
      if (i + 1 >= args.size()) return false;
      v = args[++i];
      return true;
    };
    std::string v;
    if (a == "--summary") summary = true;
    else if (a == "--help" || a == "-h") {
      out << usage;
      return 0;
    } else if (a == "--ic" && value(v)) ic = v;
    else if (a == "--syms" && value(v)) syms = v;
    else if (a == "--agent" && value(v)) agent = v;
    else if (a == "--ticks" && value(v) && parseInt(v, ticks) && ticks >= 0) {
    } else if (a == "--seed" && value(v) && parseInt(v, seed)) {
    } else if (a == "--hold" && value(v) && parseInt(v, hold) && hold >= 1) {
    } else {
      err << "xabsl-run: bad argument '" << a << "'\n" << usage;
      return 2;
    }
  }
  if (ic.empty()) {
    err << "xabsl-run: --ic is required\n" << usage;
    return 2;
  }
  if (syms.empty()) {
    std::size_t slash = ic.find_last_of('/');
    std::size_t dot = ic.find_last_of('.');
    syms = (dot != std::string::npos && (slash == std::string::npos || dot > slash) ? ic.substr(0, dot) : ic) + ".syms";
  }
  std::string icText, symsText;
  if (!readFile(ic, icText)) {
    err << "xabsl-run: cannot read " << ic << "\n";
    return 2;
  }
  if (!readFile(syms, symsText)) {
    err << "xabsl-run: cannot read " << syms << "\n";
    return 2;
  }
  SymbolTable table;
  std::string why;
  if (!table.parse(symsText, why)) {
    err << "xabsl-run: " << syms << ": " << why << "\n";
    return 2;
  }
  StreamErrors errors(err);
  Engine engine(&errors);
  RandomHost host(table, static_cast<std::uint64_t>(seed), static_cast<int>(hold));
  host.registerWith(engine);
  LoadOptions options;
  std::string digestText;
  if (readFile(ic + ".sha256", digestText)) {  // written by `xabsl compile`, sha256sum format
    options.expectedSha256 = digestText.substr(0, digestText.find_first_of(" \t\r\n"));
    if (options.expectedSha256.size() != 64) {
      err << "xabsl-run: " << ic << ".sha256 is not a SHA-256 digest file\n";
      return 2;
    }
  }
  auto t0 = std::chrono::steady_clock::now();
  LoadResult loaded = engine.load(icText, options);
  auto t1 = std::chrono::steady_clock::now();
  if (!loaded) {
    err << "xabsl-run: " << ic << " does not load\n";
    return 3;
  }
  if (!agent.empty() && !engine.selectAgent(agent)) {
    err << "xabsl-run: unknown agent '" << agent << "'; known agents:";
    for (int a = 0; a < engine.agentCount(); ++a) err << " " << engine.agentName(a);
    err << "\n";
    return 4;
  }
  if (!summary)
    out << "# xabsl-run ic=" << ic << " syms=" << syms << " agent=" << engine.selectedAgent()
        << " ticks=" << ticks << " seed=" << seed << " hold=" << hold << "\n";
  std::uint64_t checksum = 0xC0FFEE;
  const SummaryChecksum folder(engine, &host);  // names hashed and outputs sorted once, not per tick
  TeamMessage message;
  auto r0 = std::chrono::steady_clock::now();
  for (long long t = 0; t < ticks; ++t) {
    host.beginTick(t);
    engine.prepareIncomingMessages();
    engine.execute(static_cast<TimeMs>(33 * t));
    engine.generateOutgoingMessage(message);
    if (summary) checksum = folder.fold(engine, checksum);
    else out << traceLine(engine, t) << "\n";
  }
  auto r1 = std::chrono::steady_clock::now();
  if (summary) {
    double loadMs = std::chrono::duration<double, std::milli>(t1 - t0).count();
    double runS = std::chrono::duration<double>(r1 - r0).count();
    char buf[256];
    std::snprintf(buf, sizeof buf, "summary ticks=%lld seed=%lld load_ms=%.3f run_s=%.6f ticks_per_s=%.1f checksum=%016llx\n",
                  ticks, seed, loadMs, runS, runS > 0 ? static_cast<double>(ticks) / runS : 0.0,
                  static_cast<unsigned long long>(checksum));
    out << buf;
  }
  return engine.runtimeErrorCount() > 0 ? 5 : 0;
}

}  // namespace xabsl::trace
