// nanobind module xabsl.runtime._engine: the C++ engine for Python.
//
// Symbols are bound to engine-owned storage: Python writes input values into
// the storage before a tick (set_input) and reads outputs after it, so the
// engine never calls into Python to read a plain symbol. Input *functions*
// (symbols with parameters) and basic behaviors are Python callables, called
// when the behavior evaluates / executes them. A Python exception raised by a
// callback is kept and re-raised when execute() returns.
#include <nanobind/nanobind.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <deque>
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
  r["code"] = d.code;
  r["message"] = d.message;
  r["line"] = d.line;
  r["column"] = d.column;
  r["context"] = d.context;
  r["text"] = d.toString();
  return r;
}

class PyEngine;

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
    for (std::size_t i = 0; ok && i < params.size(); ++i) {
      const auto& [pn, pt] = params[i];
      if (pt == SymbolType::Decimal) ok = engine_->registerInputSymbolDecimalParameter(name, pn, &cb->slots[i].d);
      else if (pt == SymbolType::Boolean) ok = engine_->registerInputSymbolBooleanParameter(name, pn, &cb->slots[i].b);
      else ok = engine_->registerInputSymbolEnumeratedParameter(name, pn, i < paramEnums.size() ? paramEnums[i] : "", &cb->slots[i].i);
    }
    return ok;
  }
  bool addBasicBehavior(const std::string& name, nb::object fn,
                        const std::vector<std::pair<std::string, SymbolType>>& params,
                        const std::vector<std::string>& paramEnums) {
    PyCallback* cb = callback(fn, SymbolType::Decimal, params);
    bool ok = engine_->registerBasicBehavior(name, [](void* c) {
      auto* p = static_cast<PyCallback*>(c);
      if (!p->fn.is_none()) call(c);
    }, cb);
    for (std::size_t i = 0; ok && i < params.size(); ++i) {
      const auto& [pn, pt] = params[i];
      if (pt == SymbolType::Decimal) ok = engine_->registerBasicBehaviorDecimalParameter(name, pn, &cb->slots[i].d);
      else if (pt == SymbolType::Boolean) ok = engine_->registerBasicBehaviorBooleanParameter(name, pn, &cb->slots[i].b);
      else ok = engine_->registerBasicBehaviorEnumeratedParameter(name, pn, i < paramEnums.size() ? paramEnums[i] : "", &cb->slots[i].i);
    }
    return ok;
  }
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
  nb::tuple load(const std::string& ic) {
    xabsl::LoadResult r = engine_->load(ic);
    nb::list diags;
    for (const auto& d : r.diagnostics) diags.append(diagnosticDict(d));
    return nb::make_tuple(r.ok, diags);
  }
  void execute(xabsl::TimeMs now) {
    engine_->execute(now);
    if (pending_) {
      nb::python_error e = std::move(*pending_);
      pending_.reset();
      e.restore();
      throw nb::python_error();
    }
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
};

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
      .def("load", &PyEngine::load, "ic"_a)
      .def("is_loaded", [](PyEngine& e) { return e.engine().isLoaded(); })
      .def("execute", &PyEngine::execute, "now"_a)
      .def("take_diagnostics", &PyEngine::takeDiagnostics)
      .def("errors_occurred", [](PyEngine& e) { return e.engine().errorsOccurred(); })
      .def("clear_errors", [](PyEngine& e) { e.engine().clearErrors(); })
      .def("runtime_error_count", [](PyEngine& e) { return e.engine().runtimeErrorCount(); })
      .def("reset", [](PyEngine& e) { e.engine().reset(); })
      .def("agents", &PyEngine::agents)
      .def("select_agent", [](PyEngine& e, const std::string& a) { return e.engine().selectAgent(a); })
      .def("selected_agent", [](PyEngine& e) { return e.engine().selectedAgent(); })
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
      .def("activation_tree", &PyEngine::activationTree)
      .def("outputs", &PyEngine::outputs)
      .def("option_count", [](PyEngine& e) { return e.engine().optionCount(); })
      .def("option_info", &PyEngine::optionInfo, "option"_a)
      .def("find_option", [](PyEngine& e, const std::string& n) { return e.engine().findOption(n); })
      .def("option_parameter_value", [](PyEngine& e, int o, int p) { return e.engine().optionParameterValue(o, p); })
      .def("basic_behavior_count", [](PyEngine& e) { return e.engine().basicBehaviorCount(); })
      .def("basic_behavior_info", &PyEngine::basicBehaviorInfo, "behavior"_a)
      .def("element_name", &PyEngine::elementName, "enumeration"_a, "value"_a)
      .def("trace_line", &PyEngine::traceLine, "tick"_a);

  m.def("format_number", &xabsl::trace::formatNumber, "value"_a,
        "Shortest round-trip decimal text, as C++17 std::to_chars prints it.");
}
