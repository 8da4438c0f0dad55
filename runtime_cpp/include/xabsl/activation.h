// Debug data model: the activation tree of the last tick and static
// descriptions of the loaded behavior (engine.md §2.10).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "xabsl/types.h"

namespace xabsl {

/// One executed option or basic behavior in the last tick, in pre-order.
struct ActivationNode {
  enum class Kind : std::uint8_t { Option, BasicBehavior };
  Kind kind = Kind::Option;
  /// Option index (Engine::optionInfo) or basic-behavior index (Engine::basicBehaviorInfo).
  int index = -1;
  /// 0 for root actions.
  int depth = 0;
  /// Index of the parent node in ActivationGraph::nodes, -1 for root actions.
  int parent = -1;
  /// Time since the behavior was activated (option_time), ms.
  TimeMs behaviorTime = 0;
  // ---- options only ----
  /// Active state after the decision (index into OptionInfo::states).
  int activeState = -1;
  /// State active before this tick's decision (the initial state on activation).
  int previousState = -1;
  /// Time since the active state was entered (state_time), ms.
  TimeMs stateTime = 0;
  /// Which leaf of the decision tree fired: leaves ("t STATE") of a state's tree are
  /// numbered 0, 1, ... in IC (pre-)order; the common decision's copy comes first.
  int decisionLeaf = -1;
  /// The state the decision tree asked for (differs from activeState when a
  /// cooperative state refused entry).
  int decisionTarget = -1;
  /// True if the option changed its state in this tick.
  bool transitioned = false;
  /// Parameter values after passing: ActivationGraph::values[firstValue .. firstValue+valueCount).
  /// Order = declaration order (OptionInfo::parameters / BasicBehaviorInfo::parameters);
  /// booleans as 0/1, enumerated values as their integer.
  std::uint32_t firstValue = 0;
  std::uint32_t valueCount = 0;
  /// Wall time of this node's execution in this tick, children included, in
  /// nanoseconds (std::chrono::steady_clock); 0 unless Engine::setProfiling(true).
  /// For display only: it is not part of saveState(), traces or any digest.
  std::int64_t timeNs = 0;
};

/// The activation tree of the last execute() (valid until the next one).
struct ActivationGraph {
  std::vector<ActivationNode> nodes;
  std::vector<double> values;
  /// Time passed to the execute() that produced this graph.
  TimeMs now = 0;
};

/// A parameter of an option, basic behavior or input symbol.
struct ParameterInfo {
  std::string name;
  SymbolType type = SymbolType::Decimal;
  /// Enumeration index (Engine::enumerationInfo) for enumerated parameters, else -1.
  int enumeration = -1;
};

struct StateInfo {
  std::string name;
  bool target = false;
  enum class Coop : std::uint8_t { Normal, Capacity, Synchronized };
  Coop coop = Coop::Normal;
  /// Capacity / minimum number of agents for cooperative states.
  int coopNumber = 0;
  /// Id in team messages for cooperative states, else -1.
  int coopId = -1;
};

struct OptionInfo {
  std::string name;
  std::vector<ParameterInfo> parameters;
  std::vector<StateInfo> states;
  int initialState = 0;
};

struct BasicBehaviorInfo {
  std::string name;
  std::vector<ParameterInfo> parameters;
};

struct EnumerationInfo {
  std::string name;
  std::vector<std::pair<std::string, int>> elements;
  bool internal = false;
};

struct OutputSymbolInfo {
  std::string name;
  SymbolType type = SymbolType::Decimal;
  int enumeration = -1;
  /// Created by the loader from the IC's internal-symbol list.
  bool internal = false;
};

struct InputSymbolInfo {
  std::string name;
  SymbolType type = SymbolType::Decimal;
  int enumeration = -1;
  std::vector<ParameterInfo> parameters;
};

}  // namespace xabsl
