// One tick: root actions, options, states, basic behaviors and the activation
// tree (engine.md §4, §5, §6, §7), plus the public accessors of Engine.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <utility>

#include "engine_impl.h"

namespace xabsl {

namespace {
std::int64_t elapsedNs(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start).count();
}
}  // namespace

// ------------------------------------------------------------------ reporting

void Engine::Impl::reportError(std::string code, std::string message) {
  errorsOccurred = true;
  ++runtimeErrors;
  Diagnostic d;
  d.code = std::move(code);
  d.message = std::move(message);
  if (errors) errors->onError(d);
}

void Engine::Impl::reportHostError(std::string code, std::string message) {
  hostErrorsOccurred = true;
  Diagnostic d;
  d.origin = Diagnostic::Origin::Host;
  d.code = std::move(code);
  d.message = std::move(message);
  if (errors) errors->onError(d);
}

void Engine::Impl::reportMessage(std::string code, std::string message) {
  Diagnostic d;
  d.severity = Diagnostic::Severity::Message;
  d.code = std::move(code);
  d.message = std::move(message);
  if (errors) errors->onMessage(d);
}

// ------------------------------------------------------------------ a tick

void Engine::Impl::execute(TimeMs t) {
  if (!loaded) {
    reportHostError("not-loaded", "execute() called without a successfully loaded behavior");
    return;
  }
  now = t;
  sp = 0;
  graph.nodes.clear();   // keeps capacity: no allocation
  graph.values.clear();
  graph.now = t;
  // What was set or ran is no longer "in this tick"; values are not reset (§7). A host callback
  // may throw: the exception leaves execute(), and the next tick continues normally (what ran
  // before the throw counts as having run).
  ++tickNumber;
  for (const RootAction& r : rootActions) runRootAction(r);
  if (observer) observer->onTick(graph);
}

void Engine::Impl::runRootAction(const RootAction& r) {
  // A root action's code is its values as constants (appendRootDefaults, setRoot*Parameter,
  // restoreState), then End. They go on the stack above sp: the callee copies them before
  // anything is pushed again.
  double* args = stack.data() + sp;
  std::size_t n = 0;
  for (const Instr* in = rootCode.data() + r.code; in->op == Op::PushConst; ++in) args[n++] = in->k;
  switch (r.kind) {
    case ActionKind::AssignD:
    case ActionKind::AssignB:
    case ActionKind::AssignE: writeOutput(r.target, args[0]); return;
    case ActionKind::CallOption: callOption(r.target, args, 0, -1); return;
    case ActionKind::CallBB: callBehavior(r.target, args, 0, -1); return;
  }
}

void Engine::Impl::callOption(int target, const double* args, int depth, int parentNode) {
  Option& o = options[target];
  if (ranInTick(o.activity)) {
    // Reached twice in one tick (§5.7): reported every time; the second call is skipped.
    reportError("option-executed-twice", "option '" + o.info.name +
                                             "' was executed more than once in one tick; the repeated call is skipped");
    return;
  }
  // Typed expressions already yield 0/1 for booleans and integers for enumerations.
  double* to = paramValues.data() + o.firstParam;
  if (args)
    for (int i = 0; i < o.paramCount; ++i) writeDecimalParameter(to[i], args[i]);
  const bool wasActive = ranInPreviousTick(o.activity);
  if (!wasActive) o.timeActivated = now;
  o.timeOfExecution = now - o.timeActivated;
  if (profiling) executeOptionTimed(target, depth, parentNode, wasActive);
  else executeOption(target, depth, parentNode, wasActive);
  markRan(o.activity);  // after the subtree ran (§4)
}

void Engine::Impl::callBehavior(int target, const double* args, int depth, int parentNode, bool changed) {
  BasicBehavior& b = behaviors[target];
  const std::size_t count = b.params.size();
  if (args) {
    if (b.decimalParamsOnly) {  // the common case, without a type switch per parameter
      for (std::size_t i = 0; i < count; ++i)
        changed |= writeDecimalParameter(*static_cast<double*>(b.params[i].variable), args[i]);
    } else {
      changed = writeMixedParameters(b.params, args);
    }
  }
  if (changed && b.parametersChanged) b.parametersChanged();  // host code: it cannot touch the stack
  if (!ranInPreviousTick(b.activity)) b.timeActivated = now;
  b.timeOfExecution = now - b.timeActivated;
  if (recordActivation) {
    ActivationNode& n = graph.nodes.emplace_back();  // in place, as in executeOption()
    n.kind = ActivationNode::Kind::BasicBehavior;
    n.index = target;
    n.depth = depth;
    n.parent = parentNode;
    n.behaviorTime = b.timeOfExecution;
    n.firstValue = static_cast<std::uint32_t>(graph.values.size());
    n.valueCount = static_cast<std::uint32_t>(count);
    for (std::size_t i = 0; i < count; ++i) {  // the values as stored, booleans 0/1
      const void* x = b.params[i].variable;
      const SymbolType type = b.decimalParamsOnly ? SymbolType::Decimal : b.params[i].type;
      graph.values.push_back(type == SymbolType::Decimal   ? *static_cast<const double*>(x)
                             : type == SymbolType::Boolean ? (*static_cast<const bool*>(x) ? 1 : 0)
                                                           : *static_cast<const int*>(x));
    }
  }
  if (profiling) {
    std::size_t node = graph.nodes.size() - 1;  // pushed just above
    auto start = std::chrono::steady_clock::now();
    callBasicBehavior(b);
    graph.nodes[node].timeNs = elapsedNs(start);
  } else {
    callBasicBehavior(b);
  }
  markRan(b.activity);
}

void Engine::Impl::callBasicBehavior(BasicBehavior& b) {
  if (b.executeFn) b.executeFn(b.executeContext);
  else if (b.execute) b.execute();
}

// executeOption() with its node's timeNs: the node it adds is the next one, as
// the decision before it calls nothing that records.
void Engine::Impl::executeOptionTimed(int oi, int depth, int parentNode, bool wasActive) {
  std::size_t node = graph.nodes.size();
  auto start = std::chrono::steady_clock::now();
  executeOption(oi, depth, parentNode, wasActive);
  graph.nodes[node].timeNs = elapsedNs(start);
}

// Inlined into callOption(), its hot caller: one call frame per option instead of two.
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
inline void Engine::Impl::executeOption(int oi, int depth, int parentNode, bool wasActive) {
  Option& o = options[oi];
  int previous;
  if (!wasActive) {  // (re)activation: initial state, its decision runs in this tick too
    o.activeState = o.initialState;
    State& s = states[o.activeState];
    s.timeEntered = now;
    s.stateTime = 0;
  }
  previous = o.activeState;
  State& cur = states[o.activeState];
  if (cur.coop >= 0 && coopStates[cur.coop].capacity)
    cur.conflict = coopStates[cur.coop].executing >= coopStates[cur.coop].number;
  cur.stateTime = now - cur.timeEntered;
  run<kDecisionCode>(cur.decision);
  int candidate = gotoState;
  int leaf = gotoLeaf;
  // Cooperative candidates may refuse, also on "stay" (§5.6); normal states accept.
  int next = states[candidate].coop >= 0 && !coopCheck(candidate) ? o.activeState : candidate;
  bool transitioned = next != o.activeState;
  if (transitioned) {
    o.activeState = next;
    states[next].timeEntered = now;
    states[next].stateTime = 0;
  }
  int node = -1;
  if (recordActivation) {
    node = static_cast<int>(graph.nodes.size());
    // Filled in place (capacity reserved at load: no allocation). Not built in a local and
    // copied: the copy's wide loads of the local's narrow stores stall on store forwarding.
    ActivationNode& n = graph.nodes.emplace_back();
    n.kind = ActivationNode::Kind::Option;
    n.index = oi;
    n.depth = depth;
    n.parent = parentNode;
    n.behaviorTime = o.timeOfExecution;
    n.activeState = o.activeState - o.firstState;
    n.previousState = previous - o.firstState;
    n.stateTime = states[o.activeState].stateTime;
    n.decisionLeaf = leaf;
    n.decisionTarget = candidate - o.firstState;
    n.transitioned = transitioned;
    n.firstValue = static_cast<std::uint32_t>(graph.values.size());
    n.valueCount = static_cast<std::uint32_t>(o.paramCount);
    const double* p = paramValues.data() + o.firstParam;
    for (int i = 0; i < o.paramCount; ++i) graph.values.push_back(p[i]);  // a few values: no memmove call
  }
  const State& st = states[o.activeState];
  if (st.actionCount == 0) return;
  // The body's option and basic-behavior calls are this node's children; a called option
  // runs its own body, so the caller's depth and node are restored after.
  int outerDepth = bodyDepth, outerNode = bodyNode;
  bodyDepth = depth + 1;
  bodyNode = node;
  run<kBodyCode>(st.body);
  bodyDepth = outerDepth;
  bodyNode = outerNode;
}

// ------------------------------------------------------------------ root actions

std::uint32_t Engine::Impl::appendRootDefaults(ActionKind kind, int target) {
  std::uint32_t start = static_cast<std::uint32_t>(rootCode.size());
  std::size_t n = kind == ActionKind::CallOption ? options[target].info.parameters.size()
                  : kind == ActionKind::CallBB   ? behaviors[target].params.size()
                                                 : 1;
  for (std::size_t i = 0; i < n; ++i) {
    Instr in;
    in.op = Op::PushConst;
    in.k = 0;
    rootCode.push_back(in);
  }
  Instr end;
  end.op = Op::End;
  rootCode.push_back(end);
  return start;
}

void Engine::Impl::installAgentRoot() {
  rootActions.clear();
  rootCode.clear();
  if (selectedAgent < 0) return;
  int root = agents[selectedAgent].rootOption;
  rootActions.push_back({ActionKind::CallOption, root, appendRootDefaults(ActionKind::CallOption, root)});
  reserveActivationCapacity();
}

// Upper bound of one tick's activation tree: each option runs at most once per
// tick (a repeated call is skipped), each with at most its largest state's
// basic-behavior calls. Reserving it keeps execute() free of allocation.
void Engine::Impl::reserveActivationCapacity() {
  std::size_t nodes = rootActions.size(), values = 0;
  for (const auto& r : rootActions)
    if (r.kind == ActionKind::CallBB) values += behaviors[r.target].params.size();
  for (const Option& o : options) {
    std::size_t bbNodes = 0, bbValues = 0;
    for (int s = o.firstState; s < o.firstState + o.stateCount; ++s) {
      std::size_t n = 0, v = 0;
      const State& st = states[s];
      for (std::uint32_t a = st.firstAction; a < st.firstAction + st.actionCount; ++a)
        if (actions[a].kind == ActionKind::CallBB) {
          ++n;
          v += behaviors[actions[a].target].params.size();
        }
      bbNodes = std::max(bbNodes, n);
      bbValues = std::max(bbValues, v);
    }
    nodes += 1 + bbNodes;
    values += o.info.parameters.size() + bbValues;
  }
  graph.nodes.reserve(nodes);
  graph.values.reserve(values);
}

// ------------------------------------------------------------------ Engine public API

Engine::Engine(ErrorHandler* errors) : impl_(std::make_unique<Impl>()) { impl_->errors = errors; }
Engine::~Engine() = default;
Engine::Engine(Engine&&) noexcept = default;
Engine& Engine::operator=(Engine&&) noexcept = default;

LoadResult Engine::load(std::string_view ic) { return impl_->load(ic, LoadOptions{}); }
LoadResult Engine::load(std::string_view ic, const LoadOptions& options) { return impl_->load(ic, options); }
bool Engine::isLoaded() const { return impl_->loaded; }

int Engine::agentCount() const { return static_cast<int>(impl_->agents.size()); }
std::string Engine::agentName(int a) const {
  return a >= 0 && a < agentCount() ? impl_->agents[a].name : std::string();
}
std::string Engine::agentRootOption(int a) const {
  return a >= 0 && a < agentCount() ? impl_->options[impl_->agents[a].rootOption].info.name : std::string();
}
bool Engine::selectAgent(std::string_view name) {
  for (int a = 0; a < agentCount(); ++a)
    if (impl_->agents[a].name == name) {
      if (!impl_->options[impl_->agents[a].rootOption].runnable) {
        impl_->reportHostError("agent-not-bound", "agent '" + std::string(name) +
                                                      "' reaches options whose symbols or basic behaviors were not "
                                                      "registered (it was not in LoadOptions::agents)");
        return false;
      }
      if (a != impl_->selectedAgent) {
        impl_->selectedAgent = a;
        impl_->installAgentRoot();
      }
      return true;
    }
  impl_->reportHostError("unknown-agent", "selectAgent(): no agent '" + std::string(name) + "'" +
                                              (impl_->loaded ? "" : " (nothing is loaded)"));
  return false;
}
std::string Engine::selectedAgent() const { return agentName(impl_->selectedAgent); }

void Engine::clearRootActions() {
  impl_->rootActions.clear();
  impl_->rootCode.clear();
}
bool Engine::addRootOption(std::string_view name) {
  int o = findOption(name);
  if (o < 0) {
    impl_->reportHostError("unknown-option", "addRootOption(): no option '" + std::string(name) + "'" +
                                                 (impl_->loaded ? "" : " (nothing is loaded)"));
    return false;
  }
  if (!impl_->options[o].runnable) {
    impl_->reportHostError("option-not-bound", "addRootOption(): option '" + std::string(name) +
                                                   "' reaches symbols or basic behaviors that were not registered");
    return false;
  }
  impl_->rootActions.push_back({ActionKind::CallOption, o, impl_->appendRootDefaults(ActionKind::CallOption, o)});
  impl_->reserveActivationCapacity();
  return true;
}
bool Engine::addRootBasicBehavior(std::string_view name) {
  auto it = impl_->behaviorByName.find(std::string(name));
  if (it == impl_->behaviorByName.end() || !impl_->loaded) {
    impl_->reportHostError("unknown-behavior", "addRootBasicBehavior(): no basic behavior '" + std::string(name) + "'" +
                                                   (impl_->loaded ? "" : " (nothing is loaded)"));
    return false;
  }
  impl_->rootActions.push_back({ActionKind::CallBB, it->second, impl_->appendRootDefaults(ActionKind::CallBB, it->second)});
  impl_->reserveActivationCapacity();
  return true;
}
namespace {
bool addRootAssignment(Engine::Impl& e, std::string_view name, SymbolType t, double v) {
  auto& m = e.outputByName[static_cast<int>(t)];
  auto it = m.find(std::string(name));
  if (it == m.end() || !e.loaded) {
    e.reportHostError("unknown-symbol", "root assignment: no output symbol '" + std::string(name) + "' of that type" +
                                            (e.loaded ? "" : " (nothing is loaded)"));
    return false;
  }
  ActionKind k = t == SymbolType::Decimal ? ActionKind::AssignD : t == SymbolType::Boolean ? ActionKind::AssignB : ActionKind::AssignE;
  std::uint32_t pc = e.appendRootDefaults(k, it->second);
  e.rootCode[pc].k = v;
  e.rootActions.push_back({k, it->second, pc});
  return true;
}
}  // namespace
bool Engine::addRootDecimalAssignment(std::string_view s, double v) {
  return addRootAssignment(*impl_, s, SymbolType::Decimal, v);
}
bool Engine::addRootBooleanAssignment(std::string_view s, bool v) {
  return addRootAssignment(*impl_, s, SymbolType::Boolean, v ? 1 : 0);
}
bool Engine::addRootEnumeratedAssignment(std::string_view s, std::string_view element) {
  int o = findOutputSymbol(s, SymbolType::Enumerated);
  if (o >= 0)
    for (const auto& el : impl_->enumerations[impl_->outputs[o].enumeration].info.elements)
      if (el.first == element) return addRootAssignment(*impl_, s, SymbolType::Enumerated, el.second);
  impl_->reportHostError("unknown-symbol", "root assignment: no enumerated output symbol '" + std::string(s) +
                                               "' with element '" + std::string(element) + "'");
  return false;
}
void Engine::resetRootActions() { impl_->installAgentRoot(); }
int Engine::rootActionCount() const { return static_cast<int>(impl_->rootActions.size()); }

namespace {
bool setRootParam(Engine::Impl& e, int root, std::string_view name, SymbolType t, double v, bool isEnumName,
                  std::string_view element) {
  auto fail = [&] {
    e.reportHostError("unknown-parameter", "root action " + std::to_string(root) + " has no " +
                                           (t == SymbolType::Decimal ? "decimal" : t == SymbolType::Boolean ? "boolean" : "enumerated") +
                                           " parameter '" + std::string(name) + "'" +
                                           (isEnumName ? " with element '" + std::string(element) + "'" : ""));
    return false;
  };
  if (root < 0 || root >= static_cast<int>(e.rootActions.size())) return fail();
  const RootAction& r = e.rootActions[root];
  const std::vector<ParameterInfo>* params = nullptr;
  if (r.kind == ActionKind::CallOption) params = &e.options[r.target].info.parameters;
  else if (r.kind == ActionKind::CallBB) params = &e.behaviors[r.target].info.parameters;
  else return fail();
  for (std::size_t i = 0; i < params->size(); ++i) {
    const ParameterInfo& p = (*params)[i];
    if (p.name != name || p.type != t) continue;
    if (isEnumName) {
      bool found = false;
      for (const auto& el : e.enumerations[p.enumeration].info.elements)
        if (el.first == element) {
          v = el.second;
          found = true;
          break;
        }
      if (!found) return fail();
    }
    e.rootCode[r.code + i].k = v;
    return true;
  }
  return fail();
}
}  // namespace
bool Engine::setRootDecimalParameter(int root, std::string_view p, double v) {
  return setRootParam(*impl_, root, p, SymbolType::Decimal, v, false, {});
}
bool Engine::setRootBooleanParameter(int root, std::string_view p, bool v) {
  return setRootParam(*impl_, root, p, SymbolType::Boolean, v ? 1 : 0, false, {});
}
bool Engine::setRootEnumeratedParameter(int root, std::string_view p, std::string_view element) {
  return setRootParam(*impl_, root, p, SymbolType::Enumerated, 0, true, element);
}

void Engine::execute(TimeMs now) { impl_->execute(now); }
void Engine::Impl::clearActivity() {
  for (auto& o : options) o.activity = {};
  for (auto& b : behaviors) b.activity = {};
}

void Engine::reset() {
  impl_->clearActivity();
  impl_->errorsOccurred = false;
}
bool Engine::errorsOccurred() const { return impl_->errorsOccurred; }
void Engine::clearErrors() { impl_->errorsOccurred = false; }
bool Engine::hostErrorsOccurred() const { return impl_->hostErrorsOccurred; }
void Engine::clearHostErrors() { impl_->hostErrorsOccurred = false; }
std::size_t Engine::runtimeErrorCount() const { return impl_->runtimeErrors; }

const ActivationGraph& Engine::activationGraph() const { return impl_->graph; }
void Engine::setRecordActivation(bool on) {
  impl_->recordActivation = on;
  impl_->profiling = on && impl_->profilingRequested;
  if (!on) {
    impl_->graph.nodes.clear();
    impl_->graph.values.clear();
  }
}
void Engine::setProfiling(bool on) {
  impl_->profilingRequested = on;
  impl_->profiling = on && impl_->recordActivation;
}
bool Engine::profiling() const { return impl_->profilingRequested; }
void Engine::setTickObserver(TickObserver* o) { impl_->observer = o; }

int Engine::optionCount() const { return static_cast<int>(impl_->options.size()); }
const OptionInfo& Engine::optionInfo(int o) const { return impl_->options.at(o).info; }
int Engine::findOption(std::string_view name) const {
  auto it = impl_->optionByName.find(std::string(name));
  return it == impl_->optionByName.end() || !impl_->loaded ? -1 : it->second;
}
double Engine::optionParameterValue(int o, int p) const {
  const Option& op = impl_->options.at(o);
  if (p < 0 || p >= op.paramCount) return 0;
  return impl_->paramValues[op.firstParam + p];
}
int Engine::optionActiveState(int o) const {
  const Option& op = impl_->options.at(o);
  return op.activeState - op.firstState;
}
bool Engine::optionWasActive(int o) const { return impl_->ranInTick(impl_->options.at(o).activity); }
TimeMs Engine::optionTime(int o) const { return impl_->options.at(o).timeOfExecution; }
TimeMs Engine::stateTime(int o) const { return impl_->states[impl_->options.at(o).activeState].stateTime; }

int Engine::basicBehaviorCount() const { return static_cast<int>(impl_->behaviors.size()); }
const BasicBehaviorInfo& Engine::basicBehaviorInfo(int b) const { return impl_->behaviors.at(b).info; }

int Engine::enumerationCount() const { return static_cast<int>(impl_->enumerations.size()); }
const EnumerationInfo& Engine::enumerationInfo(int e) const { return impl_->enumerations.at(e).info; }
std::string_view Engine::enumerationElementName(int e, int value) const {
  if (e < 0 || e >= enumerationCount()) return {};
  for (const auto& el : impl_->enumerations[e].info.elements)
    if (el.second == value) return el.first;
  return {};
}

int Engine::inputSymbolCount() const { return static_cast<int>(impl_->inputs.size()); }
const InputSymbolInfo& Engine::inputSymbolInfo(int s) const { return impl_->inputs.at(s).info; }

int Engine::outputSymbolCount() const { return static_cast<int>(impl_->outputs.size()); }
const OutputSymbolInfo& Engine::outputSymbolInfo(int s) const { return impl_->outputs.at(s).info; }
double Engine::outputSymbolValue(int s) const {
  if (s < 0 || static_cast<std::size_t>(s) >= impl_->outputs.size()) return 0;
  return impl_->readOutput(s);
}
void Engine::outputSymbolValues(const int* symbols, std::size_t count, double* values) const {
  // Host getters may not re-enter the engine: the registry stays put during the loop.
  const Impl& e = *impl_;
  const std::size_t n = e.outputs.size();
  for (std::size_t i = 0; i < count; ++i)
    values[i] = static_cast<std::size_t>(symbols[i]) < n ? e.readOutput(symbols[i]) : 0;  // negative: huge
}
bool Engine::outputSymbolWasSet(int s) const {
  return s >= 0 && s < outputSymbolCount() && impl_->wasSet(impl_->outputs[s]);
}
int Engine::findOutputSymbol(std::string_view name, SymbolType t) const {
  auto& m = impl_->outputByName[static_cast<int>(t)];
  auto it = m.find(std::string(name));
  return it == m.end() ? -1 : it->second;
}

// ------------------------------------------------------------------ diagnostics text

std::string Diagnostic::toString() const {
  std::string s;
  if (line) s += std::to_string(line) + ":" + std::to_string(column) + ": ";
  s += severity == Severity::Error ? "error[" : "message[";
  s += code + "]: " + message;
  if (!context.empty()) s += " (in " + context + ")";
  return s;
}

std::string LoadResult::toString() const {
  std::string s;
  for (const auto& d : diagnostics) s += d.toString() + "\n";
  return s;
}

}  // namespace xabsl
