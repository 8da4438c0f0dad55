// Symbol, enumeration and basic-behavior registration (engine.md §2.5, §2.6, §11.3).
#include <utility>

#include "engine_impl.h"

namespace xabsl {

namespace {

const char* typeName(SymbolType t) {
  switch (t) {
    case SymbolType::Decimal: return "decimal";
    case SymbolType::Boolean: return "boolean";
    case SymbolType::Enumerated: return "enumerated";
  }
  return "?";
}

std::size_t ti(SymbolType t) { return static_cast<std::size_t>(t); }

template <class R>
R callHeld(void* context) {
  return (*static_cast<std::function<R()>*>(context))();
}
template <class V>
void setHeld(void* context, V value) {
  (*static_cast<std::function<void(V)>*>(context))(value);
}

}  // namespace

void Engine::Impl::registrationError(std::string code, std::string message) {
  Diagnostic d;
  d.code = std::move(code);
  d.message = std::move(message);
  d.origin = Diagnostic::Origin::Host;
  hostErrorsOccurred = true;
  if (errors) errors->onError(d);
  if (!loadAttempted) registrationErrors.push_back(std::move(d));  // they fail the load
}

bool Engine::Impl::checkRegistrationOpen(const char* what, std::string_view name) {
  if (!loadAttempted) return true;
  registrationError("register-after-load", std::string("cannot register ") + what + " '" +
                                               std::string(name) + "' after load()");
  return false;
}

int Engine::Impl::enumerationFor(std::string_view name, bool create) {
  auto it = enumerationByName.find(std::string(name));
  if (it != enumerationByName.end()) return it->second;
  if (!create) return -1;
  Enumeration e;
  e.info.name = std::string(name);
  enumerations.push_back(std::move(e));
  int idx = static_cast<int>(enumerations.size()) - 1;
  enumerationByName.emplace(std::string(name), idx);
  return idx;
}

bool Engine::Impl::addInput(std::string_view name, SymbolType type, std::string_view enumeration,
                            BindingKind kind, const void* variable, void* getter, void* context) {
  if (!checkRegistrationOpen("input symbol", name)) return false;
  if ((kind == BindingKind::Variable && !variable) || (kind == BindingKind::Function && !getter)) {
    registrationError("null-binding", std::string(typeName(type)) + " input symbol '" +
                                          std::string(name) + "' registered with a null pointer");
    return false;
  }
  auto& byName = inputByName[ti(type)];
  if (byName.count(std::string(name))) {
    registrationError("duplicate-symbol", std::string(typeName(type)) + " input symbol '" +
                                              std::string(name) + "' registered twice");
    return false;
  }
  InputSymbol s;
  s.name = std::string(name);
  s.type = type;
  if (type == SymbolType::Enumerated) s.enumeration = enumerationFor(enumeration, true);
  s.kind = kind;
  s.variable = variable;
  s.getter = getter;
  s.context = context;
  s.info.name = s.name;
  s.info.type = type;
  s.info.enumeration = s.enumeration;
  inputs.push_back(std::move(s));
  byName.emplace(std::string(name), static_cast<int>(inputs.size()) - 1);
  return true;
}

int Engine::Impl::findInputForParams(std::string_view symbol) const {
  for (const auto& byName : inputByName) {
    auto it = byName.find(std::string(symbol));
    if (it != byName.end()) return it->second;
  }
  return -1;
}

bool Engine::Impl::addInputParam(std::string_view symbol, std::string_view param, SymbolType type,
                                 std::string_view enumeration, void* variable) {
  if (!checkRegistrationOpen("input symbol parameter", param)) return false;
  int s = findInputForParams(symbol);
  if (s < 0) {
    registrationError("unknown-symbol", "parameter '" + std::string(param) +
                                            "' registered for unknown input symbol '" +
                                            std::string(symbol) + "'");
    return false;
  }
  if (!variable) {
    registrationError("null-binding", "parameter '" + std::string(param) + "' registered with a null pointer");
    return false;
  }
  for (const auto& p : inputs[s].params)
    if (p.name == param) {
      registrationError("duplicate-parameter", "parameter '" + std::string(param) +
                                                   "' of input symbol '" + std::string(symbol) +
                                                   "' registered twice");
      return false;
    }
  InputParam p;
  p.name = std::string(param);
  p.type = type;
  p.variable = variable;
  if (type == SymbolType::Enumerated) p.enumeration = enumerationFor(enumeration, true);
  inputs[s].info.parameters.push_back({p.name, type, p.enumeration});
  inputs[s].params.push_back(std::move(p));
  if (type == SymbolType::Decimal) inputs[s].decimalParams.push_back(static_cast<double*>(variable));
  else inputs[s].decimalParamsOnly = false;
  return true;
}

bool Engine::Impl::addOutput(std::string_view name, SymbolType type, std::string_view enumeration,
                             BindingKind kind, void* variable, void* setter, void* getter,
                             void* context) {
  if (kind != BindingKind::Internal && !checkRegistrationOpen("output symbol", name)) return false;
  if ((kind == BindingKind::Variable && !variable) ||
      (kind == BindingKind::Function && (!setter || !getter))) {
    registrationError("null-binding", std::string(typeName(type)) + " output symbol '" +
                                          std::string(name) + "' registered with a null pointer");
    return false;
  }
  auto& byName = outputByName[ti(type)];
  if (byName.count(std::string(name))) {
    if (kind != BindingKind::Internal)
      registrationError("duplicate-symbol", std::string(typeName(type)) + " output symbol '" +
                                                std::string(name) + "' registered twice");
    return false;
  }
  OutputSymbol s;
  s.type = type;
  if (type == SymbolType::Enumerated) s.enumeration = enumerationFor(enumeration, true);
  s.kind = kind;
  static constexpr OutputStore kStores[2][3] = {
      {OutputStore::VariableD, OutputStore::VariableB, OutputStore::VariableE},
      {OutputStore::SetterD, OutputStore::SetterB, OutputStore::SetterE}};
  s.store = kind == BindingKind::Internal ? OutputStore::Internal
                                           : kStores[kind == BindingKind::Function ? 1 : 0][ti(type)];
  s.variable = variable;
  s.setter = setter;
  s.getter = getter;
  s.context = context;
  s.info.name = std::string(name);
  s.info.type = type;
  s.info.enumeration = s.enumeration;
  s.info.internal = kind == BindingKind::Internal;
  outputs.push_back(std::move(s));
  byName.emplace(std::string(name), static_cast<int>(outputs.size()) - 1);
  return true;
}

bool Engine::Impl::addBBParam(std::string_view behavior, std::string_view param, SymbolType type,
                              std::string_view enumeration, void* variable) {
  if (!checkRegistrationOpen("basic behavior parameter", param)) return false;
  auto it = behaviorByName.find(std::string(behavior));
  if (it == behaviorByName.end()) {
    registrationError("unknown-behavior", "parameter '" + std::string(param) +
                                              "' registered for unknown basic behavior '" +
                                              std::string(behavior) + "'");
    return false;
  }
  if (!variable) {
    registrationError("null-binding", "parameter '" + std::string(param) + "' registered with a null pointer");
    return false;
  }
  BasicBehavior& bb = behaviors[it->second];
  for (const auto& p : bb.info.parameters)
    if (p.name == param) {
      registrationError("duplicate-parameter", "parameter '" + std::string(param) +
                                                   "' of basic behavior '" + std::string(behavior) +
                                                   "' registered twice");
      return false;
    }
  int e = -1;
  if (type == SymbolType::Enumerated) {
    e = enumerationFor(enumeration, false);
    if (e < 0 || enumerations[e].info.elements.empty()) {
      registrationError("unknown-enumeration", "enumerated parameter '" + std::string(param) +
                                                   "' needs the registered, non-empty enumeration '" +
                                                   std::string(enumeration) + "'");
      return false;
    }
    *static_cast<int*>(variable) = enumerations[e].info.elements.front().second;
  } else if (type == SymbolType::Decimal) {
    *static_cast<double*>(variable) = 0;
  } else {
    *static_cast<bool*>(variable) = false;
  }
  bb.params.push_back({type, variable});
  if (type != SymbolType::Decimal) bb.decimalParamsOnly = false;
  bb.info.parameters.push_back({std::string(param), type, e});
  return true;
}

// ------------------------------------------------------------------ public API

bool Engine::registerEnumElement(std::string_view enumeration, std::string_view element, int value) {
  if (!impl_->checkRegistrationOpen("enumeration element", element)) return false;
  int e = impl_->enumerationFor(enumeration, true);
  auto& els = impl_->enumerations[e].info.elements;
  for (const auto& el : els)
    if (el.first == element) {
      impl_->registrationError("duplicate-element", "element '" + std::string(element) +
                                                        "' of enumeration '" +
                                                        std::string(enumeration) +
                                                        "' registered twice");
      return false;
    }
  els.emplace_back(std::string(element), value);
  return true;
}

bool Engine::registerDecimalInputSymbol(std::string_view name, const double* variable) {
  return impl_->addInput(name, SymbolType::Decimal, {}, BindingKind::Variable, variable, nullptr, nullptr);
}
bool Engine::registerDecimalInputSymbol(std::string_view name, DecimalGetter getter, void* context) {
  return impl_->addInput(name, SymbolType::Decimal, {}, BindingKind::Function, nullptr,
                         reinterpret_cast<void*>(getter), context);
}
bool Engine::registerDecimalInputSymbol(std::string_view name, std::function<double()> getter) {
  if (!getter) return registerDecimalInputSymbol(name, static_cast<const double*>(nullptr));
  impl_->heldDecimalFns.push_back(std::make_unique<std::function<double()>>(std::move(getter)));
  return registerDecimalInputSymbol(name, &callHeld<double>, impl_->heldDecimalFns.back().get());
}
bool Engine::registerBooleanInputSymbol(std::string_view name, const bool* variable) {
  return impl_->addInput(name, SymbolType::Boolean, {}, BindingKind::Variable, variable, nullptr, nullptr);
}
bool Engine::registerBooleanInputSymbol(std::string_view name, BooleanGetter getter, void* context) {
  return impl_->addInput(name, SymbolType::Boolean, {}, BindingKind::Function, nullptr,
                         reinterpret_cast<void*>(getter), context);
}
bool Engine::registerBooleanInputSymbol(std::string_view name, std::function<bool()> getter) {
  if (!getter) return registerBooleanInputSymbol(name, static_cast<const bool*>(nullptr));
  impl_->heldBooleanFns.push_back(std::make_unique<std::function<bool()>>(std::move(getter)));
  return registerBooleanInputSymbol(name, &callHeld<bool>, impl_->heldBooleanFns.back().get());
}
bool Engine::registerEnumeratedInputSymbol(std::string_view name, std::string_view enumeration,
                                           const int* variable) {
  return impl_->addInput(name, SymbolType::Enumerated, enumeration, BindingKind::Variable, variable,
                         nullptr, nullptr);
}
bool Engine::registerEnumeratedInputSymbol(std::string_view name, std::string_view enumeration,
                                           EnumeratedGetter getter, void* context) {
  return impl_->addInput(name, SymbolType::Enumerated, enumeration, BindingKind::Function, nullptr,
                         reinterpret_cast<void*>(getter), context);
}
bool Engine::registerEnumeratedInputSymbol(std::string_view name, std::string_view enumeration,
                                           std::function<int()> getter) {
  if (!getter) return registerEnumeratedInputSymbol(name, enumeration, static_cast<const int*>(nullptr));
  impl_->heldEnumFns.push_back(std::make_unique<std::function<int()>>(std::move(getter)));
  return registerEnumeratedInputSymbol(name, enumeration, &callHeld<int>, impl_->heldEnumFns.back().get());
}

bool Engine::registerInputSymbolDecimalParameter(std::string_view symbol, std::string_view parameter,
                                                 double* variable) {
  return impl_->addInputParam(symbol, parameter, SymbolType::Decimal, {}, variable);
}
bool Engine::registerInputSymbolBooleanParameter(std::string_view symbol, std::string_view parameter,
                                                 bool* variable) {
  return impl_->addInputParam(symbol, parameter, SymbolType::Boolean, {}, variable);
}
bool Engine::registerInputSymbolEnumeratedParameter(std::string_view symbol, std::string_view parameter,
                                                    std::string_view enumeration, int* variable) {
  return impl_->addInputParam(symbol, parameter, SymbolType::Enumerated, enumeration, variable);
}
bool Engine::registerInputSymbolParametersChanged(std::string_view symbol, std::function<void()> callback) {
  if (!impl_->checkRegistrationOpen("parameters-changed callback", symbol)) return false;
  int s = impl_->findInputForParams(symbol);
  if (s < 0) {
    impl_->registrationError("unknown-symbol", "parameters-changed callback for unknown input symbol '" +
                                                   std::string(symbol) + "'");
    return false;
  }
  impl_->inputs[s].parametersChanged = std::move(callback);
  return true;
}

bool Engine::registerDecimalOutputSymbol(std::string_view name, double* variable) {
  return impl_->addOutput(name, SymbolType::Decimal, {}, BindingKind::Variable, variable, nullptr,
                          nullptr, nullptr);
}
bool Engine::registerDecimalOutputSymbol(std::string_view name, DecimalSetter set, DecimalGetter get,
                                         void* context) {
  return impl_->addOutput(name, SymbolType::Decimal, {}, BindingKind::Function, nullptr,
                          reinterpret_cast<void*>(set), reinterpret_cast<void*>(get), context);
}
bool Engine::registerBooleanOutputSymbol(std::string_view name, bool* variable) {
  return impl_->addOutput(name, SymbolType::Boolean, {}, BindingKind::Variable, variable, nullptr,
                          nullptr, nullptr);
}
bool Engine::registerBooleanOutputSymbol(std::string_view name, BooleanSetter set, BooleanGetter get,
                                         void* context) {
  return impl_->addOutput(name, SymbolType::Boolean, {}, BindingKind::Function, nullptr,
                          reinterpret_cast<void*>(set), reinterpret_cast<void*>(get), context);
}
bool Engine::registerEnumeratedOutputSymbol(std::string_view name, std::string_view enumeration,
                                            int* variable) {
  return impl_->addOutput(name, SymbolType::Enumerated, enumeration, BindingKind::Variable, variable,
                          nullptr, nullptr, nullptr);
}
bool Engine::registerEnumeratedOutputSymbol(std::string_view name, std::string_view enumeration,
                                            EnumeratedSetter set, EnumeratedGetter get, void* context) {
  return impl_->addOutput(name, SymbolType::Enumerated, enumeration, BindingKind::Function, nullptr,
                          reinterpret_cast<void*>(set), reinterpret_cast<void*>(get), context);
}

namespace {
// A setter/getter pair of std::functions behind one context pointer.
template <class V>
struct HeldPair {
  std::function<void(V)> set;
  std::function<V()> get;
  static void callSet(void* c, V v) { static_cast<HeldPair*>(c)->set(v); }
  static V callGet(void* c) { return static_cast<HeldPair*>(c)->get(); }
};
}  // namespace

// The pairs live as long as the engine (Impl::held).
bool Engine::registerDecimalOutputSymbol(std::string_view name, std::function<void(double)> set,
                                         std::function<double()> get) {
  if (!set || !get) return registerDecimalOutputSymbol(name, static_cast<double*>(nullptr));
  auto pair = std::make_shared<HeldPair<double>>(HeldPair<double>{std::move(set), std::move(get)});
  impl_->held.push_back(pair);
  return registerDecimalOutputSymbol(name, &HeldPair<double>::callSet, &HeldPair<double>::callGet,
                                     pair.get());
}
bool Engine::registerBooleanOutputSymbol(std::string_view name, std::function<void(bool)> set,
                                         std::function<bool()> get) {
  if (!set || !get) return registerBooleanOutputSymbol(name, static_cast<bool*>(nullptr));
  auto pair = std::make_shared<HeldPair<bool>>(HeldPair<bool>{std::move(set), std::move(get)});
  impl_->held.push_back(pair);
  return registerBooleanOutputSymbol(name, &HeldPair<bool>::callSet, &HeldPair<bool>::callGet,
                                     pair.get());
}
bool Engine::registerEnumeratedOutputSymbol(std::string_view name, std::string_view enumeration,
                                            std::function<void(int)> set, std::function<int()> get) {
  if (!set || !get) return registerEnumeratedOutputSymbol(name, enumeration, static_cast<int*>(nullptr));
  auto pair = std::make_shared<HeldPair<int>>(HeldPair<int>{std::move(set), std::move(get)});
  impl_->held.push_back(pair);
  return registerEnumeratedOutputSymbol(name, enumeration, &HeldPair<int>::callSet,
                                        &HeldPair<int>::callGet, pair.get());
}

bool Engine::registerBasicBehavior(std::string_view name, std::function<void()> execute,
                                   std::function<void()> parametersChanged) {
  if (!impl_->checkRegistrationOpen("basic behavior", name)) return false;
  if (impl_->behaviorByName.count(std::string(name))) {
    impl_->registrationError("duplicate-behavior", "basic behavior '" + std::string(name) +
                                                       "' registered twice");
    return false;
  }
  BasicBehavior bb;
  bb.execute = std::move(execute);
  bb.parametersChanged = std::move(parametersChanged);
  bb.info.name = std::string(name);
  impl_->behaviors.push_back(std::move(bb));
  impl_->behaviorByName.emplace(std::string(name), static_cast<int>(impl_->behaviors.size()) - 1);
  return true;
}
bool Engine::registerBasicBehavior(std::string_view name, Callback execute, void* context) {
  if (!registerBasicBehavior(name, std::function<void()>{})) return false;
  impl_->behaviors.back().executeFn = execute;
  impl_->behaviors.back().executeContext = context;
  return true;
}
bool Engine::registerBasicBehaviorDecimalParameter(std::string_view behavior, std::string_view parameter,
                                                   double* variable) {
  return impl_->addBBParam(behavior, parameter, SymbolType::Decimal, {}, variable);
}
bool Engine::registerBasicBehaviorBooleanParameter(std::string_view behavior, std::string_view parameter,
                                                   bool* variable) {
  return impl_->addBBParam(behavior, parameter, SymbolType::Boolean, {}, variable);
}
bool Engine::registerBasicBehaviorEnumeratedParameter(std::string_view behavior,
                                                      std::string_view parameter,
                                                      std::string_view enumeration, int* variable) {
  return impl_->addBBParam(behavior, parameter, SymbolType::Enumerated, enumeration, variable);
}

}  // namespace xabsl
