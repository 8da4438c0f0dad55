// Internal, index-based form of a loaded behavior and the engine's mutable
// state. The loader turns IC names into indices once, so a tick does no string
// lookups (style: "IC is turned into an index-based form once, at load").
#pragma once

#include <algorithm>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "xabsl/engine.h"

#ifndef NDEBUG
#include <cassert>
#define XABSL_ASSERT(x) assert(x)
#else
#define XABSL_ASSERT(x) ((void)0)
#endif

namespace xabsl {

/// Expression / decision-tree instructions, run by one switch loop (eval.cpp).
/// Code is a flat postfix-with-jumps program on a value stack of doubles
/// (booleans 0/1, enumerated values as integers). Jump offsets are relative to
/// the next instruction, so code fragments can be concatenated unchanged.
/// ORDER OP: eval.cpp's switch handles every member.
enum class Op : std::uint8_t {
  PushConst,    // push k
  InputD,       // a = input symbol, b = its parameter count; pops the parameter values
                // (declaration order), pushes the value
  InputB,
  InputE,
  InputVarD,    // a = input symbol without parameters bound to a variable: push *variable
  InputVarB,
  InputVarE,
  // An input function whose parameters are all decimal and that has no
  // parameters-changed callback: the values go straight into the host's
  // variables and the getter is called without readInput(). ptr = the InputSymbol.
  InputFnD,
  InputFnB,
  // The same where each argument is one constant or one decimal input variable (loader
  // peephole): this instruction comes first (ptr = the InputSymbol), then one per argument that
  // only holds, in ptr, where its value is (the variable, or the constant in
  // Impl::fusedConstants). The arguments are read without a dispatch each.
  InputFnArgsD,
  InputFnArgsB,
  OutputD,      // a = output symbol; push current value
  OutputB,
  OutputE,
  Param,        // a = slot in Impl::paramValues
  StateTime,    // a = state; state_time in ms
  OptionTime,   // a = option; option_time in ms
  ActionDone,   // a = state
  Conflict,     // a = state
  Add, Sub, Mul, Div, Mod,
  Eq, Ne, Lt, Le, Gt, Ge,
  // The same with a constant right operand k (loader peephole for `op x v k`).
  AddK, SubK, MulK, DivK, EqK, NeK, LtK, LeK, GtK, GeK,
  // The same with a decimal input variable (ptr) as the right operand (loader peephole).
  AddV, SubV, MulV,
  EnumEq,
  EnumEqK,          // EnumEq with a constant right operand k
  Not,
  JumpIfFalseKeep,  // a = offset; if top is false jump (keeping it), else pop
  JumpIfTrueKeep,   // a = offset; if top is true jump (keeping it), else pop
  JumpIfFalsePop,   // a = offset; pop; jump if it was false
  Jump,             // a = offset
  // Fused condition + JumpIfFalsePop (loader peephole); a = offset.
  JumpUnlessEqK, JumpUnlessNeK, JumpUnlessLtK, JumpUnlessLeK, JumpUnlessGtK, JumpUnlessGeK,  // pop x; jump unless x op k
  JumpUnlessEnumEqK,  // pop x; jump unless int(x) == int(k)
  JumpIfTruePop,    // `! c` as a condition: pop; jump if it was true
  JumpUnlessVarB,   // a boolean input variable (ptr) as a condition: jump if false
  // `b ? x : y` of a boolean input variable (ptr) and two decimals that are each a constant or
  // an input variable (loader peephole): pushes *x.ptr or *y.ptr of the two instructions after
  // it, which hold where their values are (the variable, or the constant in Impl::fusedConstants).
  SelectVarB,
  JumpUnlessActionDone,  // action_done as a condition: b = state, a = offset
  // An enumerated input variable compared with a constant, and state_time > a constant, as a
  // condition: InputVarE (ptr, a = symbol) or StateTime (a = state), then the fused compare and
  // jump after it, which is not run and holds k and the offset.
  JumpUnlessVarEEqK, JumpUnlessStateTimeGtK,
  Goto,             // decision leaf: a = state, b = leaf id; ends the program
  // A state's actions run as one program (State::body): each action's expression or
  // parameter list, then one of these.
  Assign,           // a = output symbol; pops the value; b = 1 if the value is one instruction
  // Assign to an output bound to a host variable of the type (set at the end of load());
  // ptr = the OutputSymbol.
  AssignVarD, AssignVarB, AssignVarE,
  // An AssignVar* whose value is one constant (k) or one input variable (ptr; a = the symbol)
  // of its type, set at the end of load() where the value's instruction was: it assigns, and
  // the AssignVar* after it, which is skipped, holds the output.
  AssignConstVarD, AssignConstVarB, AssignConstVarE, AssignInputVarD, AssignInputVarE,
  CallOption,       // a = option, b = parameter count; pops the parameter values
  CallBB,           // a = basic behavior, b = parameter count; pops the parameter values
  // A parameter list whose expressions call the host is run as the reference engine runs it
  // (Loader::parameterList): each value is written as soon as it is evaluated, decimals first,
  // then booleans, then enumerations. A PushConst 0 before the list is the flag "a value
  // changed", which each write updates and the call after the list pops.
  SetParamD, SetParamB, SetParamE,  // ptr = the host variable; pops the value
  SetOptionParam,                   // a = slot in Impl::paramValues; pops the value
  InputWrittenD, InputWrittenB, InputWrittenE,  // a = input symbol; pops the flag, pushes the value
  CallOptionWritten, CallBBWritten,             // a = option / basic behavior; pops the flag
  // CallOption / CallOptionWritten as the last action of a state: the call, then End (the End
  // after it stays and is not run).
  CallOptionEnd, CallOptionWrittenEnd,
  End,              // ends an expression / parameter list / state body
};

struct Instr {
  Op op;
  std::int32_t a = 0;
  union {
    double k;             // PushConst
    std::int32_t b;       // Goto: leaf id; Mod: site id; Input*: parameter count
    const void* ptr;      // InputVar*: the host variable
  };
  Instr() : op(Op::End), k(0) {}
};

/// How a symbol's value is reached: a host variable, a host function, or
/// engine-owned storage (internal symbols).
enum class BindingKind : std::uint8_t { Variable, Function, Internal };

struct InputParam {
  std::string name;
  SymbolType type;
  int enumeration = -1;
  void* variable = nullptr;  // double* / bool* / int*
};

struct InputSymbol {
  std::string name;
  SymbolType type;
  int enumeration = -1;
  BindingKind kind = BindingKind::Variable;
  const void* variable = nullptr;
  void* getter = nullptr;  // DecimalGetter / BooleanGetter / EnumeratedGetter
  void* context = nullptr;
  std::vector<InputParam> params;
  bool decimalParamsOnly = true;  // readInput() writes them without a type switch
  std::vector<double*> decimalParams;  // decimalParamsOnly: the parameters' variables (at registration)
  std::function<void()> parametersChanged;
  InputSymbolInfo info;
  /// Out-of-range values already reported (enumerated inputs; kept short, see eval.cpp).
  std::vector<int> reportedValues;
};

/// How writeOutput() stores and readOutput() reads a value: binding kind and
/// type in one switch (set at registration).
enum class OutputStore : std::uint8_t { Internal, VariableD, VariableB, VariableE, SetterD, SetterB, SetterE };

struct OutputSymbol {
  SymbolType type;
  int enumeration = -1;
  BindingKind kind = BindingKind::Variable;
  OutputStore store = OutputStore::Internal;
  void* variable = nullptr;
  void* setter = nullptr;
  void* getter = nullptr;
  void* context = nullptr;
  double internalValue = 0;
  /// The tick (Impl::tickNumber) of the last assignment; set in the current tick if equal.
  std::uint64_t setInTick = 0;
  double lastValue = 0;
  OutputSymbolInfo info;
};

struct BBParam {
  SymbolType type;
  void* variable;
};

/// Writes `v` into a decimal parameter unless it equals the stored value, as the reference
/// engine's ParameterAssignment::set() does: so a zero keeps its sign when the other zero is
/// passed (engine.md, "Parameters"). True if the value differed.
inline bool writeDecimalParameter(double& stored, double v) {
  const bool differs = stored != v;
  if (differs) stored = v;
  return differs;
}

/// Writes `v` (0 or not) into a boolean parameter; true if the value changed.
inline bool writeBooleanParameter(bool& stored, double v) {
  const bool b = v != 0;
  const bool changed = stored != b;
  stored = b;
  return changed;
}

/// Writes `v` (an integer) into an enumerated parameter; true if the value changed.
inline bool writeEnumeratedParameter(int& stored, double v) {
  const int i = static_cast<int>(v);
  const bool changed = stored != i;
  stored = i;
  return changed;
}

/// Writes `args` into the variables of input-function or basic-behavior parameters of any
/// type (InputParam, BBParam), each value normalised to its type; true if one changed.
template <class Param>
bool writeMixedParameters(const std::vector<Param>& params, const double* args) {
  bool changed = false;
  for (std::size_t i = 0; i < params.size(); ++i) {
    const double v = args[i];
    switch (params[i].type) {
      case SymbolType::Decimal: {
        changed |= writeDecimalParameter(*static_cast<double*>(params[i].variable), v);
        break;
      }
      case SymbolType::Boolean: changed |= writeBooleanParameter(*static_cast<bool*>(params[i].variable), v); break;
      case SymbolType::Enumerated:
        changed |= writeEnumeratedParameter(*static_cast<int*>(params[i].variable), v);
        break;
    }
  }
  return changed;
}

/// When an option or basic behavior ran, as tick numbers (Impl::tickNumber; 0 = never): whether it
/// is active in this tick or was in the previous one follows without clearing flags at each tick.
struct Activity {
  std::uint64_t lastTick = 0;      // the last tick it ran in
  std::uint64_t previousTick = 0;  // the tick it ran in before that
};

struct BasicBehavior {
  std::function<void()> execute;
  Callback executeFn = nullptr;
  void* executeContext = nullptr;
  std::function<void()> parametersChanged;
  std::vector<BBParam> params;
  bool decimalParamsOnly = true;  // callBehavior() writes and records them without a type switch
  BasicBehaviorInfo info;
  Activity activity;
  TimeMs timeActivated = 0;
  TimeMs timeOfExecution = 0;
};

struct Enumeration {
  EnumerationInfo info;
  // The element values, for the out-of-range check of enumerated inputs (set at load).
  std::vector<int> values;  // sorted, unique
  bool dense = false;       // values are exactly values.front() .. values.back()
  bool contains(int v) const {
    if (dense) return v >= values.front() && v <= values.back();
    return std::binary_search(values.begin(), values.end(), v);
  }
};

// ORDER ACTION: the assignments first (executeOption tests `kind <= AssignE`).
enum class ActionKind : std::uint8_t { AssignD, AssignB, AssignE, CallOption, CallBB };

/// What an action is, for the load-time analyses (the option graph, activation
/// capacity); its code is part of its state's body.
struct Action {
  ActionKind kind;
  std::int32_t target;   // output symbol, option or basic behavior
};

struct State {
  int option = -1;
  std::uint32_t firstAction = 0, actionCount = 0;
  std::uint32_t body = 0;  // the actions as one program (code of actionCount > 0)
  std::uint32_t decision = 0;
  /// Options called from this state's actions (for action_done), into Impl::stateChildren.
  std::uint32_t firstChild = 0, childCount = 0;
  int coop = -1;  // index into Impl::coopStates
  bool target = false;
  // run-time
  TimeMs timeEntered = 0;
  TimeMs stateTime = 0;
  bool conflict = false;
};

// Hot fields first: a tick touches only the first cache line of an option.
struct Option {
  int firstState = 0, stateCount = 0;
  int initialState = 0;  // global state index
  int firstParam = 0, paramCount = 0;
  // run-time
  int activeState = 0;  // global state index
  Activity activity;
  TimeMs timeActivated = 0;
  TimeMs timeOfExecution = 0;
  std::vector<SymbolType> paramTypes;
  OptionInfo info;
  /// Everything this option's own code uses is registered (false only after a
  /// load with LoadOptions::agents that did not need it).
  bool bound = true;
  /// bound, and so is every option it reaches: it may run.
  bool runnable = true;
};

struct CoopState {
  int state = -1;
  bool capacity = false;
  int number = 0;
  int executing = 0, entering = 0, inOption = 0, highestPriority = 0;
  bool enteringFlag = false;
  int enterCount = 0;
};

struct Agent {
  std::string name;
  int rootOption = -1;
};

/// A root action: like Action but with its own code (constant parameter values
/// that the debug API may change).
struct RootAction {
  ActionKind kind;
  std::int32_t target;
  std::uint32_t code;
};

/// Lower-case hex SHA-256 of `data` (digest.cpp).
std::string sha256Hex(std::string_view data);

struct Engine::Impl {
  ErrorHandler* errors = nullptr;

  // ---- registries (filled by registration and the loader)
  std::vector<Enumeration> enumerations;
  std::unordered_map<std::string, int> enumerationByName;
  std::vector<InputSymbol> inputs;
  std::unordered_map<std::string, int> inputByName[3];  // per SymbolType
  // Per input symbol, the element values of its enumeration when they are one range (set at
  // load; empty, lo > hi, otherwise): the check of every enumerated read in one small array.
  struct ElementRange {
    int lo = 1, hi = 0;
  };
  std::vector<ElementRange> inputElementRanges;
  std::vector<OutputSymbol> outputs;
  std::unordered_map<std::string, int> outputByName[3];
  std::vector<BasicBehavior> behaviors;
  std::unordered_map<std::string, int> behaviorByName;
  std::vector<std::unique_ptr<std::function<double()>>> heldDecimalFns;
  std::vector<std::unique_ptr<std::function<bool()>>> heldBooleanFns;
  std::vector<std::unique_ptr<std::function<int()>>> heldEnumFns;
  std::vector<std::shared_ptr<void>> held;  // host std::function pairs behind context pointers
  std::vector<Diagnostic> registrationErrors;

  // ---- the loaded behavior
  bool loaded = false;
  bool loadAttempted = false;
  std::vector<Instr> code;
  std::deque<double> fusedConstants;  // InputFnArgs* and SelectVarB constants; a deque: their addresses stay
  std::vector<Option> options;
  std::unordered_map<std::string, int> optionByName;
  std::vector<State> states;
  std::vector<Action> actions;
  std::vector<int> stateChildren;
  std::vector<double> paramValues;  // all option parameter storage
  std::vector<CoopState> coopStates;
  std::vector<Agent> agents;
  std::vector<std::uint8_t> modReported;  // per code index: "modulo by zero" already reported

  // ---- run-time state
  std::vector<double> stack;
  std::size_t sp = 0;
  int gotoState = -1, gotoLeaf = -1;  // result of the last decision program
  // Counts execute() calls from 1: a new tick makes every output's setInTick and every
  // option's and basic behavior's activity stale at once, instead of a loop clearing flags.
  std::uint64_t tickNumber = 1;
  // Depth and activation node of the options and basic behaviors that the running state body calls.
  int bodyDepth = 0, bodyNode = -1;
  TimeMs now = 0;
  int selectedAgent = -1;
  std::vector<RootAction> rootActions;
  std::vector<Instr> rootCode;  // parameter constants of root actions
  int agentPriority = 0;
  int synchronizationTicks = 0;
  bool errorsOccurred = false;      // behavior errors (and failed loads)
  bool hostErrorsOccurred = false;  // host-API misuse
  std::size_t runtimeErrors = 0;

  // ---- debugging
  bool recordActivation = true;
  bool profilingRequested = false;  // setProfiling()
  bool profiling = false;           // ActivationNode::timeNs: requested and recording the tree
  TickObserver* observer = nullptr;
  ActivationGraph graph;

  // registry.cpp
  bool checkRegistrationOpen(const char* what, std::string_view name);
  void registrationError(std::string code, std::string message);
  int enumerationFor(std::string_view name, bool create);
  bool addInput(std::string_view name, SymbolType type, std::string_view enumeration,
                BindingKind kind, const void* variable, void* getter, void* context);
  bool addInputParam(std::string_view symbol, std::string_view param, SymbolType type,
                     std::string_view enumeration, void* variable);
  bool addOutput(std::string_view name, SymbolType type, std::string_view enumeration,
                 BindingKind kind, void* variable, void* setter, void* getter, void* context);
  int findInputForParams(std::string_view symbol) const;
  bool addBBParam(std::string_view behavior, std::string_view param, SymbolType type,
                  std::string_view enumeration, void* variable);

  // loader.cpp
  LoadResult load(std::string_view ic, const LoadOptions& options);
  /// Sets Option::runnable from Option::bound over the (loop-free) option graph.
  void markRunnableOptions();

  // eval.cpp
  /// Runs `code` from `pc` until End (values stay on the stack) or Goto (sets gotoState/gotoLeaf).
  /// Decision trees run in run<kDecisionCode>, state bodies in run<kBodyCode>: two copies of the
  /// interpreter loop, each with its own dispatch jumps. Each copy's jumps then see only the
  /// instruction sequences of one kind of code and predict better (1.5-3 % of the driver's
  /// time), and a profile tells the two kinds apart.
  template <int Kind>
  void run(std::uint32_t pc);
  static constexpr int kDecisionCode = 0, kBodyCode = 1;
  double readInput(int symbol, const double* args);
  /// The value of an input symbol whose parameters are written; `changed`: one of them changed.
  double readWrittenInput(int symbol, bool changed);
  /// Value `v` of enumerated input `symbol` is no element of its enumeration:
  /// a message, once per symbol and value.
  void reportEnumeratedOutOfRange(int symbol, int v);
  /// Reports `v` read from enumerated input `symbol` if it is no element of its enumeration.
  void checkEnumeratedInput(int symbol, int v) {
    const ElementRange& r = inputElementRanges[static_cast<std::size_t>(symbol)];
    if (v >= r.lo && v <= r.hi) return;  // the common case
    if (!enumerations[inputs[symbol].enumeration].contains(v)) reportEnumeratedOutOfRange(symbol, v);
  }
  /// Fills Enumeration::values / dense and inputElementRanges (the elements are fixed from
  /// load() on).
  void indexEnumerationValues();
  double readOutput(int symbol) const;
  void writeOutput(int symbol, double value);
  /// Whether `s` was assigned in the current (or, between ticks, the last) tick.
  bool wasSet(const OutputSymbol& s) const { return s.setInTick == tickNumber; }
  /// Whether it ran in the current (or, between ticks, the last) tick: isActive of engine.md §4
  /// during a tick, and what the last tick ran between ticks.
  bool ranInTick(const Activity& a) const { return a.lastTick == tickNumber; }
  /// Whether it ran in the tick before the current one (wasActive of engine.md §4, during a tick).
  bool ranInPreviousTick(const Activity& a) const {
    return (a.lastTick == tickNumber ? a.previousTick : a.lastTick) == tickNumber - 1;
  }
  void markRan(Activity& a) const {
    if (a.lastTick != tickNumber) a.previousTick = a.lastTick, a.lastTick = tickNumber;
  }
  // After a restore or an adoption, between ticks: `ran` in the last tick or not.
  void setRanInLastTick(Activity& a, bool ran) const { a = {ran ? tickNumber : 0, 0}; }
  void setWasSet(OutputSymbol& s, bool set) { s.setInTick = set ? tickNumber : 0; }
  /// Turns Assign instructions to outputs bound to host variables into AssignVar* (after load).
  void specializeAssignments();
  bool actionDone(int state) const;

  // engine.cpp
  void execute(TimeMs now);
  void runRootAction(const RootAction& r);
  /// Calls option `target` with the parameter values `args` (declaration order); `args` null:
  /// the parameters are written already (SetOptionParam).
  void callOption(int target, const double* args, int depth, int parentNode);
  /// The same for a basic behavior; with `args` null, `changed` says whether a written
  /// parameter changed (SetParam*).
  void callBehavior(int target, const double* args, int depth, int parentNode, bool changed = false);
  // `wasActive`: the option ran in the previous tick (decided by callOption()).
  void executeOption(int option, int depth, int parentNode, bool wasActive);
  void executeOptionTimed(int option, int depth, int parentNode, bool wasActive);
  static void callBasicBehavior(BasicBehavior& b);
  void executeBasicBehavior(int behavior, int depth, int parentNode);
  void installAgentRoot();
  std::uint32_t appendRootDefaults(ActionKind kind, int target);
  void reserveActivationCapacity();
  void clearActivity();
  void reportError(std::string code, std::string message);
  /// A host-API misuse: sets hostErrorsOccurred, never errorsOccurred.
  void reportHostError(std::string code, std::string message);
  void reportMessage(std::string code, std::string message);

  // team.cpp
  bool coopCheck(int state);
};

// Inline: they run for every assignment, output read and action_done of a tick.
inline double Engine::Impl::readOutput(int symbol) const {
  const OutputSymbol& s = outputs[symbol];
  switch (s.store) {
    case OutputStore::Internal: return s.internalValue;
    case OutputStore::VariableD: return *static_cast<const double*>(s.variable);
    case OutputStore::VariableB: return *static_cast<const bool*>(s.variable) ? 1 : 0;
    case OutputStore::VariableE: return *static_cast<const int*>(s.variable);
    case OutputStore::SetterD: return reinterpret_cast<DecimalGetter>(s.getter)(s.context);
    case OutputStore::SetterB: return reinterpret_cast<BooleanGetter>(s.getter)(s.context) ? 1 : 0;
    case OutputStore::SetterE: return reinterpret_cast<EnumeratedGetter>(s.getter)(s.context);
  }
  return 0;
}

// The stores of an output bound to a host variable of its type, the value normalised to the
// type (writeOutput() and the AssignVar* instructions).
inline void storeVariableD(OutputSymbol& o, double v) { o.lastValue = *static_cast<double*>(o.variable) = v; }
inline void storeVariableB(OutputSymbol& o, double v) {
  const bool b = v != 0;
  *static_cast<bool*>(o.variable) = b;
  o.lastValue = b ? 1 : 0;
}
inline void storeVariableE(OutputSymbol& o, double v) {
  const int e = static_cast<int>(v);
  *static_cast<int*>(o.variable) = e;
  o.lastValue = e;
}

inline void Engine::Impl::writeOutput(int symbol, double value) {
  OutputSymbol& s = outputs[symbol];
  setWasSet(s, true);
  // Normalised to the symbol's type, so internal storage holds what a host variable would.
  switch (s.store) {
    case OutputStore::VariableD: storeVariableD(s, value); return;
    case OutputStore::VariableB: storeVariableB(s, value); return;
    case OutputStore::VariableE: storeVariableE(s, value); return;
    case OutputStore::SetterD:
      s.lastValue = value;
      reinterpret_cast<DecimalSetter>(s.setter)(s.context, value);
      return;
    case OutputStore::SetterB:
      s.lastValue = value != 0 ? 1 : 0;
      reinterpret_cast<BooleanSetter>(s.setter)(s.context, value != 0);
      return;
    case OutputStore::SetterE:
      s.lastValue = static_cast<int>(value);
      reinterpret_cast<EnumeratedSetter>(s.setter)(s.context, static_cast<int>(value));
      return;
    case OutputStore::Internal:
      if (s.type == SymbolType::Boolean) value = value != 0 ? 1 : 0;
      else if (s.type == SymbolType::Enumerated) value = static_cast<int>(value);
      s.lastValue = s.internalValue = value;
      return;
  }
}

// action_done (§5.4): some option called from the state ran in the previous
// tick and its active state is a target state.
inline bool Engine::Impl::actionDone(int state) const {
  const State& st = states[state];
  for (std::uint32_t i = st.firstChild; i < st.firstChild + st.childCount; ++i) {
    const Option& o = options[stateChildren[i]];
    if (ranInPreviousTick(o.activity) && states[o.activeState].target) return true;
  }
  return false;
}

}  // namespace xabsl
