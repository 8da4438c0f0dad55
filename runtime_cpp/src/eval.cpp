// Expression and decision-tree evaluation (engine.md §5.1, §6.3, §7, §8):
// one switch loop over the instruction array of engine_impl.h.
#include <cmath>
#include <limits>

#include "engine_impl.h"

// Dispatch in the style of Lua's lvm.c: one body that compiles as a switch or,
// with GCC/Clang, as a computed-goto table (one indirect jump per instruction
// site, which predicts much better than the single jump of a switch).
#if defined(__GNUC__) && !defined(XABSL_NO_COMPUTED_GOTO)
#define XABSL_COMPUTED_GOTO 1
#define vmdispatch(o) goto* table[static_cast<int>(o)];
#define vmcase(l) L_##l:
#define vmbreak \
  ++ip;         \
  goto* table[static_cast<int>(ip->op)]
#pragma GCC diagnostic ignored "-Wpedantic"  // computed goto is a GNU extension
#else
#define XABSL_COMPUTED_GOTO 0
#define vmdispatch(o) switch (o)
#define vmcase(l) case Op::l:
#define vmbreak break
#endif

namespace xabsl {

double Engine::Impl::readInput(int symbol, const double* args) {
  InputSymbol& s = inputs[symbol];
  // Parameters are passed on every read; the callback runs if one changed (§6.3).
  bool changed = false;
  if (s.decimalParamsOnly) {  // the common case, without a type switch per parameter
    for (std::size_t i = 0, n = s.params.size(); i < n; ++i) {
      changed |= writeDecimalParameter(*static_cast<double*>(s.params[i].variable), args[i]);
    }
  } else {
    changed = writeMixedParameters(s.params, args);
  }
  return readWrittenInput(symbol, changed);
}

double Engine::Impl::readWrittenInput(int symbol, bool changed) {
  InputSymbol& s = inputs[symbol];
  if (changed && s.parametersChanged) s.parametersChanged();
  if (s.kind == BindingKind::Function) {  // input functions are the common case here
    switch (s.type) {
      case SymbolType::Decimal: return reinterpret_cast<DecimalGetter>(s.getter)(s.context);
      case SymbolType::Boolean: return reinterpret_cast<BooleanGetter>(s.getter)(s.context) ? 1 : 0;
      case SymbolType::Enumerated: return reinterpret_cast<EnumeratedGetter>(s.getter)(s.context);
    }
  }
  switch (s.type) {
    case SymbolType::Decimal: return *static_cast<const double*>(s.variable);
    case SymbolType::Boolean: return *static_cast<const bool*>(s.variable) ? 1 : 0;
    case SymbolType::Enumerated: return *static_cast<const int*>(s.variable);
  }
  return 0;
}

namespace {
// Distinct out-of-range values reported per symbol; a host that returns noise
// gets one last message instead of unbounded memory.
constexpr std::size_t kMaxReportedValues = 16;
}  // namespace

void Engine::Impl::reportEnumeratedOutOfRange(int symbol, int v) {
  InputSymbol& in = inputs[symbol];
  if (in.reportedValues.size() > kMaxReportedValues) return;
  if (std::find(in.reportedValues.begin(), in.reportedValues.end(), v) != in.reportedValues.end()) return;
  in.reportedValues.push_back(v);
  const Enumeration& en = enumerations[in.enumeration];
  std::string message = "enumerated input symbol '" + in.name + "' has the value " + std::to_string(v) +
                        ", which is no element of enumeration '" + en.info.name +
                        "'; comparisons with its elements are false";
  if (in.reportedValues.size() > kMaxReportedValues)
    message += " (further out-of-range values of this symbol are not reported)";
  Diagnostic d;
  d.severity = Diagnostic::Severity::Message;
  d.origin = Diagnostic::Origin::Host;
  d.code = "enumerated-value-out-of-range";
  d.message = std::move(message);
  if (errors) errors->onMessage(d);
}

void Engine::Impl::indexEnumerationValues() {
  for (Enumeration& en : enumerations) {
    en.values.clear();
    for (const auto& el : en.info.elements) en.values.push_back(el.second);
    std::sort(en.values.begin(), en.values.end());
    en.values.erase(std::unique(en.values.begin(), en.values.end()), en.values.end());
    en.dense = !en.values.empty() &&
               static_cast<long long>(en.values.back()) - en.values.front() + 1 ==
                   static_cast<long long>(en.values.size());
  }
  inputElementRanges.assign(inputs.size(), ElementRange{});
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    if (inputs[i].type != SymbolType::Enumerated || inputs[i].enumeration < 0) continue;
    const Enumeration& en = enumerations[inputs[i].enumeration];
    if (en.dense) inputElementRanges[i] = {en.values.front(), en.values.back()};
  }
}

namespace {
bool fitsInt(double v) {
  return v > static_cast<double>(std::numeric_limits<int>::min()) - 1.0 &&
         v < static_cast<double>(std::numeric_limits<int>::max()) + 1.0;
}
}  // namespace

void Engine::Impl::specializeAssignments() {
  for (std::size_t j = 0; j < code.size(); ++j) {
    Instr& in = code[j];
    if (in.op != Op::Assign || in.a < 0) continue;  // < 0: unregistered, in an option that cannot run
    OutputSymbol& o = outputs[in.a];
    const bool oneInstruction = in.b == 1;
    Op op = in.op;
    switch (o.store) {
      case OutputStore::VariableD: op = Op::AssignVarD; break;
      case OutputStore::VariableB: op = Op::AssignVarB; break;
      case OutputStore::VariableE: op = Op::AssignVarE; break;
      default: continue;  // setters and internal storage: writeOutput()
    }
    in.op = op;
    in.ptr = &o;  // the registry is complete: outputs do not move any more
    if (!oneInstruction) continue;
    Op& value = code[j - 1].op;
    if (value == Op::PushConst)
      value = op == Op::AssignVarD   ? Op::AssignConstVarD
              : op == Op::AssignVarB ? Op::AssignConstVarB
                                     : Op::AssignConstVarE;
    else if (value == Op::InputVarD && op == Op::AssignVarD)
      value = Op::AssignInputVarD;
    else if (value == Op::InputVarE && op == Op::AssignVarE)
      value = Op::AssignInputVarE;
  }
}

namespace {
// The output an AssignVar* instruction names.
inline OutputSymbol& assigned(const Instr& in) { return *static_cast<OutputSymbol*>(const_cast<void*>(in.ptr)); }
}  // namespace

template <int Kind>
void Engine::Impl::run(std::uint32_t pc) {
  double* base = stack.data();
  double* s = base + sp;
  const Instr* ip = code.data() + pc;  // the instruction being run; a jump adds its offset to it
#if XABSL_COMPUTED_GOTO
  // ORDER OP: one label per Op member, in declaration order.
  static const void* const dispatch[] = {
      &&L_PushConst, &&L_InputD, &&L_InputB, &&L_InputE, &&L_InputVarD, &&L_InputVarB, &&L_InputVarE,
      &&L_InputFnD, &&L_InputFnB, &&L_InputFnArgsD, &&L_InputFnArgsB, &&L_OutputD, &&L_OutputB, &&L_OutputE,
      &&L_Param, &&L_StateTime, &&L_OptionTime, &&L_ActionDone, &&L_Conflict, &&L_Add, &&L_Sub, &&L_Mul,
      &&L_Div, &&L_Mod, &&L_Eq, &&L_Ne, &&L_Lt, &&L_Le, &&L_Gt, &&L_Ge, &&L_AddK, &&L_SubK, &&L_MulK,
      &&L_DivK, &&L_EqK, &&L_NeK, &&L_LtK, &&L_LeK, &&L_GtK, &&L_GeK, &&L_AddV, &&L_SubV, &&L_MulV,
      &&L_EnumEq, &&L_EnumEqK, &&L_Not, &&L_JumpIfFalseKeep, &&L_JumpIfTrueKeep, &&L_JumpIfFalsePop, &&L_Jump,
      &&L_JumpUnlessEqK, &&L_JumpUnlessNeK, &&L_JumpUnlessLtK, &&L_JumpUnlessLeK, &&L_JumpUnlessGtK,
      &&L_JumpUnlessGeK, &&L_JumpUnlessEnumEqK, &&L_JumpIfTruePop, &&L_JumpUnlessVarB, &&L_SelectVarB,
      &&L_JumpUnlessActionDone, &&L_JumpUnlessVarEEqK, &&L_JumpUnlessStateTimeGtK, &&L_Goto, &&L_Assign,
      &&L_AssignVarD, &&L_AssignVarB, &&L_AssignVarE, &&L_AssignConstVarD, &&L_AssignConstVarB,
      &&L_AssignConstVarE, &&L_AssignInputVarD, &&L_AssignInputVarE, &&L_CallOption, &&L_CallBB,
      &&L_SetParamD, &&L_SetParamB, &&L_SetParamE, &&L_SetOptionParam, &&L_InputWrittenD, &&L_InputWrittenB,
      &&L_InputWrittenE, &&L_CallOptionWritten, &&L_CallBBWritten, &&L_CallOptionEnd,
      &&L_CallOptionWrittenEnd, &&L_End};
  static_assert(sizeof dispatch / sizeof dispatch[0] == static_cast<std::size_t>(Op::End) + 1,
                "dispatch table out of ORDER OP");
  const void* const* table = dispatch;
  asm("" : "+r"(table));  // keeps the table's address in a register instead of recomputing it per instruction
#endif
  for (;; ++ip) {  // with computed goto each case dispatches the next instruction itself
    vmdispatch(ip->op) {
      vmcase(PushConst) *s++ = ip->k; vmbreak;
      vmcase(InputD)
      vmcase(InputB) {
        s -= ip->b;
        // Host getters may not re-enter the engine, so the stack is stable here.
        double v = readInput(ip->a, s);
        *s++ = v;
        vmbreak;
      }
      vmcase(InputE) {
        s -= ip->b;
        int v = static_cast<int>(readInput(ip->a, s));
        checkEnumeratedInput(ip->a, v);
        *s++ = v;
        vmbreak;
      }
      vmcase(InputVarD) *s++ = *static_cast<const double*>(ip->ptr); vmbreak;
      vmcase(InputVarB) *s++ = *static_cast<const bool*>(ip->ptr) ? 1 : 0; vmbreak;
      vmcase(InputVarE) {
        int v = *static_cast<const int*>(ip->ptr);
        checkEnumeratedInput(ip->a, v);
        *s++ = v;
        vmbreak;
      }
      vmcase(InputFnD)
      vmcase(InputFnB) {
        const InputSymbol& in = *static_cast<const InputSymbol*>(ip->ptr);
        const std::size_t n = in.decimalParams.size();
        s -= n;
        for (std::size_t i = 0; i < n; ++i) writeDecimalParameter(*in.decimalParams[i], s[i]);  // no callback
        *s++ = ip->op == Op::InputFnD ? reinterpret_cast<DecimalGetter>(in.getter)(in.context)
                                       : reinterpret_cast<BooleanGetter>(in.getter)(in.context) ? 1 : 0;
        vmbreak;
      }
      vmcase(InputFnArgsD)
      vmcase(InputFnArgsB) {
        const InputSymbol& in = *static_cast<const InputSymbol*>(ip->ptr);
        const std::size_t n = in.decimalParams.size();
        // Read onto the stack first and written after, as the pushes and InputFn* would: an
        // argument's variable may be a parameter of this function.
        for (std::size_t i = 0; i < n; ++i) s[i] = *static_cast<const double*>(ip[1 + i].ptr);
        for (std::size_t i = 0; i < n; ++i) writeDecimalParameter(*in.decimalParams[i], s[i]);
        *s++ = ip->op == Op::InputFnArgsD ? reinterpret_cast<DecimalGetter>(in.getter)(in.context)
                                           : reinterpret_cast<BooleanGetter>(in.getter)(in.context) ? 1 : 0;
        ip += n;
        vmbreak;
      }
      vmcase(OutputD)
      vmcase(OutputB)
      vmcase(OutputE) *s++ = readOutput(ip->a); vmbreak;
      vmcase(Param) *s++ = paramValues[ip->a]; vmbreak;
      vmcase(StateTime) *s++ = static_cast<double>(states[ip->a].stateTime); vmbreak;
      vmcase(OptionTime) *s++ = static_cast<double>(options[ip->a].timeOfExecution); vmbreak;
      vmcase(ActionDone) *s++ = actionDone(ip->a) ? 1 : 0; vmbreak;
      vmcase(Conflict) *s++ = states[ip->a].conflict ? 1 : 0; vmbreak;
      vmcase(Add) s[-2] = s[-2] + s[-1]; --s; vmbreak;
      vmcase(Sub) s[-2] = s[-2] - s[-1]; --s; vmbreak;
      vmcase(Mul) s[-2] = s[-2] * s[-1]; --s; vmbreak;
      vmcase(Div) s[-2] = s[-1] == 0 ? s[-2] / 1e-7 : s[-2] / s[-1]; --s; vmbreak;  // §8: no error
      vmcase(Mod) {
        double a = s[-2], b = s[-1];
        --s;
        if (fitsInt(a) && fitsInt(b) && static_cast<int>(b) != 0) {
          int ia = static_cast<int>(a), ib = static_cast<int>(b);
          s[-1] = ib == -1 ? 0.0 : static_cast<double>(ia % ib);  // INT_MIN % -1 overflows
        } else {
          s[-1] = 0;
          if (!modReported[ip->b]) {
            modReported[ip->b] = 1;
            sp = static_cast<std::size_t>(s - base);
            reportMessage("modulo-by-zero",
                          "modulo with a divisor that truncates to 0 (or an operand outside the int range); the result is 0");
          }
        }
        vmbreak;
      }
      vmcase(Eq) s[-2] = s[-2] == s[-1] ? 1 : 0; --s; vmbreak;
      vmcase(Ne) s[-2] = s[-2] != s[-1] ? 1 : 0; --s; vmbreak;
      vmcase(Lt) s[-2] = s[-2] < s[-1] ? 1 : 0; --s; vmbreak;
      vmcase(Le) s[-2] = s[-2] <= s[-1] ? 1 : 0; --s; vmbreak;
      vmcase(Gt) s[-2] = s[-2] > s[-1] ? 1 : 0; --s; vmbreak;
      vmcase(Ge) s[-2] = s[-2] >= s[-1] ? 1 : 0; --s; vmbreak;
      vmcase(AddK) s[-1] = s[-1] + ip->k; vmbreak;
      vmcase(SubK) s[-1] = s[-1] - ip->k; vmbreak;
      vmcase(MulK) s[-1] = s[-1] * ip->k; vmbreak;
      vmcase(DivK) s[-1] = ip->k == 0 ? s[-1] / 1e-7 : s[-1] / ip->k; vmbreak;
      vmcase(AddV) s[-1] = s[-1] + *static_cast<const double*>(ip->ptr); vmbreak;
      vmcase(SubV) s[-1] = s[-1] - *static_cast<const double*>(ip->ptr); vmbreak;
      vmcase(MulV) s[-1] = s[-1] * *static_cast<const double*>(ip->ptr); vmbreak;
      vmcase(EqK) s[-1] = s[-1] == ip->k ? 1 : 0; vmbreak;
      vmcase(NeK) s[-1] = s[-1] != ip->k ? 1 : 0; vmbreak;
      vmcase(LtK) s[-1] = s[-1] < ip->k ? 1 : 0; vmbreak;
      vmcase(LeK) s[-1] = s[-1] <= ip->k ? 1 : 0; vmbreak;
      vmcase(GtK) s[-1] = s[-1] > ip->k ? 1 : 0; vmbreak;
      vmcase(GeK) s[-1] = s[-1] >= ip->k ? 1 : 0; vmbreak;
      vmcase(EnumEq) s[-2] = static_cast<int>(s[-2]) == static_cast<int>(s[-1]) ? 1 : 0; --s; vmbreak;
      vmcase(EnumEqK) s[-1] = static_cast<int>(s[-1]) == static_cast<int>(ip->k) ? 1 : 0; vmbreak;
      vmcase(Not) s[-1] = s[-1] != 0 ? 0 : 1; vmbreak;
      vmcase(JumpIfFalseKeep)
        if (s[-1] == 0) ip += ip->a;
        else --s;
        vmbreak;
      vmcase(JumpIfTrueKeep)
        if (s[-1] != 0) ip += ip->a;
        else --s;
        vmbreak;
      vmcase(JumpIfFalsePop)
        if (*--s == 0) ip += ip->a;
        vmbreak;
      vmcase(Jump) ip += ip->a; vmbreak;
      vmcase(JumpUnlessEqK) if (!(*--s == ip->k)) ip += ip->a; vmbreak;
      vmcase(JumpUnlessNeK) if (!(*--s != ip->k)) ip += ip->a; vmbreak;
      vmcase(JumpUnlessLtK) if (!(*--s < ip->k)) ip += ip->a; vmbreak;
      vmcase(JumpUnlessLeK) if (!(*--s <= ip->k)) ip += ip->a; vmbreak;
      vmcase(JumpUnlessGtK) if (!(*--s > ip->k)) ip += ip->a; vmbreak;
      vmcase(JumpUnlessGeK) if (!(*--s >= ip->k)) ip += ip->a; vmbreak;
      vmcase(JumpUnlessEnumEqK) if (static_cast<int>(*--s) != static_cast<int>(ip->k)) ip += ip->a; vmbreak;
      vmcase(JumpIfTruePop) if (*--s != 0) ip += ip->a; vmbreak;
      vmcase(JumpUnlessVarB) if (!*static_cast<const bool*>(ip->ptr)) ip += ip->a; vmbreak;
      vmcase(SelectVarB)
        *s++ = *static_cast<const double*>(*static_cast<const bool*>(ip->ptr) ? ip[1].ptr : ip[2].ptr);
        ip += 2;
        vmbreak;
      vmcase(JumpUnlessActionDone) if (!actionDone(ip->b)) ip += ip->a; vmbreak;
      // These two run the jump after them, which holds k and the offset.
      vmcase(JumpUnlessVarEEqK) {
        const int v = *static_cast<const int*>(ip->ptr);
        checkEnumeratedInput(ip->a, v);
        ++ip;
        if (v != static_cast<int>(ip->k)) ip += ip->a;
        vmbreak;
      }
      vmcase(JumpUnlessStateTimeGtK) {
        const double t = static_cast<double>(states[ip->a].stateTime);
        ++ip;
        if (!(t > ip->k)) ip += ip->a;
        vmbreak;
      }
      vmcase(Goto)
        gotoState = ip->a;
        gotoLeaf = ip->b;
        sp = static_cast<std::size_t>(s - base);
        return;
      vmcase(Assign) writeOutput(ip->a, *--s); vmbreak;  // immediately; last assignment wins (§7)
      // writeOutput() of the common stores, without looking the symbol and its store up.
      vmcase(AssignVarD) setWasSet(assigned(*ip), true); storeVariableD(assigned(*ip), *--s); vmbreak;
      vmcase(AssignVarB) setWasSet(assigned(*ip), true); storeVariableB(assigned(*ip), *--s); vmbreak;
      vmcase(AssignVarE) setWasSet(assigned(*ip), true); storeVariableE(assigned(*ip), *--s); vmbreak;
      // The fused ones skip the AssignVar* after them, which names the output.
      vmcase(AssignConstVarD) ++ip; setWasSet(assigned(*ip), true); storeVariableD(assigned(*ip), ip[-1].k); vmbreak;
      vmcase(AssignConstVarB) ++ip; setWasSet(assigned(*ip), true); storeVariableB(assigned(*ip), ip[-1].k); vmbreak;
      vmcase(AssignConstVarE) ++ip; setWasSet(assigned(*ip), true); storeVariableE(assigned(*ip), ip[-1].k); vmbreak;
      vmcase(AssignInputVarD) {
        const double v = *static_cast<const double*>(ip->ptr);
        ++ip;
        setWasSet(assigned(*ip), true);
        storeVariableD(assigned(*ip), v);
        vmbreak;
      }
      vmcase(AssignInputVarE) {
        const int v = *static_cast<const int*>(ip->ptr);
        checkEnumeratedInput(ip->a, v);
        ++ip;
        setWasSet(assigned(*ip), true);
        storeVariableE(assigned(*ip), v);
        vmbreak;
      }
      vmcase(CallOption)
        s -= ip->b;
        sp = static_cast<std::size_t>(s - base);  // the callee's code runs above the caller's values
        callOption(ip->a, s, bodyDepth, bodyNode);
        vmbreak;
      vmcase(CallBB)
        s -= ip->b;
        sp = static_cast<std::size_t>(s - base);
        callBehavior(ip->a, s, bodyDepth, bodyNode);
        vmbreak;
      vmcase(SetParamD) {
        const bool changed = writeDecimalParameter(*static_cast<double*>(const_cast<void*>(ip->ptr)), *--s);
        s[-1] = s[-1] != 0 || changed ? 1 : 0;
        vmbreak;
      }
      vmcase(SetParamB) {
        const bool changed = writeBooleanParameter(*static_cast<bool*>(const_cast<void*>(ip->ptr)), *--s);
        s[-1] = s[-1] != 0 || changed ? 1 : 0;
        vmbreak;
      }
      vmcase(SetParamE) {
        const bool changed = writeEnumeratedParameter(*static_cast<int*>(const_cast<void*>(ip->ptr)), *--s);
        s[-1] = s[-1] != 0 || changed ? 1 : 0;
        vmbreak;
      }
      vmcase(SetOptionParam) writeDecimalParameter(paramValues[ip->a], *--s); vmbreak;  // nothing tells of a change
      vmcase(InputWrittenD)
      vmcase(InputWrittenB) s[-1] = readWrittenInput(ip->a, s[-1] != 0); vmbreak;
      vmcase(InputWrittenE) {
        int v = static_cast<int>(readWrittenInput(ip->a, s[-1] != 0));
        checkEnumeratedInput(ip->a, v);
        s[-1] = v;
        vmbreak;
      }
      vmcase(CallOptionWritten)
        sp = static_cast<std::size_t>(--s - base);
        callOption(ip->a, nullptr, bodyDepth, bodyNode);
        vmbreak;
      vmcase(CallBBWritten) {
        const bool changed = *--s != 0;
        sp = static_cast<std::size_t>(s - base);
        callBehavior(ip->a, nullptr, bodyDepth, bodyNode, changed);
        vmbreak;
      }
      vmcase(CallOptionEnd)
        s -= ip->b;
        sp = static_cast<std::size_t>(s - base);
        callOption(ip->a, s, bodyDepth, bodyNode);
        sp = static_cast<std::size_t>(s - base);
        return;
      vmcase(CallOptionWrittenEnd)
        sp = static_cast<std::size_t>(--s - base);
        callOption(ip->a, nullptr, bodyDepth, bodyNode);
        sp = static_cast<std::size_t>(s - base);
        return;
      vmcase(End) sp = static_cast<std::size_t>(s - base); return;
    }
  }
}

template void Engine::Impl::run<Engine::Impl::kDecisionCode>(std::uint32_t);
template void Engine::Impl::run<Engine::Impl::kBodyCode>(std::uint32_t);

}  // namespace xabsl
