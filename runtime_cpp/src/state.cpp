// Run-time state save/restore (Engine::saveState, Engine::restoreState).
//
// Blob layout, all integers little-endian:
//   [0, 8)       format tag "XABSLST" + version byte 1
//   [8, 16)      fingerprint of the loaded behavior (FNV-1a 64 of its names and counts)
//   [16, 24)     payload length L
//   [24, 24+L)   payload (the sections of saveState, in order)
//   [24+L, +8)   FNV-1a 64 of everything before it
// The checksum catches accidental damage; restore still validates every index,
// count and typed value, so a crafted blob cannot make the engine misbehave.
// Restore decodes into a Snapshot first and changes the engine only when the
// whole blob is valid.
#include <cstring>
#include <limits>
#include <string>
#include <utility>

#include "engine_impl.h"

namespace xabsl {

namespace {

constexpr char kTag[8] = {'X', 'A', 'B', 'S', 'L', 'S', 'T', 1};
constexpr std::size_t kHeader = 24;
constexpr std::size_t kTrailer = 8;
// Run-time counters above this are refused: they grow by one per tick, so a
// real blob never gets near it, and the engine's `+ 1` cannot overflow.
constexpr int kMaxCounter = 1 << 30;

std::uint64_t fnv1a(std::string_view s, std::uint64_t h = 0xcbf29ce484222325ULL) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

class Writer {
 public:
  void u8(std::uint8_t v) { s.push_back(static_cast<char>(v)); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void f64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    u64(bits);
  }
  void count(std::size_t n) { u32(static_cast<std::uint32_t>(n)); }
  void list(const std::vector<int>& v) {
    count(v.size());
    for (int x : v) i32(x);
  }
  std::string s;
};

/// Reads with a sticky failure flag: after a short read everything yields 0.
class Reader {
 public:
  explicit Reader(std::string_view s) : s_(s) {}
  bool ok() const { return ok_; }
  bool atEnd() const { return pos_ == s_.size(); }
  void fail() { ok_ = false; }

  std::uint8_t u8() {
    if (!need(1)) return 0;
    return static_cast<std::uint8_t>(s_[pos_++]);
  }
  std::uint32_t u32() {
    if (!need(4)) return 0;
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(s_[pos_++])) << (8 * i);
    return v;
  }
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  std::uint64_t u64() {
    if (!need(8)) return 0;
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(s_[pos_++])) << (8 * i);
    return v;
  }
  double f64() {
    std::uint64_t bits = u64();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  bool flag() {
    std::uint8_t v = u8();
    if (v > 1) ok_ = false;
    return v == 1;
  }
  /// A count of items that take at least `itemSize` bytes each: bounded by
  /// what is left, so a corrupt count cannot ask for a huge allocation.
  std::size_t count(std::size_t itemSize) {
    std::uint32_t n = u32();
    if (ok_ && n > (s_.size() - pos_) / itemSize) ok_ = false;
    return ok_ ? n : 0;
  }
  /// A count that must equal what the loaded behavior has.
  void expectCount(std::size_t n) {
    if (u32() != n) ok_ = false;
  }
  /// An index in [lo, n).
  int index(int n, int lo = 0) {
    std::int32_t v = i32();
    if (v < lo || v >= n) ok_ = false;
    return ok_ ? v : lo;
  }

 private:
  bool need(std::size_t n) {
    if (!ok_ || s_.size() - pos_ < n) ok_ = false;
    return ok_;
  }
  std::string_view s_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

/// What typed expressions produce: booleans 0/1, enumerated values integers.
bool fitsType(SymbolType t, double v) {
  switch (t) {
    case SymbolType::Decimal: return true;
    case SymbolType::Boolean: return v == 0 || v == 1;
    case SymbolType::Enumerated:
      return v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max() &&
             v == static_cast<double>(static_cast<int>(v));
  }
  return false;
}

/// The decoded run-time state; applied to the engine only when complete and valid.
struct Snapshot {
  struct Opt {
    int activeState;
    bool isActive, wasActive;
    TimeMs timeActivated, timeOfExecution;
  };
  struct St {
    TimeMs timeEntered, stateTime;
    bool conflict;
  };
  struct BB {
    bool isActive, wasActive;
    TimeMs timeActivated, timeOfExecution;
  };
  struct Out {
    bool wasSet;
    double lastValue, internalValue;
  };
  TimeMs now = 0;
  int selectedAgent = 0, agentPriority = 0, synchronizationTicks = 0;
  std::vector<Opt> options;
  std::vector<St> states;
  std::vector<BB> behaviors;
  std::vector<double> paramValues;
  std::vector<Out> outputs;
  std::vector<CoopState> coop;  // run-time fields only
  std::vector<std::uint8_t> modReported;
  std::vector<int> ranOptions, prevOptions, ranBehaviors, prevBehaviors, setOutputs;
  std::vector<RootAction> rootActions;
  std::vector<Instr> rootCode;
  ActivationGraph graph;
};

}  // namespace

// ------------------------------------------------------------------ fingerprint

namespace {

std::uint64_t fingerprint(const Engine::Impl& e) {
  std::string d;  // a canonical description; only its hash is kept
  auto num = [&](std::size_t n) { d += std::to_string(n) + ';'; };
  auto str = [&](const std::string& s) { d += s + ';'; };
  auto params = [&](const std::vector<ParameterInfo>& ps) {
    num(ps.size());
    for (const auto& p : ps) {
      str(p.name);
      num(static_cast<std::size_t>(p.type));
    }
  };
  d += "options;";
  num(e.options.size());
  for (const Option& o : e.options) {
    str(o.info.name);
    params(o.info.parameters);
    num(o.info.states.size());
    for (const auto& s : o.info.states) str(s.name);
  }
  d += "inputs;";
  num(e.inputs.size());
  for (const InputSymbol& s : e.inputs) {
    str(s.name);
    num(static_cast<std::size_t>(s.type));
    params(s.info.parameters);
  }
  d += "outputs;";
  num(e.outputs.size());
  for (const OutputSymbol& s : e.outputs) {
    str(s.info.name);
    num(static_cast<std::size_t>(s.type) + (s.info.internal ? 8 : 0));
  }
  d += "behaviors;";
  num(e.behaviors.size());
  for (const BasicBehavior& b : e.behaviors) {
    str(b.info.name);
    params(b.info.parameters);
  }
  d += "agents;";
  num(e.agents.size());
  for (const Agent& a : e.agents) {
    str(a.name);
    num(static_cast<std::size_t>(a.rootOption));
  }
  d += "sizes;";
  num(e.states.size());
  num(e.paramValues.size());
  num(e.coopStates.size());
  num(e.modReported.size());
  num(e.code.size());
  return fnv1a(d);
}

// A refused blob is the host's business (it passed the wrong or a damaged
// one), not the behavior's: it never sets errorsOccurred().
void stateError(Engine::Impl& e, const char* code, std::string message) {
  e.hostErrorsOccurred = true;
  Diagnostic d;
  d.origin = Diagnostic::Origin::Host;
  d.code = code;
  d.message = std::move(message);
  if (e.errors) e.errors->onError(d);
}

std::size_t rootValueCount(const Engine::Impl& e, ActionKind kind, int target) {
  if (kind == ActionKind::CallOption) return e.options[target].info.parameters.size();
  if (kind == ActionKind::CallBB) return e.behaviors[target].params.size();
  return 1;
}

SymbolType rootValueType(const Engine::Impl& e, ActionKind kind, int target, std::size_t i) {
  switch (kind) {
    case ActionKind::CallOption: return e.options[target].info.parameters[i].type;
    case ActionKind::CallBB: return e.behaviors[target].info.parameters[i].type;
    default: return e.outputs[target].type;
  }
}

// Every index of `list` in [0, n), each once, and exactly those whose `member` is set.
template <class F>
bool listMatches(const std::vector<int>& list, int n, F member) {
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(n), 0);
  for (int x : list) {
    if (x < 0 || x >= n || seen[x]) return false;
    seen[x] = 1;
  }
  for (int i = 0; i < n; ++i)
    if (static_cast<bool>(seen[i]) != member(i)) return false;
  return true;
}

}  // namespace

// ------------------------------------------------------------------ save

std::string Engine::saveState() const {
  const Impl& e = *impl_;
  if (!e.loaded) return {};
  Writer w;
  w.u32(e.now);
  w.i32(e.selectedAgent);
  w.i32(e.agentPriority);
  w.i32(e.synchronizationTicks);

  w.count(e.options.size());
  for (const Option& o : e.options) {
    w.i32(o.activeState - o.firstState);
    w.u8(0);  // active in this tick: nothing is, between ticks
    w.u8(e.ranInTick(o.activity));
    w.u32(o.timeActivated);
    w.u32(o.timeOfExecution);
  }
  w.count(e.states.size());
  for (const State& s : e.states) {
    w.u32(s.timeEntered);
    w.u32(s.stateTime);
    w.u8(s.conflict);
  }
  w.count(e.behaviors.size());
  for (const BasicBehavior& b : e.behaviors) {
    w.u8(0);
    w.u8(e.ranInTick(b.activity));
    w.u32(b.timeActivated);
    w.u32(b.timeOfExecution);
  }
  w.count(e.paramValues.size());
  for (double v : e.paramValues) w.f64(v);
  w.count(e.outputs.size());
  for (const OutputSymbol& s : e.outputs) {
    w.u8(e.wasSet(s));
    w.f64(s.lastValue);
    w.f64(s.internalValue);
  }
  w.count(e.coopStates.size());
  for (const CoopState& c : e.coopStates) {
    w.i32(c.executing);
    w.i32(c.entering);
    w.i32(c.inOption);
    w.i32(c.highestPriority);
    w.u8(c.enteringFlag);
    w.i32(c.enterCount);
  }
  w.count(e.modReported.size());
  for (std::uint8_t m : e.modReported) w.u8(m);
  // The lists of what runs in this tick (nothing, between ticks), what ran in the last one and
  // which outputs it set, in index order.
  auto listOf = [](const auto& items, auto&& flagged) {
    std::vector<int> l;
    for (std::size_t i = 0; i < items.size(); ++i)
      if (flagged(items[i])) l.push_back(static_cast<int>(i));
    return l;
  };
  const std::vector<int> none;
  w.list(none);
  w.list(listOf(e.options, [&](const Option& o) { return e.ranInTick(o.activity); }));
  w.list(none);
  w.list(listOf(e.behaviors, [&](const BasicBehavior& b) { return e.ranInTick(b.activity); }));
  w.list(listOf(e.outputs, [&](const OutputSymbol& o) { return e.wasSet(o); }));

  w.count(e.rootActions.size());
  for (const RootAction& r : e.rootActions) {
    w.u8(static_cast<std::uint8_t>(r.kind));
    w.i32(r.target);
    std::size_t n = rootValueCount(e, r.kind, r.target);
    w.count(n);
    for (std::size_t i = 0; i < n; ++i) w.f64(e.rootCode[r.code + i].k);
  }

  const ActivationGraph& g = e.graph;
  w.u32(g.now);
  w.count(g.nodes.size());
  for (const ActivationNode& n : g.nodes) {
    w.u8(static_cast<std::uint8_t>(n.kind));
    w.i32(n.index);
    w.i32(n.depth);
    w.i32(n.parent);
    w.u32(n.behaviorTime);
    w.i32(n.activeState);
    w.i32(n.previousState);
    w.u32(n.stateTime);
    w.i32(n.decisionLeaf);
    w.i32(n.decisionTarget);
    w.u8(n.transitioned);
    w.u32(n.firstValue);
    w.u32(n.valueCount);
  }
  w.count(g.values.size());
  for (double v : g.values) w.f64(v);

  Writer blob;
  blob.s.assign(kTag, sizeof kTag);
  blob.u64(fingerprint(e));
  blob.u64(w.s.size());
  blob.s += w.s;
  blob.u64(fnv1a(blob.s));
  return std::move(blob.s);
}

// ------------------------------------------------------------------ restore

bool Engine::restoreState(std::string_view blob) {
  Impl& e = *impl_;
  if (!e.loaded) {
    stateError(e, "not-loaded", "restoreState() called without a successfully loaded behavior");
    return false;
  }
  auto corrupt = [&](const std::string& why) {
    stateError(e, "state-corrupt", "run-time state refused: " + why);
    return false;
  };
  if (blob.size() < kHeader + kTrailer) return corrupt("the blob is truncated (" + std::to_string(blob.size()) + " bytes)");
  if (std::memcmp(blob.data(), kTag, sizeof kTag) != 0) return corrupt("it does not start with the state format tag");
  Reader header(blob.substr(sizeof kTag, kHeader - sizeof kTag));
  std::uint64_t print = header.u64();
  std::uint64_t length = header.u64();
  if (print != fingerprint(e)) {
    stateError(e, "state-mismatch",
               "run-time state refused: it was saved by an engine with another behavior or other registrations");
    return false;
  }
  if (length != blob.size() - kHeader - kTrailer) return corrupt("the blob is truncated or has trailing bytes");
  Reader trailer(blob.substr(blob.size() - kTrailer));
  if (trailer.u64() != fnv1a(blob.substr(0, blob.size() - kTrailer))) return corrupt("the checksum does not match");

  // Layout matches: decode and check every value against the loaded behavior.
  Reader r(blob.substr(kHeader, static_cast<std::size_t>(length)));
  Snapshot s;
  const int nOptions = static_cast<int>(e.options.size());
  const int nBehaviors = static_cast<int>(e.behaviors.size());
  const int nOutputs = static_cast<int>(e.outputs.size());
  s.now = r.u32();
  s.selectedAgent = r.index(static_cast<int>(e.agents.size()));
  s.agentPriority = r.i32();
  s.synchronizationTicks = r.i32();

  r.expectCount(e.options.size());
  for (int i = 0; r.ok() && i < nOptions; ++i) {
    Snapshot::Opt o;
    o.activeState = r.index(e.options[i].stateCount);
    o.isActive = r.flag();
    o.wasActive = r.flag();
    o.timeActivated = r.u32();
    o.timeOfExecution = r.u32();
    s.options.push_back(o);
  }
  r.expectCount(e.states.size());
  for (std::size_t i = 0; r.ok() && i < e.states.size(); ++i) {
    Snapshot::St st;
    st.timeEntered = r.u32();
    st.stateTime = r.u32();
    st.conflict = r.flag();
    s.states.push_back(st);
  }
  r.expectCount(e.behaviors.size());
  for (int i = 0; r.ok() && i < nBehaviors; ++i) {
    Snapshot::BB b;
    b.isActive = r.flag();
    b.wasActive = r.flag();
    b.timeActivated = r.u32();
    b.timeOfExecution = r.u32();
    s.behaviors.push_back(b);
  }
  r.expectCount(e.paramValues.size());
  for (std::size_t i = 0; r.ok() && i < e.paramValues.size(); ++i) s.paramValues.push_back(r.f64());
  for (int o = 0; r.ok() && o < nOptions; ++o) {
    const Option& op = e.options[o];
    for (int p = 0; p < op.paramCount; ++p)
      if (!fitsType(op.paramTypes[p], s.paramValues[op.firstParam + p])) r.fail();
  }
  r.expectCount(e.outputs.size());
  for (int i = 0; r.ok() && i < nOutputs; ++i) {
    Snapshot::Out out;
    out.wasSet = r.flag();
    out.lastValue = r.f64();
    out.internalValue = r.f64();
    const OutputSymbol& sym = e.outputs[i];
    if (!fitsType(sym.type, out.lastValue) ||
        (sym.kind == BindingKind::Internal && !fitsType(sym.type, out.internalValue)))
      r.fail();
    s.outputs.push_back(out);
  }
  r.expectCount(e.coopStates.size());
  for (std::size_t i = 0; r.ok() && i < e.coopStates.size(); ++i) {
    CoopState c;
    c.executing = r.i32();
    c.entering = r.i32();
    c.inOption = r.i32();
    c.highestPriority = r.i32();
    c.enteringFlag = r.flag();
    c.enterCount = r.i32();
    for (int v : {c.executing, c.entering, c.inOption, c.enterCount})
      if (v < 0 || v > kMaxCounter) r.fail();
    s.coop.push_back(c);
  }
  r.expectCount(e.modReported.size());
  for (std::size_t i = 0; r.ok() && i < e.modReported.size(); ++i) s.modReported.push_back(r.flag());
  for (auto* l : {&s.ranOptions, &s.prevOptions, &s.ranBehaviors, &s.prevBehaviors, &s.setOutputs}) {
    std::size_t n = r.count(4);
    for (std::size_t i = 0; i < n; ++i) l->push_back(r.i32());
  }
  if (!r.ok()) return corrupt("a value is out of range for the loaded behavior");
  // The lists repeat the flags (the format keeps both): they must agree. The "running in this
  // tick" flags are 0 in every blob saveState() writes (nothing runs between ticks), and are not
  // applied.
  if (!listMatches(s.ranOptions, nOptions, [&](int i) { return s.options[i].isActive; }) ||
      !listMatches(s.prevOptions, nOptions, [&](int i) { return s.options[i].wasActive; }) ||
      !listMatches(s.ranBehaviors, nBehaviors, [&](int i) { return s.behaviors[i].isActive; }) ||
      !listMatches(s.prevBehaviors, nBehaviors, [&](int i) { return s.behaviors[i].wasActive; }) ||
      !listMatches(s.setOutputs, nOutputs, [&](int i) { return s.outputs[i].wasSet; }))
    return corrupt("the activity lists do not match the activity flags");

  std::size_t roots = r.count(9);
  for (std::size_t i = 0; r.ok() && i < roots; ++i) {
    std::uint8_t kind = r.u8();
    if (kind > static_cast<std::uint8_t>(ActionKind::CallBB)) {
      r.fail();
      break;
    }
    RootAction ra;
    ra.kind = static_cast<ActionKind>(kind);
    int limit = ra.kind == ActionKind::CallOption ? nOptions : ra.kind == ActionKind::CallBB ? nBehaviors : nOutputs;
    ra.target = r.index(limit);
    if (!r.ok()) break;
    if (ra.kind == ActionKind::AssignD || ra.kind == ActionKind::AssignB || ra.kind == ActionKind::AssignE) {
      SymbolType want = ra.kind == ActionKind::AssignD   ? SymbolType::Decimal
                        : ra.kind == ActionKind::AssignB ? SymbolType::Boolean
                                                         : SymbolType::Enumerated;
      if (e.outputs[ra.target].type != want) r.fail();
    }
    std::size_t n = rootValueCount(e, ra.kind, ra.target);
    r.expectCount(n);
    ra.code = static_cast<std::uint32_t>(s.rootCode.size());
    for (std::size_t j = 0; r.ok() && j < n; ++j) {
      Instr in;
      in.op = Op::PushConst;
      in.k = r.f64();
      if (!fitsType(rootValueType(e, ra.kind, ra.target, j), in.k)) r.fail();
      s.rootCode.push_back(in);
    }
    s.rootCode.emplace_back();  // Op::End
    s.rootActions.push_back(ra);
  }

  s.graph.now = r.u32();
  std::size_t nodes = r.count(46);  // bytes per node as written by saveState
  for (std::size_t i = 0; r.ok() && i < nodes; ++i) {
    ActivationNode n;
    std::uint8_t kind = r.u8();
    if (kind > static_cast<std::uint8_t>(ActivationNode::Kind::BasicBehavior)) r.fail();
    n.kind = static_cast<ActivationNode::Kind>(kind);
    bool opt = n.kind == ActivationNode::Kind::Option;
    n.index = r.index(opt ? nOptions : nBehaviors);
    n.depth = r.i32();
    n.parent = r.index(static_cast<int>(i), -1);
    n.behaviorTime = r.u32();
    int states = opt && r.ok() ? e.options[n.index].stateCount : 0;
    n.activeState = opt ? r.index(states) : r.index(0, -1);
    n.previousState = opt ? r.index(states) : r.index(0, -1);
    n.stateTime = r.u32();
    n.decisionLeaf = r.i32();
    n.decisionTarget = opt ? r.index(states) : r.index(0, -1);
    n.transitioned = r.flag();
    n.firstValue = r.u32();
    n.valueCount = r.u32();
    if (!r.ok()) break;
    // Pre-order: a child follows its parent, one level deeper; only options have children.
    if (n.parent >= 0 ? s.graph.nodes[n.parent].kind != ActivationNode::Kind::Option ||
                            n.depth != s.graph.nodes[n.parent].depth + 1
                      : n.depth != 0)
      r.fail();
    if (n.decisionLeaf < -1) r.fail();
    std::size_t params = opt ? e.options[n.index].info.parameters.size() : e.behaviors[n.index].params.size();
    if (n.valueCount != params) r.fail();
    s.graph.nodes.push_back(n);
  }
  std::size_t values = r.count(8);
  for (std::size_t i = 0; i < values; ++i) s.graph.values.push_back(r.f64());
  for (const ActivationNode& n : s.graph.nodes) {
    if (!r.ok()) break;
    if (n.firstValue > values || n.valueCount > values - n.firstValue) {
      r.fail();
      break;
    }
    const auto& ps = n.kind == ActivationNode::Kind::Option ? e.options[n.index].info.parameters
                                                            : e.behaviors[n.index].info.parameters;
    for (std::uint32_t j = 0; j < n.valueCount; ++j)
      if (!fitsType(ps[j].type, s.graph.values[n.firstValue + j])) r.fail();
  }
  if (!r.ok() || !r.atEnd()) return corrupt("a value is out of range for the loaded behavior");

  // ---- commit (nothing below can fail)
  e.now = s.now;
  e.selectedAgent = s.selectedAgent;
  e.agentPriority = s.agentPriority;
  e.synchronizationTicks = s.synchronizationTicks;
  for (int i = 0; i < nOptions; ++i) {
    Option& o = e.options[i];
    const Snapshot::Opt& so = s.options[i];
    o.activeState = o.firstState + so.activeState;
    e.setRanInLastTick(o.activity, so.wasActive);
    o.timeActivated = so.timeActivated;
    o.timeOfExecution = so.timeOfExecution;
  }
  for (std::size_t i = 0; i < e.states.size(); ++i) {
    e.states[i].timeEntered = s.states[i].timeEntered;
    e.states[i].stateTime = s.states[i].stateTime;
    e.states[i].conflict = s.states[i].conflict;
  }
  for (int i = 0; i < nBehaviors; ++i) {
    BasicBehavior& b = e.behaviors[i];
    e.setRanInLastTick(b.activity, s.behaviors[i].wasActive);
    b.timeActivated = s.behaviors[i].timeActivated;
    b.timeOfExecution = s.behaviors[i].timeOfExecution;
  }
  e.paramValues = s.paramValues;
  for (int i = 0; i < nOutputs; ++i) {
    OutputSymbol& o = e.outputs[i];
    e.setWasSet(o, s.outputs[i].wasSet);
    o.lastValue = s.outputs[i].lastValue;
    if (o.kind == BindingKind::Internal) o.internalValue = s.outputs[i].internalValue;
  }
  for (std::size_t i = 0; i < e.coopStates.size(); ++i) {
    CoopState& c = e.coopStates[i];
    const CoopState& sc = s.coop[i];
    c.executing = sc.executing;
    c.entering = sc.entering;
    c.inOption = sc.inOption;
    c.highestPriority = sc.highestPriority;
    c.enteringFlag = sc.enteringFlag;
    c.enterCount = sc.enterCount;
  }
  e.modReported = s.modReported;
  // Element-wise assignment keeps (or grows) capacity; reserveActivationCapacity
  // below restores every reservation execute() relies on.
  e.rootActions = std::move(s.rootActions);
  e.rootCode = std::move(s.rootCode);
  e.graph.now = s.graph.now;
  e.graph.nodes.assign(s.graph.nodes.begin(), s.graph.nodes.end());
  e.graph.values.assign(s.graph.values.begin(), s.graph.values.end());
  e.sp = 0;
  e.reserveActivationCapacity();
  return true;
}

int Engine::adoptState(const Engine& from) {
  Impl& e = *impl_;
  const Impl& f = *from.impl_;
  if (!e.loaded || !f.loaded) {
    stateError(e, "not-loaded", "adoptState() needs two engines with a successfully loaded behavior");
    return -1;
  }
  // As after reset(): nothing ran, every option starts in its initial state.
  e.clearActivity();
  e.now = f.now;
  auto byName = [](const auto& items, std::string_view name) {
    for (std::size_t i = 0; i < items.size(); ++i)
      if (items[i].info.name == name) return static_cast<int>(i);
    return -1;
  };
  int carried = 0;
  for (const Option& old : f.options) {
    if (!f.ranInTick(old.activity)) continue;
    int eo = byName(e.options, old.info.name);
    if (eo < 0) continue;
    Option& o = e.options[eo];
    const std::string& stateName = old.info.states[old.activeState - old.firstState].name;
    int s = -1;
    for (int k = 0; k < o.stateCount; ++k)
      if (o.info.states[k].name == stateName) s = k;
    if (s < 0) continue;   // its state is gone: the option starts afresh
    o.activeState = o.firstState + s;
    e.setRanInLastTick(o.activity, true);
    o.timeActivated = old.timeActivated;
    o.timeOfExecution = old.timeOfExecution;
    const State& oldState = f.states[old.activeState];
    State& state = e.states[o.activeState];
    state.timeEntered = oldState.timeEntered;
    state.stateTime = oldState.stateTime;
    state.conflict = oldState.conflict;
    ++carried;
  }
  for (const BasicBehavior& old : f.behaviors) {
    if (!f.ranInTick(old.activity)) continue;
    int eb = byName(e.behaviors, old.info.name);
    if (eb < 0) continue;
    BasicBehavior& b = e.behaviors[eb];
    e.setRanInLastTick(b.activity, true);
    b.timeActivated = old.timeActivated;
    b.timeOfExecution = old.timeOfExecution;
  }
  for (std::size_t i = 0; i < e.outputs.size(); ++i) {
    OutputSymbol& out = e.outputs[i];
    bool set = false;
    for (const OutputSymbol& old : f.outputs) {
      if (old.info.name != out.info.name || old.type != out.type) continue;
      out.internalValue = old.internalValue;
      out.lastValue = old.lastValue;
      set = f.wasSet(old);
    }
    e.setWasSet(out, set);
  }
  return carried;
}

}  // namespace xabsl
