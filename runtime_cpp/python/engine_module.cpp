// nanobind module xabsl.runtime._engine: the C++ engine for Python.
//
// Symbols are bound to engine-owned storage: Python writes input values into
// the storage before a tick (set_input) and reads outputs after it, so the
// engine never calls into Python to read a plain symbol. Input *functions*
// (symbols with parameters) and basic behaviors are Python callables, called
// when the behavior evaluates / executes them. A Python exception raised by a
// callback is kept and re-raised when execute() returns.
//
// For hosts that run many engines per frame there is a second, call-free path:
// array-bound symbols are elements of two contiguous float64 arrays (inputs,
// outputs) that Python sees as numpy views; input functions may be native
// kernels computed here, and basic behaviors may just report into the output
// array. execute_all() then runs a whole team with one Python call.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <unordered_map>

#include "xabsl/engine.h"
#include "xabsl/trace.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace {

using xabsl::SymbolType;

struct Slot {
  double d = 0;
  bool b = false;
  int i = 0;
};

struct Collect : xabsl::ErrorHandler {
  std::vector<xabsl::Diagnostic> errors, messages;
  void onError(const xabsl::Diagnostic& d) override { errors.push_back(d); }
  void onMessage(const xabsl::Diagnostic& d) override { messages.push_back(d); }
};

nb::dict diagnosticDict(const xabsl::Diagnostic& d) {
  nb::dict r;
  r["severity"] = d.severity == xabsl::Diagnostic::Severity::Error ? "error" : "message";
  r["origin"] = d.origin == xabsl::Diagnostic::Origin::Host ? "host" : "behavior";
  r["code"] = d.code;
  r["message"] = d.message;
  r["line"] = d.line;
  r["column"] = d.column;
  r["context"] = d.context;
  r["text"] = d.toString();
  return r;
}

class PyEngine;

/// int(value) without undefined behavior: NaN gives 0, values beyond the int range saturate.
int toInt(double v) {
  if (!(v == v)) return 0;
  if (v <= static_cast<double>(std::numeric_limits<int>::min())) return std::numeric_limits<int>::min();
  if (v >= static_cast<double>(std::numeric_limits<int>::max())) return std::numeric_limits<int>::max();
  return static_cast<int>(v);
}

double slotValue(const Slot& s, SymbolType t) {
  return t == SymbolType::Decimal ? s.d : t == SymbolType::Boolean ? (s.b ? 1.0 : 0.0) : s.i;
}

/// An array-bound input or output symbol. It is registered with the engine
/// only when the arrays are frozen (their final size is known), because the
/// engine keeps pointers to the elements.
struct ArraySymbol {
  std::string name;
  SymbolType type;
  std::string enumeration;
  int index;
  bool output;
};

// Getters and setters of boolean / enumerated array symbols; the context is the element.
bool arrayBool(void* c) { return *static_cast<const double*>(c) != 0; }
int arrayInt(void* c) { return toInt(*static_cast<const double*>(c)); }
void arraySetBool(void* c, bool v) { *static_cast<double*>(c) = v ? 1 : 0; }
void arraySetInt(void* c, int v) { *static_cast<double*>(c) = v; }

// ---- native kernels: input functions computed without calling Python

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;  // as Python's math.degrees
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;  // as Python's math.radians

/// An angle in degrees mapped to (-180, 180].
double normalizeDeg(double a) {
  double r = std::fmod(a, 360.0);
  if (r > 180) r -= 360;
  else if (r <= -180) r += 360;
  return r;
}

struct NativeFunction;
using Kernel = double (*)(const NativeFunction&);

struct NativeFunction {
  Kernel kernel = nullptr;
  SymbolType type = SymbolType::Decimal;
  std::vector<SymbolType> paramTypes;
  std::vector<Slot> slots;  // sized once; the engine holds pointers into it
  const std::vector<double>* inputs = nullptr;  // the owner's input array (final size after freezing)
  int x = 0, y = 0, heading = 0;  // robot pose elements of the input array (field_* kernels)

  double arg(int i) const { return slotValue(slots[i], paramTypes[i]); }
  double dx() const { return arg(0) - (*inputs)[x]; }
  double dy() const { return arg(1) - (*inputs)[y]; }
};

struct KernelInfo {
  const char* name;
  int params;
  bool pose;  // reads the robot pose from the input array
  Kernel fn;
};

// Python's min/max argument order: the first argument wins ties (and NaN comparisons).
const KernelInfo kKernels[] = {
    {"abs", 1, false, [](const NativeFunction& f) { return std::fabs(f.arg(0)); }},
    {"min", 2, false, [](const NativeFunction& f) { return f.arg(1) < f.arg(0) ? f.arg(1) : f.arg(0); }},
    {"max", 2, false, [](const NativeFunction& f) { return f.arg(1) > f.arg(0) ? f.arg(1) : f.arg(0); }},
    {"clip", 3, false,
     [](const NativeFunction& f) {
       double v = f.arg(0), lo = f.arg(1), hi = f.arg(2);
       double m = v < hi ? v : hi;  // max(lo, min(hi, v)): lo wins when lo > hi
       return m > lo ? m : lo;
     }},
    {"distance", 4, false, [](const NativeFunction& f) { return std::hypot(f.arg(2) - f.arg(0), f.arg(3) - f.arg(1)); }},
    {"normalize_deg", 1, false, [](const NativeFunction& f) { return normalizeDeg(f.arg(0)); }},
    {"field_angle_to", 2, true,
     [](const NativeFunction& f) {
       return normalizeDeg(std::atan2(f.dy(), f.dx()) * kRadToDeg - (*f.inputs)[f.heading]);
     }},
    {"field_direction_to", 2, true,
     [](const NativeFunction& f) { return normalizeDeg(std::atan2(f.dy(), f.dx()) * kRadToDeg); }},
    {"field_distance_to", 2, true, [](const NativeFunction& f) { return std::hypot(f.dx(), f.dy()); }},
    {"field_to_robot_x", 2, true,
     [](const NativeFunction& f) {
       double h = (*f.inputs)[f.heading] * kDegToRad;
       return f.dx() * std::cos(h) + f.dy() * std::sin(h);
     }},
    {"field_to_robot_y", 2, true,
     [](const NativeFunction& f) {
       double h = (*f.inputs)[f.heading] * kDegToRad;
       return -f.dx() * std::sin(h) + f.dy() * std::cos(h);
     }},
};

/// A basic behavior that reports into the output array instead of calling Python.
struct ArrayBehavior {
  std::vector<double>* outputs = nullptr;
  int flag = 0, first = 0;
  std::vector<SymbolType> paramTypes;
  std::vector<Slot> slots;

  static void execute(void* c) {
    auto* b = static_cast<ArrayBehavior*>(c);
    double* out = b->outputs->data();
    out[b->flag] = 1;
    for (std::size_t i = 0; i < b->slots.size(); ++i) out[b->first + i] = slotValue(b->slots[i], b->paramTypes[i]);
  }
};

// ---- the binding's state blob: its own storage around the engine's blob

constexpr char kPyStateTag[8] = {'X', 'A', 'B', 'S', 'L', 'P', 'Y', 1};
constexpr std::size_t kSlotBytes = 13;  // f64 d, u8 b, i32 i

/// A Python callable behind an engine callback, with its parameter slots.
struct PyCallback {
  PyEngine* owner = nullptr;
  nb::object fn;
  SymbolType type = SymbolType::Decimal;
  std::vector<std::pair<std::string, SymbolType>> params;
  std::vector<Slot> slots;  // sized once; the engine holds pointers into it
};

class PyEngine {
 public:
  PyEngine() : engine_(std::make_unique<xabsl::Engine>(&errors_)) {}

  // ---- registration with engine-owned storage
  void enumeration(const std::string& name, const std::vector<std::pair<std::string, int>>& elements) {
    for (const auto& [el, v] : elements) engine_->registerEnumElement(name, el, v);
  }
  bool addInput(const std::string& name, SymbolType t, const std::string& en) {
    Slot* s = slot("in", name, t);
    switch (t) {
      case SymbolType::Decimal: return engine_->registerDecimalInputSymbol(name, &s->d);
      case SymbolType::Boolean: return engine_->registerBooleanInputSymbol(name, &s->b);
      case SymbolType::Enumerated: return engine_->registerEnumeratedInputSymbol(name, en, &s->i);
    }
    return false;
  }
  bool addOutput(const std::string& name, SymbolType t, const std::string& en) {
    Slot* s = slot("out", name, t);
    switch (t) {
      case SymbolType::Decimal: return engine_->registerDecimalOutputSymbol(name, &s->d);
      case SymbolType::Boolean: return engine_->registerBooleanOutputSymbol(name, &s->b);
      case SymbolType::Enumerated: return engine_->registerEnumeratedOutputSymbol(name, en, &s->i);
    }
    return false;
  }
  bool addInputFunction(const std::string& name, SymbolType t, const std::string& en, nb::callable fn,
                        const std::vector<std::pair<std::string, SymbolType>>& params,
                        const std::vector<std::string>& paramEnums) {
    PyCallback* cb = callback(fn, t, params);
    bool ok;
    switch (t) {
      case SymbolType::Decimal:
        ok = engine_->registerDecimalInputSymbol(name, [](void* c) { return callAs<double>(c); }, cb);
        break;
      case SymbolType::Boolean:
        ok = engine_->registerBooleanInputSymbol(name, [](void* c) { return callAs<bool>(c); }, cb);
        break;
      default:
        ok = engine_->registerEnumeratedInputSymbol(name, en, [](void* c) { return callAs<int>(c); }, cb);
    }
    return ok && bindParams(name, params, paramEnums, cb->slots, false);
  }
  bool addBasicBehavior(const std::string& name, nb::object fn,
                        const std::vector<std::pair<std::string, SymbolType>>& params,
                        const std::vector<std::string>& paramEnums) {
    PyCallback* cb = callback(fn, SymbolType::Decimal, params);
    bool ok = engine_->registerBasicBehavior(name, [](void* c) {
      auto* p = static_cast<PyCallback*>(c);
      if (!p->fn.is_none()) call(c);
    }, cb);
    return ok && bindParams(name, params, paramEnums, cb->slots, true);
  }
  // ---- array-bound symbols (see the module comment)
  int addArraySymbol(const std::string& name, SymbolType t, const std::string& en, bool output) {
    if (frozen_) {
      refuseFrozen(output ? "output" : "input", name);
      return -1;
    }
    int k = output ? nOut_++ : nIn_++;
    arraySymbols_.push_back({name, t, en, k, output});
    return k;
  }
  bool addNativeFunction(const std::string& name, SymbolType t, const std::string& en, const std::string& kernel,
                         const std::vector<std::pair<std::string, SymbolType>>& params,
                         const std::vector<std::string>& paramEnums, const std::vector<int>& args) {
    const KernelInfo* k = nullptr;
    for (const auto& info : kKernels)
      if (kernel == info.name) k = &info;
    if (!k) {
      std::string known;
      for (const auto& info : kKernels) known += std::string(known.empty() ? "" : ", ") + info.name;
      bindingError("unknown-kernel", "native function '" + name + "': unknown kernel '" + kernel + "' (known: " + known + ")");
      return false;
    }
    if (static_cast<int>(params.size()) != k->params) {
      bindingError("kernel-arity", "native function '" + name + "': kernel '" + kernel + "' takes " +
                                       std::to_string(k->params) + " parameters, " + std::to_string(params.size()) + " given");
      return false;
    }
    std::size_t wantArgs = k->pose ? 3 : 0;
    bool argsOk = args.size() == wantArgs;
    for (int a : args) argsOk = argsOk && a >= 0 && a < nIn_;
    if (!argsOk) {
      bindingError("kernel-args", "native function '" + name + "': kernel '" + kernel + "' needs " +
                                      (k->pose ? "args = [robot x, robot y, robot heading] as indices of registered array inputs"
                                               : "no args"));
      return false;
    }
    auto f = std::make_unique<NativeFunction>();
    f->kernel = k->fn;
    f->type = t;
    f->inputs = &in_;
    if (k->pose) {
      f->x = args[0];
      f->y = args[1];
      f->heading = args[2];
    }
    for (const auto& p : params) f->paramTypes.push_back(p.second);
    f->slots.resize(params.size());
    NativeFunction* c = f.get();
    natives_.push_back(std::move(f));
    bool ok;
    switch (t) {
      case SymbolType::Decimal:
        ok = engine_->registerDecimalInputSymbol(name, [](void* c) { auto* f = static_cast<NativeFunction*>(c); return f->kernel(*f); }, c);
        break;
      case SymbolType::Boolean:
        ok = engine_->registerBooleanInputSymbol(name, [](void* c) { auto* f = static_cast<NativeFunction*>(c); return f->kernel(*f) != 0; }, c);
        break;
      default:
        ok = engine_->registerEnumeratedInputSymbol(name, en, [](void* c) { auto* f = static_cast<NativeFunction*>(c); return toInt(f->kernel(*f)); }, c);
    }
    return ok && bindParams(name, params, paramEnums, c->slots, false);
  }
  nb::tuple addArrayBasicBehavior(const std::string& name, const std::vector<std::pair<std::string, SymbolType>>& params,
                                  const std::vector<std::string>& paramEnums) {
    if (frozen_) {
      refuseFrozen("behavior", name);
      return nb::make_tuple(-1, std::vector<int>{});
    }
    auto b = std::make_unique<ArrayBehavior>();
    b->outputs = &out_;
    b->flag = nOut_++;
    b->first = nOut_;
    nOut_ += static_cast<int>(params.size());
    for (const auto& p : params) b->paramTypes.push_back(p.second);
    b->slots.resize(params.size());
    ArrayBehavior* c = b.get();
    behaviors_.push_back(std::move(b));
    flags_.push_back(c->flag);
    std::vector<int> indices;
    for (std::size_t i = 0; i < params.size(); ++i) indices.push_back(c->first + static_cast<int>(i));
    if (engine_->registerBasicBehavior(name, &ArrayBehavior::execute, c))
      bindParams(name, params, paramEnums, c->slots, true);
    return nb::make_tuple(c->flag, indices);
  }

  /// Fixes the arrays' size and registers the array symbols (once; before
  /// load() or the first use of a view, whichever comes first).
  void freeze() {
    if (frozen_) return;
    frozen_ = true;
    // Capacity at least 1, so a view of an empty array still has a valid data pointer.
    in_.reserve(std::max(1, nIn_));
    out_.reserve(std::max(1, nOut_));
    in_.assign(static_cast<std::size_t>(nIn_), 0.0);
    out_.assign(static_cast<std::size_t>(nOut_), 0.0);
    for (const ArraySymbol& a : arraySymbols_) {
      double* p = (a.output ? out_ : in_).data() + a.index;
      if (a.output) {
        switch (a.type) {
          case SymbolType::Decimal: engine_->registerDecimalOutputSymbol(a.name, p); break;
          case SymbolType::Boolean: engine_->registerBooleanOutputSymbol(a.name, &arraySetBool, &arrayBool, p); break;
          case SymbolType::Enumerated:
            engine_->registerEnumeratedOutputSymbol(a.name, a.enumeration, &arraySetInt, &arrayInt, p);
            break;
        }
      } else {
        switch (a.type) {
          case SymbolType::Decimal: engine_->registerDecimalInputSymbol(a.name, p); break;
          case SymbolType::Boolean: engine_->registerBooleanInputSymbol(a.name, &arrayBool, p); break;
          case SymbolType::Enumerated: engine_->registerEnumeratedInputSymbol(a.name, a.enumeration, &arrayInt, p); break;
        }
      }
    }
  }
  nb::object inputArray() { return view(in_); }
  nb::object outputArray() { return view(out_); }
  std::vector<double>& inputs() { return in_; }
  std::vector<double>& outputsArray() { return out_; }

  /// Registers the pseudo-random input model of trace-format.md from a .syms text.
  void useRandomHost(const std::string& syms, std::uint64_t seed, int hold) {
    xabsl::trace::SymbolTable table;
    std::string err;
    if (!table.parse(syms, err)) throw nb::value_error(("symbol table: " + err).c_str());
    host_ = std::make_unique<xabsl::trace::RandomHost>(table, seed, hold);
    host_->registerWith(*engine_);
  }
  void beginTick(std::int64_t t) {
    if (host_) host_->beginTick(t);
  }

  // ---- storage access
  void setInput(const std::string& name, SymbolType t, nb::handle v) {
    Slot* s = find("in", name, t);
    if (t == SymbolType::Decimal) s->d = nb::cast<double>(v);
    else if (t == SymbolType::Boolean) s->b = nb::cast<bool>(v);
    else s->i = nb::cast<int>(v);
  }
  nb::object getInput(const std::string& name, SymbolType t) { return value(find("in", name, t), t); }

  // ---- loading and running
  nb::tuple load(const std::string& ic, const std::vector<std::string>& agents, const std::string& sha256) {
    freeze();
    loadAttempted_ = true;
    xabsl::LoadOptions options;
    options.agents = agents;
    options.expectedSha256 = sha256;
    xabsl::LoadResult r = engine_->load(ic, options);
    nb::list diags;
    for (const auto& d : r.diagnostics) diags.append(diagnosticDict(d));
    return nb::make_tuple(r.ok, diags);
  }
  void execute(xabsl::TimeMs now) {
    tick(now);
    raisePending();
  }
  /// A tick without re-raising (execute_all copies the outputs first).
  void tick(xabsl::TimeMs now) {
    // Array basic behaviors report only this tick's calls (before freeze() there is no array yet).
    if (frozen_)
      for (int f : flags_) out_[f] = 0;
    engine_->execute(now);
  }
  nb::list takeDiagnostics() {
    nb::list l;
    for (const auto& d : errors_.errors) l.append(diagnosticDict(d));
    for (const auto& d : errors_.messages) l.append(diagnosticDict(d));
    errors_.errors.clear();
    errors_.messages.clear();
    return l;
  }

  /// The last tick's activation tree as a list of dicts in pre-order.
  nb::list activationTree() const {
    nb::list out;
    const auto& g = engine_->activationGraph();
    for (const auto& n : g.nodes) {
      nb::dict d;
      bool opt = n.kind == xabsl::ActivationNode::Kind::Option;
      d["kind"] = opt ? "option" : "basic_behavior";
      d["index"] = n.index;
      d["depth"] = n.depth;
      d["parent"] = n.parent;
      d["time"] = n.behaviorTime;
      d["time_ns"] = n.timeNs;
      const auto& params = opt ? engine_->optionInfo(n.index).parameters : engine_->basicBehaviorInfo(n.index).parameters;
      d["name"] = opt ? engine_->optionInfo(n.index).name : engine_->basicBehaviorInfo(n.index).name;
      nb::list values;
      for (std::uint32_t i = 0; i < n.valueCount; ++i) values.append(typed(params[i].type, g.values[n.firstValue + i]));
      d["values"] = values;
      if (opt) {
        const auto& o = engine_->optionInfo(n.index);
        d["state"] = o.states[n.activeState].name;
        d["state_index"] = n.activeState;
        d["previous_state"] = o.states[n.previousState].name;
        d["state_time"] = n.stateTime;
        d["decision_leaf"] = n.decisionLeaf;
        d["decision_target"] = o.states[n.decisionTarget].name;
        d["transitioned"] = n.transitioned;
      }
      out.append(d);
    }
    return out;
  }
  nb::list outputs() const {
    nb::list out;
    for (int s = 0; s < engine_->outputSymbolCount(); ++s) {
      const auto& info = engine_->outputSymbolInfo(s);
      out.append(nb::make_tuple(info.name, info.type, info.enumeration, typed(info.type, engine_->outputSymbolValue(s)),
                                info.internal));
    }
    return out;
  }
  /// Typed value of output symbol `s` (an index of outputs()).
  nb::object outputValue(int s) const {
    if (s < 0 || s >= engine_->outputSymbolCount()) throw nb::index_error("no such output symbol index");
    return typed(engine_->outputSymbolInfo(s).type, engine_->outputSymbolValue(s));
  }
  /// [option index, active state index] of every option node of the last tick, in pre-order.
  nb::ndarray<nb::numpy, std::int32_t, nb::shape<-1, 2>> activeStates() const {
    const auto& g = engine_->activationGraph();
    std::size_t k = 0;
    for (const auto& n : g.nodes) k += n.kind == xabsl::ActivationNode::Kind::Option;
    auto* data = new std::int32_t[2 * k + 2];  // +2: never a zero-size allocation
    std::size_t i = 0;
    for (const auto& n : g.nodes)
      if (n.kind == xabsl::ActivationNode::Kind::Option) {
        data[i++] = n.index;
        data[i++] = n.activeState;
      }
    nb::capsule owner(data, [](void* p) noexcept { delete[] static_cast<std::int32_t*>(p); });
    return nb::ndarray<nb::numpy, std::int32_t, nb::shape<-1, 2>>(data, {k, 2}, owner);
  }
  std::vector<std::string> optionNames() const {
    std::vector<std::string> names;
    for (int o = 0; o < engine_->optionCount(); ++o) names.push_back(engine_->optionInfo(o).name);
    return names;
  }
  std::vector<std::string> stateNames(int o) const {
    if (o < 0 || o >= engine_->optionCount()) throw nb::index_error("no such option index");
    std::vector<std::string> names;
    for (const auto& s : engine_->optionInfo(o).states) names.push_back(s.name);
    return names;
  }

  /// The engine's blob behind the binding's own storage (set_input / plain outputs).
  nb::bytes saveState() const {
    std::string core = engine_->saveState();
    if (core.empty()) return nb::bytes("", 0);
    std::string s(kPyStateTag, sizeof kPyStateTag);
    auto put = [&](std::uint64_t v, int bytes) {
      for (int i = 0; i < bytes; ++i) s.push_back(static_cast<char>(v >> (8 * i)));
    };
    put(storage_.size(), 4);
    for (const Slot& slot : storage_) {
      std::uint64_t bits;
      std::memcpy(&bits, &slot.d, sizeof bits);
      put(bits, 8);
      put(slot.b ? 1 : 0, 1);
      put(static_cast<std::uint32_t>(slot.i), 4);
    }
    s += core;
    return nb::bytes(s.data(), s.size());
  }
  bool restoreState(nb::bytes data) {
    std::string_view s(data.c_str(), data.size());
    auto get = [&](std::size_t at, int bytes) {
      std::uint64_t v = 0;
      for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(s[at + i])) << (8 * i);
      return v;
    };
    if (s.size() < sizeof kPyStateTag + 4 || std::memcmp(s.data(), kPyStateTag, sizeof kPyStateTag) != 0) {
      bindingError("state-corrupt", "run-time state refused: not a state blob of xabsl.runtime.Engine.save_state()");
      return false;
    }
    std::size_t n = get(sizeof kPyStateTag, 4);
    std::size_t body = sizeof kPyStateTag + 4;
    if (n != storage_.size()) {
      bindingError("state-mismatch", "run-time state refused: it was saved by an engine with other symbol registrations");
      return false;
    }
    if ((s.size() - body) / kSlotBytes < n) {
      bindingError("state-corrupt", "run-time state refused: the blob is truncated");
      return false;
    }
    if (!engine_->restoreState(s.substr(body + n * kSlotBytes))) return false;
    std::size_t at = body;
    for (Slot& slot : storage_) {
      std::uint64_t bits = get(at, 8);
      std::memcpy(&slot.d, &bits, sizeof bits);
      slot.b = s[at + 8] != 0;
      slot.i = static_cast<int>(static_cast<std::uint32_t>(get(at + 9, 4)));
      at += kSlotBytes;
    }
    return true;
  }

  int adoptState(const PyEngine& from) { return engine_->adoptState(*from.engine_); }

  nb::dict optionInfo(int o) const {
    const auto& info = engine_->optionInfo(o);
    nb::dict d;
    d["name"] = info.name;
    d["parameters"] = params(info.parameters);
    nb::list states;
    for (const auto& s : info.states) states.append(nb::make_tuple(s.name, s.target, static_cast<int>(s.coop), s.coopNumber));
    d["states"] = states;
    d["initial_state"] = info.initialState;
    return d;
  }
  nb::dict basicBehaviorInfo(int b) const {
    const auto& info = engine_->basicBehaviorInfo(b);
    nb::dict d;
    d["name"] = info.name;
    d["parameters"] = params(info.parameters);
    return d;
  }
  nb::object elementName(int e, int v) const {
    std::string_view n = engine_->enumerationElementName(e, v);
    if (n.empty()) return nb::none();
    return nb::str(n.data(), n.size());
  }
  std::vector<std::string> agents() const {
    std::vector<std::string> a;
    for (int i = 0; i < engine_->agentCount(); ++i) a.push_back(engine_->agentName(i));
    return a;
  }
  xabsl::Engine& engine() { return *engine_; }
  std::string traceLine(std::int64_t tick) const { return xabsl::trace::traceLine(*engine_, tick); }

  void keep(nb::python_error&& e) {
    if (!pending_) pending_.emplace(std::move(e));
  }
  /// Re-raises the exception a callback raised during the last tick, if any.
  void raisePending() {
    if (pending_) {
      nb::python_error e = std::move(*pending_);
      pending_.reset();
      e.restore();
      throw nb::python_error();
    }
  }

  // Garbage-collector support: callbacks may refer back to the engine.
  static int traverse(PyObject* self, visitproc visit, void* arg) {
    Py_VISIT(Py_TYPE(self));
    if (!nb::inst_ready(self)) return 0;
    PyEngine* e = nb::inst_ptr<PyEngine>(self);
    for (const auto& cb : e->callbacks_) Py_VISIT(cb->fn.ptr());
    return 0;
  }
  static int clear(PyObject* self) {
    PyEngine* e = nb::inst_ptr<PyEngine>(self);
    for (auto& cb : e->callbacks_) cb->fn = nb::none();
    e->pending_.reset();
    return 0;
  }

 private:
  /// Calls the callback and converts its result; never lets an exception into
  /// the engine (it is kept and re-raised after the tick; the value is then 0).
  template <class T>
  static T callAs(void* c) {
    auto* p = static_cast<PyCallback*>(c);
    nb::object r = call(c);
    T value{};
    if (!nb::try_cast<T>(r, value)) {
      std::string msg = "input function returned " + std::string(nb::str(nb::handle(r.type())).c_str()) +
                        ", expected " + (std::is_same_v<T, double> ? "a number" : std::is_same_v<T, bool> ? "a bool" : "an int");
      PyErr_SetString(PyExc_TypeError, msg.c_str());
      p->owner->keep(nb::python_error());
    }
    return value;
  }
  static nb::object call(void* c) {
    auto* p = static_cast<PyCallback*>(c);
    try {
      nb::tuple args = nb::steal<nb::tuple>(PyTuple_New(static_cast<Py_ssize_t>(p->params.size())));
      for (std::size_t i = 0; i < p->params.size(); ++i) {
        nb::object v = value(&p->slots[i], p->params[i].second);
        PyTuple_SET_ITEM(args.ptr(), static_cast<Py_ssize_t>(i), v.release().ptr());
      }
      return p->fn(*args);
    } catch (nb::python_error& e) {
      p->owner->keep(std::move(e));
    } catch (const std::exception& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
      p->owner->keep(nb::python_error());
    }
    return nb::int_(0);
  }
  static nb::object value(const Slot* s, SymbolType t) {
    if (t == SymbolType::Decimal) return nb::float_(s->d);
    if (t == SymbolType::Boolean) return nb::bool_(s->b);
    return nb::int_(s->i);
  }
  static nb::object typed(SymbolType t, double v) {
    if (t == SymbolType::Decimal) return nb::float_(v);
    if (t == SymbolType::Boolean) return nb::bool_(v != 0);
    return nb::int_(static_cast<int>(v));
  }
  /// An array registration after freeze(): after load() the engine reports
  /// "register-after-load" itself; before it, the arrays were fixed by a view.
  void refuseFrozen(const char* what, const std::string& name) {
    if (loadAttempted_) {
      static double unused = 0;
      if (what[0] == 'b') engine_->registerBasicBehavior(name, std::function<void()>{});
      else if (what[0] == 'o') engine_->registerDecimalOutputSymbol(name, &unused);
      else engine_->registerDecimalInputSymbol(name, &unused);
      return;
    }
    bindingError("arrays-frozen", std::string("array ") + what + " '" + name +
                                      "' registered after input_array / output_array was used; register every array symbol first");
  }
  /// A problem found by the binding itself (reported like the engine's diagnostics).
  void bindingError(std::string code, std::string message) {
    xabsl::Diagnostic d;
    d.code = std::move(code);
    d.message = std::move(message);
    errors_.errors.push_back(std::move(d));
  }
  /// Binds parameters ("symbol.param") of an input function or basic behavior to `slots`.
  bool bindParams(const std::string& name, const std::vector<std::pair<std::string, SymbolType>>& params,
                  const std::vector<std::string>& paramEnums, std::vector<Slot>& slots, bool behavior) {
    bool ok = true;
    for (std::size_t i = 0; ok && i < params.size(); ++i) {
      const auto& [pn, pt] = params[i];
      const std::string& en = i < paramEnums.size() ? paramEnums[i] : std::string();
      Slot& sl = slots[i];
      if (behavior) {
        if (pt == SymbolType::Decimal) ok = engine_->registerBasicBehaviorDecimalParameter(name, pn, &sl.d);
        else if (pt == SymbolType::Boolean) ok = engine_->registerBasicBehaviorBooleanParameter(name, pn, &sl.b);
        else ok = engine_->registerBasicBehaviorEnumeratedParameter(name, pn, en, &sl.i);
      } else {
        if (pt == SymbolType::Decimal) ok = engine_->registerInputSymbolDecimalParameter(name, pn, &sl.d);
        else if (pt == SymbolType::Boolean) ok = engine_->registerInputSymbolBooleanParameter(name, pn, &sl.b);
        else ok = engine_->registerInputSymbolEnumeratedParameter(name, pn, en, &sl.i);
      }
    }
    return ok;
  }
  /// A writable numpy view of an array; the Python engine object owns the memory.
  nb::object view(std::vector<double>& a) {
    freeze();
    std::size_t shape[1] = {a.size()};
    nb::ndarray<nb::numpy, double, nb::ndim<1>> v(a.data(), 1, shape, nb::find(this));
    return nb::cast(v, nb::rv_policy::reference);
  }
  static nb::list params(const std::vector<xabsl::ParameterInfo>& ps) {
    nb::list l;
    for (const auto& p : ps) l.append(nb::make_tuple(p.name, p.type, p.enumeration));
    return l;
  }
  static std::string key(const char* io, const std::string& name, SymbolType t) {
    return std::string(io) + static_cast<char>('0' + static_cast<int>(t)) + name;
  }
  Slot* slot(const char* io, const std::string& name, SymbolType t) {
    storage_.emplace_back();
    Slot* s = &storage_.back();
    slots_.emplace(key(io, name, t), s);
    return s;
  }
  Slot* find(const char* io, const std::string& name, SymbolType t) {
    auto it = slots_.find(key(io, name, t));
    if (it == slots_.end()) throw nb::key_error(("no such symbol bound to engine storage: " + name).c_str());
    return it->second;
  }
  PyCallback* callback(nb::object fn, SymbolType t, const std::vector<std::pair<std::string, SymbolType>>& params) {
    auto cb = std::make_unique<PyCallback>();
    cb->owner = this;
    cb->fn = std::move(fn);
    cb->type = t;
    cb->params = params;
    cb->slots.resize(params.size());
    callbacks_.push_back(std::move(cb));
    return callbacks_.back().get();
  }

  Collect errors_;
  std::unique_ptr<xabsl::Engine> engine_;
  std::deque<Slot> storage_;  // deque: stable addresses for the engine's pointers
  std::unordered_map<std::string, Slot*> slots_;
  std::vector<std::unique_ptr<PyCallback>> callbacks_;
  std::unique_ptr<xabsl::trace::RandomHost> host_;
  std::optional<nb::python_error> pending_;
  // Array-bound storage: sized once by freeze(), then never reallocated (the engine keeps pointers).
  std::vector<double> in_, out_;
  int nIn_ = 0, nOut_ = 0;
  bool frozen_ = false, loadAttempted_ = false;
  std::vector<ArraySymbol> arraySymbols_;
  std::vector<std::unique_ptr<NativeFunction>> natives_;
  std::vector<std::unique_ptr<ArrayBehavior>> behaviors_;
  std::vector<int> flags_;  // output-array flags of the array basic behaviors
};

/// The engine handle behind an item of execute_all's list: a binding Engine or
/// an object with one in `_core` (xabsl.runtime.Engine).
PyEngine* engineOf(nb::handle item) {
  if (nb::isinstance<PyEngine>(item)) return nb::inst_ptr<PyEngine>(item);
  nb::object core = nb::getattr(item, "_core", nb::none());
  if (!nb::isinstance<PyEngine>(core)) throw nb::type_error("execute_all: engines must be xabsl.runtime.Engine objects");
  return nb::inst_ptr<PyEngine>(core);
}

/// A C-contiguous 2-D float64 array with `rows` rows and at least `cols` columns, or an exception.
template <class Array>
void checkFrame(const Array& a, const char* what, std::size_t rows, std::size_t cols) {
  if (a.ndim() != 2)
    throw nb::value_error((std::string("execute_all: ") + what + " must be 2-D (engines x values)").c_str());
  if (a.dtype() != nb::dtype<double>())
    throw nb::type_error((std::string("execute_all: ") + what + " must have dtype float64").c_str());
  if (a.shape(0) != rows || a.shape(1) < cols)
    throw nb::value_error((std::string("execute_all: ") + what + " has shape (" + std::to_string(a.shape(0)) + ", " +
                           std::to_string(a.shape(1)) + "), needs (" + std::to_string(rows) + ", >= " +
                           std::to_string(cols) + ")").c_str());
  bool contiguous = (a.shape(1) <= 1 || a.stride(1) == 1) &&
                    (a.shape(0) <= 1 || a.stride(0) == static_cast<std::int64_t>(a.shape(1)));
  if (!contiguous) throw nb::type_error((std::string("execute_all: ") + what + " must be C-contiguous").c_str());
}

void executeAll(nb::handle engines, xabsl::TimeMs now, nb::ndarray<nb::ro, nb::device::cpu> inputs,
                nb::ndarray<nb::device::cpu> outputs) {
  std::vector<PyEngine*> es;
  std::size_t nIn = 0, nOut = 0;
  for (nb::handle item : engines) {
    PyEngine* e = engineOf(item);
    e->freeze();
    nIn = std::max(nIn, e->inputs().size());
    nOut = std::max(nOut, e->outputsArray().size());
    es.push_back(e);
  }
  checkFrame(inputs, "inputs", es.size(), nIn);
  checkFrame(outputs, "outputs", es.size(), nOut);
  const double* in = static_cast<const double*>(inputs.data());
  double* out = static_cast<double*>(outputs.data());
  const std::size_t inRow = inputs.shape(1), outRow = outputs.shape(1);
  for (std::size_t i = 0; i < es.size(); ++i) {
    PyEngine& e = *es[i];
    std::vector<double>& ein = e.inputs();
    std::vector<double>& eout = e.outputsArray();
    if (!ein.empty()) std::memcpy(ein.data(), in + i * inRow, ein.size() * sizeof(double));
    e.tick(now);
    if (!eout.empty()) std::memcpy(out + i * outRow, eout.data(), eout.size() * sizeof(double));
    e.raisePending();
  }
}

}  // namespace

NB_MODULE(_engine, m) {
  m.doc() = "The xabsl C++ engine (see xabsl.runtime for the documented Python API).";
  nb::enum_<SymbolType>(m, "SymbolType", "Value type of a symbol or parameter.")
      .value("DECIMAL", SymbolType::Decimal)
      .value("BOOLEAN", SymbolType::Boolean)
      .value("ENUMERATED", SymbolType::Enumerated);

  static PyType_Slot slots[] = {{Py_tp_traverse, reinterpret_cast<void*>(&PyEngine::traverse)},
                                {Py_tp_clear, reinterpret_cast<void*>(&PyEngine::clear)},
                                {0, nullptr}};
  nb::class_<PyEngine>(m, "Engine", "Low-level engine handle; use xabsl.runtime.Engine.", nb::type_slots(slots))
      .def(nb::init<>())
      .def("enumeration", &PyEngine::enumeration, "name"_a, "elements"_a)
      .def("add_input", &PyEngine::addInput, "name"_a, "type"_a, "enumeration"_a = "")
      .def("add_output", &PyEngine::addOutput, "name"_a, "type"_a, "enumeration"_a = "")
      .def("add_input_function", &PyEngine::addInputFunction, "name"_a, "type"_a, "enumeration"_a, "fn"_a,
           "params"_a, "param_enums"_a)
      .def("add_basic_behavior", &PyEngine::addBasicBehavior, "name"_a, "fn"_a.none(), "params"_a, "param_enums"_a)
      .def("use_random_host", &PyEngine::useRandomHost, "syms"_a, "seed"_a, "hold"_a)
      .def("begin_tick", &PyEngine::beginTick, "tick"_a)
      .def("set_input", &PyEngine::setInput, "name"_a, "type"_a, "value"_a)
      .def("get_input", &PyEngine::getInput, "name"_a, "type"_a)
      .def("load", &PyEngine::load, "ic"_a, "agents"_a, "sha256"_a)
      .def("is_loaded", [](PyEngine& e) { return e.engine().isLoaded(); })
      .def("execute", &PyEngine::execute, "now"_a)
      .def("take_diagnostics", &PyEngine::takeDiagnostics)
      .def("errors_occurred", [](PyEngine& e) { return e.engine().errorsOccurred(); })
      .def("clear_errors", [](PyEngine& e) { e.engine().clearErrors(); })
      .def("host_errors_occurred", [](PyEngine& e) { return e.engine().hostErrorsOccurred(); })
      .def("clear_host_errors", [](PyEngine& e) { e.engine().clearHostErrors(); })
      .def("runtime_error_count", [](PyEngine& e) { return e.engine().runtimeErrorCount(); })
      .def("reset", [](PyEngine& e) { e.engine().reset(); })
      .def("agents", &PyEngine::agents)
      .def("select_agent", [](PyEngine& e, const std::string& a) { return e.engine().selectAgent(a); })
      .def("selected_agent", [](PyEngine& e) { return e.engine().selectedAgent(); })
      .def("clear_root_actions", [](PyEngine& e) { e.engine().clearRootActions(); })
      .def("add_root_option", [](PyEngine& e, const std::string& o) { return e.engine().addRootOption(o); }, "option"_a)
      .def("add_root_basic_behavior", [](PyEngine& e, const std::string& b) { return e.engine().addRootBasicBehavior(b); },
           "behavior"_a)
      .def("reset_root_actions", [](PyEngine& e) { e.engine().resetRootActions(); })
      .def("root_action_count", [](PyEngine& e) { return e.engine().rootActionCount(); })
      .def("set_root_decimal_parameter", [](PyEngine& e, int r, const std::string& p, double v) {
        return e.engine().setRootDecimalParameter(r, p, v); })
      .def("set_root_boolean_parameter", [](PyEngine& e, int r, const std::string& p, bool v) {
        return e.engine().setRootBooleanParameter(r, p, v); })
      .def("set_root_enumerated_parameter", [](PyEngine& e, int r, const std::string& p, const std::string& v) {
        return e.engine().setRootEnumeratedParameter(r, p, v); })
      .def("prepare_incoming_messages", [](PyEngine& e) { e.engine().prepareIncomingMessages(); })
      .def("set_agent_priority", [](PyEngine& e, int p) { e.engine().setAgentPriority(p); })
      .def("set_synchronization_ticks", [](PyEngine& e, int t) { e.engine().setSynchronizationTicks(t); })
      .def("process_incoming_message",
           [](PyEngine& e, const std::vector<int>& executed, const std::vector<int>& entering,
              const std::vector<int>& optionExecuted, int priority) {
             xabsl::TeamMessage m;
             m.coopStatesExecuted = executed;
             m.coopStatesEntering = entering;
             m.coopStatesOptionExecuted = optionExecuted;
             m.agentPriority = priority;
             e.engine().processIncomingMessage(m);
           })
      .def("generate_outgoing_message",
           [](PyEngine& e) {
             xabsl::TeamMessage m;
             e.engine().generateOutgoingMessage(m);
             return nb::make_tuple(m.coopStatesExecuted, m.coopStatesEntering, m.coopStatesOptionExecuted,
                                   m.agentPriority);
           })
      .def("set_record_activation", [](PyEngine& e, bool on) { e.engine().setRecordActivation(on); })
      .def("set_profiling", [](PyEngine& e, bool on) { e.engine().setProfiling(on); })
      .def("profiling", [](PyEngine& e) { return e.engine().profiling(); })
      .def("activation_tree", &PyEngine::activationTree)
      .def("outputs", &PyEngine::outputs)
      .def("output_value", &PyEngine::outputValue, "index"_a)
      .def("find_output", [](PyEngine& e, const std::string& n, SymbolType t) { return e.engine().findOutputSymbol(n, t); },
           "name"_a, "type"_a)
      .def("array_input", [](PyEngine& e, const std::string& n, SymbolType t, const std::string& en) {
        return e.addArraySymbol(n, t, en, false); }, "name"_a, "type"_a, "enumeration"_a = "")
      .def("array_output", [](PyEngine& e, const std::string& n, SymbolType t, const std::string& en) {
        return e.addArraySymbol(n, t, en, true); }, "name"_a, "type"_a, "enumeration"_a = "")
      .def("native_function", &PyEngine::addNativeFunction, "name"_a, "type"_a, "enumeration"_a, "kernel"_a, "params"_a,
           "param_enums"_a, "args"_a)
      .def("array_basic_behavior", &PyEngine::addArrayBasicBehavior, "name"_a, "params"_a, "param_enums"_a)
      .def_prop_ro("input_array", &PyEngine::inputArray)
      .def_prop_ro("output_array", &PyEngine::outputArray)
      .def("save_state", &PyEngine::saveState)
      .def("restore_state", &PyEngine::restoreState, "data"_a)
      .def("adopt_state", &PyEngine::adoptState, "other"_a)
      .def("active_states", &PyEngine::activeStates)
      .def("option_names", &PyEngine::optionNames)
      .def("state_names", &PyEngine::stateNames, "option"_a)
      .def("option_count", [](PyEngine& e) { return e.engine().optionCount(); })
      .def("option_info", &PyEngine::optionInfo, "option"_a)
      .def("find_option", [](PyEngine& e, const std::string& n) { return e.engine().findOption(n); })
      .def("option_parameter_value", [](PyEngine& e, int o, int p) { return e.engine().optionParameterValue(o, p); })
      .def("basic_behavior_count", [](PyEngine& e) { return e.engine().basicBehaviorCount(); })
      .def("basic_behavior_info", &PyEngine::basicBehaviorInfo, "behavior"_a)
      .def("element_name", &PyEngine::elementName, "enumeration"_a, "value"_a)
      .def("enumeration_count", [](PyEngine& e) { return e.engine().enumerationCount(); })
      .def("enumeration_info", [](PyEngine& e, int en) {
        if (en < 0 || en >= e.engine().enumerationCount()) throw nb::index_error("no such enumeration index");
        const auto& info = e.engine().enumerationInfo(en);
        nb::dict d;
        d["name"] = info.name;
        d["elements"] = info.elements;
        return d; }, "enumeration"_a)
      .def("trace_line", &PyEngine::traceLine, "tick"_a);

  m.def("execute_all", &executeAll, "engines"_a, "now_ms"_a, "inputs"_a.noconvert(), "outputs"_a.noconvert(),
        "execute_all(engines, now_ms, inputs, outputs): one tick of every engine with one call.\n\n"
        "inputs / outputs: C-contiguous float64 arrays of shape (len(engines), n), n at least the largest\n"
        "input / output array. For each engine i in order: copies inputs[i, :n_in] into its input array,\n"
        "executes at now_ms, copies its output array into outputs[i, :n_out]. Re-raises a Python callback's\n"
        "exception after that engine (later engines do not run). ValueError for a wrong shape, TypeError for\n"
        "another dtype or layout.");
  m.def("format_number", &xabsl::trace::formatNumber, "value"_a,
        "Shortest round-trip decimal text, as C++17 std::to_chars prints it.");
}
