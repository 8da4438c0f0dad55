// Cooperative states and team messages (engine.md §9, 2024 engine).
#include "engine_impl.h"

namespace xabsl {

bool Engine::Impl::coopCheck(int state) {
  CoopState& c = coopStates[states[state].coop];
  if (c.capacity) {  // §9.3, rules in this order
    if (c.executing >= c.number) {
      c.enteringFlag = true;
      return false;
    }
    if (c.executing + c.entering >= c.number) {
      if (c.highestPriority > agentPriority) {
        c.enteringFlag = true;
        return false;
      }
      if (c.highestPriority == agentPriority) {
        const Option& o = options[states[state].option];
        reportMessage("capacity-conflict", "conflict at capacity state '" +
                                               o.info.states[state - o.firstState].name + "' of option '" +
                                               o.info.name + "': another agent with the same priority is entering");
        return false;
      }
    }
    if (c.enterCount < synchronizationTicks) {
      c.enteringFlag = true;
      return false;
    }
    return true;
  }
  // §9.4 synchronized
  c.enteringFlag = true;
  return c.inOption + 1 >= c.number && c.executing + c.entering == c.inOption &&
         c.enterCount > synchronizationTicks / 2;
}

void Engine::setAgentPriority(int p) { impl_->agentPriority = p; }
void Engine::setSynchronizationTicks(int t) { impl_->synchronizationTicks = t; }
int Engine::cooperativeStateCount() const { return static_cast<int>(impl_->coopStates.size()); }

void Engine::prepareIncomingMessages() {
  for (auto& c : impl_->coopStates) {
    c.executing = c.entering = c.inOption = 0;
    c.enterCount = c.enteringFlag ? c.enterCount + 1 : 0;
    c.enteringFlag = false;
  }
}

void Engine::processIncomingMessage(const TeamMessage& m) {
  auto& cs = impl_->coopStates;
  auto valid = [&](int id) { return id >= 0 && id < static_cast<int>(cs.size()); };
  for (int id : m.coopStatesExecuted)
    if (valid(id)) cs[id].executing += 1;
  for (int id : m.coopStatesEntering)
    if (valid(id)) {
      if (cs[id].entering == 0 || m.agentPriority > cs[id].highestPriority) cs[id].highestPriority = m.agentPriority;
      cs[id].entering += 1;
    }
  for (int id : m.coopStatesOptionExecuted)
    if (valid(id)) cs[id].inOption += 1;
}

void Engine::generateOutgoingMessage(TeamMessage& m) const {
  m.coopStatesExecuted.clear();
  m.coopStatesEntering.clear();
  m.coopStatesOptionExecuted.clear();
  // Capacity for every id once, so a host reusing `m` stops allocating after the first tick.
  std::size_t n = impl_->coopStates.size();
  m.coopStatesExecuted.reserve(n);
  m.coopStatesEntering.reserve(n);
  m.coopStatesOptionExecuted.reserve(n);
  for (int i = 0; i < static_cast<int>(impl_->coopStates.size()); ++i) {
    const CoopState& c = impl_->coopStates[i];
    const Option& o = impl_->options[impl_->states[c.state].option];
    if (!impl_->ranInTick(o.activity)) continue;
    m.coopStatesOptionExecuted.push_back(i);
    if (o.activeState == c.state) m.coopStatesExecuted.push_back(i);
    else if (c.enteringFlag) m.coopStatesEntering.push_back(i);
  }
  m.agentPriority = impl_->agentPriority;
}

}  // namespace xabsl
