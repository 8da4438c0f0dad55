// Expression and decision-tree evaluation (engine.md §5.1, §6.3, §7, §8):
// one switch loop over the instruction array of engine_impl.h.
#include <cmath>
#include <limits>

#include "engine_impl.h"

namespace xabsl {

double Engine::Impl::readInput(int symbol, const double* args) {
  InputSymbol& s = inputs[symbol];
  // Parameters are written on every read; the callback runs if one changed (§6.3).
  bool changed = false;
  for (std::size_t i = 0; i < s.params.size(); ++i) {
    const InputParam& p = s.params[i];
    switch (p.type) {
      case SymbolType::Decimal: {
        double* v = static_cast<double*>(p.variable);
        if (*v != args[i]) changed = true;
        *v = args[i];
        break;
      }
      case SymbolType::Boolean: {
        bool* v = static_cast<bool*>(p.variable);
        bool n = args[i] != 0;
        if (*v != n) changed = true;
        *v = n;
        break;
      }
      case SymbolType::Enumerated: {
        int* v = static_cast<int*>(p.variable);
        int n = static_cast<int>(args[i]);
        if (*v != n) changed = true;
        *v = n;
        break;
      }
    }
  }
  if (changed && s.parametersChanged) s.parametersChanged();
  if (s.kind == BindingKind::Variable) {
    switch (s.type) {
      case SymbolType::Decimal: return *static_cast<const double*>(s.variable);
      case SymbolType::Boolean: return *static_cast<const bool*>(s.variable) ? 1 : 0;
      case SymbolType::Enumerated: return *static_cast<const int*>(s.variable);
    }
  }
  switch (s.type) {
    case SymbolType::Decimal: return reinterpret_cast<DecimalGetter>(s.getter)(s.context);
    case SymbolType::Boolean: return reinterpret_cast<BooleanGetter>(s.getter)(s.context) ? 1 : 0;
    case SymbolType::Enumerated: return reinterpret_cast<EnumeratedGetter>(s.getter)(s.context);
  }
  return 0;
}

double Engine::Impl::readOutput(int symbol) const {
  const OutputSymbol& s = outputs[symbol];
  switch (s.kind) {
    case BindingKind::Internal: return s.internalValue;
    case BindingKind::Variable:
      switch (s.type) {
        case SymbolType::Decimal: return *static_cast<const double*>(s.variable);
        case SymbolType::Boolean: return *static_cast<const bool*>(s.variable) ? 1 : 0;
        case SymbolType::Enumerated: return *static_cast<const int*>(s.variable);
      }
      break;
    case BindingKind::Function:
      switch (s.type) {
        case SymbolType::Decimal: return reinterpret_cast<DecimalGetter>(s.getter)(s.context);
        case SymbolType::Boolean: return reinterpret_cast<BooleanGetter>(s.getter)(s.context) ? 1 : 0;
        case SymbolType::Enumerated: return reinterpret_cast<EnumeratedGetter>(s.getter)(s.context);
      }
      break;
  }
  return 0;
}

void Engine::Impl::writeOutput(int symbol, double value) {
  OutputSymbol& s = outputs[symbol];
  // Normalise to the symbol's type so internal storage matches what a host variable would hold.
  if (s.type == SymbolType::Boolean) value = value != 0 ? 1 : 0;
  else if (s.type == SymbolType::Enumerated) value = static_cast<int>(value);
  s.activeValueWasSet = true;
  s.lastValue = value;
  switch (s.kind) {
    case BindingKind::Internal: s.internalValue = value; return;
    case BindingKind::Variable:
      switch (s.type) {
        case SymbolType::Decimal: *static_cast<double*>(s.variable) = value; return;
        case SymbolType::Boolean: *static_cast<bool*>(s.variable) = value != 0; return;
        case SymbolType::Enumerated: *static_cast<int*>(s.variable) = static_cast<int>(value); return;
      }
      return;
    case BindingKind::Function:
      switch (s.type) {
        case SymbolType::Decimal: reinterpret_cast<DecimalSetter>(s.setter)(s.context, value); return;
        case SymbolType::Boolean: reinterpret_cast<BooleanSetter>(s.setter)(s.context, value != 0); return;
        case SymbolType::Enumerated:
          reinterpret_cast<EnumeratedSetter>(s.setter)(s.context, static_cast<int>(value));
          return;
      }
      return;
  }
}

// action_done (§5.4): some option called from the state ran in the previous
// tick and its active state is a target state.
bool Engine::Impl::actionDone(int state) const {
  const State& st = states[state];
  for (std::uint32_t i = st.firstChild; i < st.firstChild + st.childCount; ++i) {
    const Option& o = options[stateChildren[i]];
    if (o.wasActive && states[o.activeState].target) return true;
  }
  return false;
}

namespace {
bool fitsInt(double v) {
  return v > static_cast<double>(std::numeric_limits<int>::min()) - 1.0 &&
         v < static_cast<double>(std::numeric_limits<int>::max()) + 1.0;
}
}  // namespace

void Engine::Impl::run(std::uint32_t pc, const std::vector<Instr>& program) {
  double* base = stack.data();
  double* s = base + sp;
  const Instr* ip = program.data() + pc;
  for (;;) {
    const Instr& in = *ip++;
    switch (in.op) {
      case Op::PushConst: *s++ = in.k; break;
      case Op::InputD:
      case Op::InputB:
      case Op::InputE: {
        std::size_t n = inputs[in.a].params.size();
        s -= n;
        // Host getters may not re-enter the engine, so the stack is stable here.
        double v = readInput(in.a, s);
        *s++ = v;
        break;
      }
      case Op::OutputD:
      case Op::OutputB:
      case Op::OutputE: *s++ = readOutput(in.a); break;
      case Op::Param: *s++ = paramValues[in.a]; break;
      case Op::StateTime: *s++ = static_cast<double>(states[in.a].stateTime); break;
      case Op::OptionTime: *s++ = static_cast<double>(options[in.a].timeOfExecution); break;
      case Op::ActionDone: *s++ = actionDone(in.a) ? 1 : 0; break;
      case Op::Conflict: *s++ = states[in.a].conflict ? 1 : 0; break;
      case Op::Add: s[-2] = s[-2] + s[-1]; --s; break;
      case Op::Sub: s[-2] = s[-2] - s[-1]; --s; break;
      case Op::Mul: s[-2] = s[-2] * s[-1]; --s; break;
      case Op::Div: s[-2] = s[-1] == 0 ? s[-2] / 1e-7 : s[-2] / s[-1]; --s; break;  // §8: no error
      case Op::Mod: {
        double a = s[-2], b = s[-1];
        --s;
        if (fitsInt(a) && fitsInt(b) && static_cast<int>(b) != 0) {
          int ia = static_cast<int>(a), ib = static_cast<int>(b);
          s[-1] = ib == -1 ? 0.0 : static_cast<double>(ia % ib);  // INT_MIN % -1 overflows
        } else {
          s[-1] = 0;
          if (!modReported[in.b]) {
            modReported[in.b] = 1;
            sp = static_cast<std::size_t>(s - base);
            reportMessage("modulo-by-zero",
                          "modulo with a divisor that truncates to 0 (or an operand outside the int range); the result is 0");
          }
        }
        break;
      }
      case Op::Eq: s[-2] = s[-2] == s[-1] ? 1 : 0; --s; break;
      case Op::Ne: s[-2] = s[-2] != s[-1] ? 1 : 0; --s; break;
      case Op::Lt: s[-2] = s[-2] < s[-1] ? 1 : 0; --s; break;
      case Op::Le: s[-2] = s[-2] <= s[-1] ? 1 : 0; --s; break;
      case Op::Gt: s[-2] = s[-2] > s[-1] ? 1 : 0; --s; break;
      case Op::Ge: s[-2] = s[-2] >= s[-1] ? 1 : 0; --s; break;
      case Op::EnumEq: s[-2] = static_cast<int>(s[-2]) == static_cast<int>(s[-1]) ? 1 : 0; --s; break;
      case Op::Not: s[-1] = s[-1] != 0 ? 0 : 1; break;
      case Op::JumpIfFalseKeep:
        if (s[-1] == 0) ip += in.a;
        else --s;
        break;
      case Op::JumpIfTrueKeep:
        if (s[-1] != 0) ip += in.a;
        else --s;
        break;
      case Op::JumpIfFalsePop:
        if (*--s == 0) ip += in.a;
        break;
      case Op::Jump: ip += in.a; break;
      case Op::Goto:
        gotoState = in.a;
        gotoLeaf = in.b;
        sp = static_cast<std::size_t>(s - base);
        return;
      case Op::End: sp = static_cast<std::size_t>(s - base); return;
    }
  }
}

}  // namespace xabsl
