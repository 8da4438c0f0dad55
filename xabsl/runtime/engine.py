"""The documented Python facade over the ``_engine`` binding module."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable, Iterable, Mapping, Sequence

from xabsl.runtime import _engine

SymbolType = _engine.SymbolType
"""Value type of a symbol or parameter: ``DECIMAL``, ``BOOLEAN`` or ``ENUMERATED``."""

format_number = _engine.format_number
"""Shortest round-trip text of a float, exactly as the C++ trace driver prints it."""

execute_all = _engine.execute_all
"""``execute_all(engines, now_ms, inputs, outputs)``: one tick of every engine with one Python call.

``inputs`` and ``outputs`` are C-contiguous float64 numpy arrays of shape
``(len(engines), n)``, ``n`` at least the largest input / output array of the
engines (a row may be longer than an engine's array). For each engine ``i`` in
order: copies ``inputs[i, :n_in]`` into its :attr:`Engine.input_array`, runs
:meth:`Engine.execute` at ``now_ms`` and copies its :attr:`Engine.output_array`
into ``outputs[i, :n_out]`` (the rest of the row is left alone). An exception
raised by a Python callback of engine ``i`` is re-raised after its outputs are
copied; the engines after it do not run. A wrong row count, a row shorter than
an engine's array or a non-2-D array raises ``ValueError``; another dtype or a
non-contiguous array raises ``TypeError``.
"""


@dataclass(frozen=True)
class Diagnostic:
    """A problem reported by the engine (load, registration or run time)."""

    severity: str  # "error" or "message"
    code: str  # stable kebab-case id, e.g. "unknown-symbol"
    message: str
    line: int  # 1-based IC position, 0 when not from the IC
    column: int
    context: str  # element being built, outermost first
    text: str  # the rendered one-line form
    origin: str = "behavior"  # "host" for a host mistake (registration, API misuse), else "behavior"

    @staticmethod
    def _from(d: Mapping[str, Any]) -> "Diagnostic":
        return Diagnostic(
            d["severity"], d["code"], d["message"], d["line"], d["column"], d["context"], d["text"], d["origin"]
        )


@dataclass(frozen=True)
class LoadResult:
    """Outcome of :meth:`Engine.load`; true iff the behavior loaded."""

    ok: bool
    diagnostics: tuple[Diagnostic, ...]

    def __bool__(self) -> bool:
        return self.ok

    def text(self) -> str:
        """All diagnostics, one per line."""
        return "\n".join(d.text for d in self.diagnostics)


@dataclass(frozen=True)
class Param:
    """A parameter declaration of an input function or a basic behavior (fully qualified name)."""

    name: str
    type: Any
    enumeration: str = ""

    @staticmethod
    def decimal(name: str) -> "Param":
        return Param(name, SymbolType.DECIMAL)

    @staticmethod
    def boolean(name: str) -> "Param":
        return Param(name, SymbolType.BOOLEAN)

    @staticmethod
    def enumerated(name: str, enumeration: str) -> "Param":
        return Param(name, SymbolType.ENUMERATED, enumeration)


@dataclass(frozen=True)
class TeamMessage:
    """What an agent tells its teammates about cooperative states (ids as in the engine's list)."""

    executed: tuple[int, ...] = ()
    entering: tuple[int, ...] = ()
    option_executed: tuple[int, ...] = ()
    priority: int = 0


class RootActionError(ValueError):
    """A root action the loaded behavior cannot run: an unknown option or parameter, or a value of
    the wrong type (an unknown element for an enumerated parameter)."""


@dataclass
class ActivationNode:
    """One executed option or basic behavior of the last tick.

    ``time`` is option_time / the basic behavior's execution time (ms);
    options also carry the active ``state``, ``state_time`` (ms), the state
    before the decision, the decision-tree leaf that fired (leaves numbered in
    IC order, the common decision's copy first) and whether a transition
    happened. ``parameters`` maps parameter names to the values passed.
    ``time_ns`` is the wall time the node's execution took in that tick,
    children included (0 unless :meth:`Engine.set_profiling` is on); it is for
    display only and never part of a saved state or a trace.
    """

    kind: str  # "option" or "basic_behavior"
    name: str
    depth: int
    time: int
    parameters: dict[str, Any]
    time_ns: int = 0
    state: str | None = None
    state_time: int | None = None
    previous_state: str | None = None
    decision_leaf: int | None = None
    decision_target: str | None = None
    transitioned: bool = False
    children: list["ActivationNode"] = field(default_factory=list)


class Symbol:
    """Handle of an input or output symbol bound to engine-owned storage.

    Setting ``value`` of an input writes the storage the behavior reads at its
    next evaluation; ``value`` of an output reads what the behavior last assigned.
    """

    __slots__ = ("_engine", "_name", "_type", "_output", "_core", "_index", "_enumeration")

    def __init__(self, engine: "Engine", name: str, type_: Any, output: bool) -> None:
        self._engine = engine
        self._core = engine._core
        self._name = name
        self._type = type_
        self._output = output
        self._index = -1  # the output's index in the engine, looked up on the first read
        self._enumeration = -1

    @property
    def name(self) -> str:
        return self._name

    @property
    def value(self) -> Any:
        if self._output:
            if self._index < 0:
                self._index, _type, self._enumeration = self._engine._find_output(self._name, self._type)
            return self._engine._display(self._type, self._enumeration, self._core.output_value(self._index))
        return self._core.get_input(self._name, self._type)

    @value.setter
    def value(self, v: Any) -> None:
        if self._output:
            raise AttributeError(f"output symbol '{self._name}' is written by the behavior")
        self._core.set_input(self._name, self._type, v)


class Engine:
    """An XABSL engine: register symbols and basic behaviors, :meth:`load` IC, then :meth:`execute` ticks.

    Registration must precede loading; a registration error makes the load fail
    (see :meth:`diagnostics`). One engine loads once; build a new one to reload.
    """

    def __init__(self) -> None:
        self._core = _engine.Engine()
        self._enum_names: dict[str, int] = {}  # enumeration name -> index, filled on first use
        self._outputs: dict[tuple[str, Any], tuple[int, Any, int]] = {}  # (name, type) -> (index, type, enumeration)
        self._input_view: Any = None
        self._output_view: Any = None

    # ---------------------------------------------------------------- registration
    def enumeration(self, name: str, elements: Sequence[str] | Mapping[str, int]) -> None:
        """Registers an enumeration; a sequence gets values 0..n-1. Element names are fully qualified."""
        items = list(elements.items()) if isinstance(elements, Mapping) else [(e, i) for i, e in enumerate(elements)]
        self._core.enumeration(name, items)

    def decimal_input(self, name: str) -> Symbol:
        return self._input(name, SymbolType.DECIMAL, "")

    def boolean_input(self, name: str) -> Symbol:
        return self._input(name, SymbolType.BOOLEAN, "")

    def enumerated_input(self, name: str, enumeration: str) -> Symbol:
        return self._input(name, SymbolType.ENUMERATED, enumeration)

    def decimal_output(self, name: str) -> Symbol:
        return self._output(name, SymbolType.DECIMAL, "")

    def boolean_output(self, name: str) -> Symbol:
        return self._output(name, SymbolType.BOOLEAN, "")

    def enumerated_output(self, name: str, enumeration: str) -> Symbol:
        return self._output(name, SymbolType.ENUMERATED, enumeration)

    def input_function(self, name: str, type_: Any, fn: Callable[..., Any], params: Iterable[Param] = (),
                       enumeration: str = "") -> bool:
        """An input symbol with parameters: ``fn(*param_values)`` is called on every evaluation."""
        ps = list(params)
        return self._core.add_input_function(name, type_, enumeration, fn, [(p.name, p.type) for p in ps],
                                             [p.enumeration for p in ps])

    def basic_behavior(self, name: str, fn: Callable[..., Any] | None = None, params: Iterable[Param] = ()) -> bool:
        """A basic behavior: ``fn(*param_values)`` runs each time its action is reached (``None``: do nothing)."""
        ps = list(params)
        return self._core.add_basic_behavior(name, fn, [(p.name, p.type) for p in ps], [p.enumeration for p in ps])

    # ---------------------------------------------------------------- array-bound symbols
    def array_input(self, name: str, type: Any, enumeration: str = "") -> int:
        """An input symbol whose value is element ``k`` of :attr:`input_array`; returns ``k``.

        Indices count 0, 1, 2, ... in registration order. Booleans read
        ``value != 0``, enumerated symbols ``int(value)``. Every array symbol
        must be registered before :meth:`load` and before the first use of
        :attr:`input_array` / :attr:`output_array`, which fix the arrays' size
        (later calls return -1 with a diagnostic).
        """
        return self._core.array_input(name, type, enumeration)

    def array_output(self, name: str, type: Any, enumeration: str = "") -> int:
        """An output symbol stored as element ``k`` of :attr:`output_array`; returns ``k``.

        Booleans are written as 0 / 1, enumerated values as their integer. The
        behavior also reads the element back (``o`` expressions), so a host may
        write it, e.g. after :meth:`restore_state`.
        """
        return self._core.array_output(name, type, enumeration)

    @property
    def input_array(self) -> Any:
        """The array-bound inputs: a writable numpy float64 view of engine memory (``e.input_array[:] = row``)."""
        if self._input_view is None:
            self._input_view = self._core.input_array
        return self._input_view

    @property
    def output_array(self) -> Any:
        """The array-bound outputs and array basic behaviors' flags and parameters: a numpy float64 view."""
        if self._output_view is None:
            self._output_view = self._core.output_array
        return self._output_view

    def native_function(self, name: str, type: Any, kernel: str, params: Iterable[Param],
                        args: Sequence[int] = (), enumeration: str = "") -> bool:
        """An input symbol with parameters computed in C++ by ``kernel``, with no Python call.

        ``params`` are the symbol's parameters in declaration order; they are the
        kernel's arguments in that order. Kernels:

        * ``"abs"(v)``: ``|v|``
        * ``"min"(a, b)``, ``"max"(a, b)``: as Python's ``min`` / ``max``
        * ``"clip"(v, lo, hi)``: ``max(lo, min(hi, v))``
        * ``"distance"(x1, y1, x2, y2)``: ``hypot(x2 - x1, y2 - y1)``
        * ``"normalize_deg"(a)``: the angle in (-180, 180] degrees

        The field kernels relate a field point ``(x, y)`` (mm) to the robot pose,
        read from :attr:`input_array` at ``args = [robot x (mm), robot y (mm),
        robot heading (deg)]`` (indices returned by :meth:`array_input`):

        * ``"field_angle_to"(x, y)``: bearing of the point relative to the robot heading, deg in (-180, 180]
        * ``"field_direction_to"(x, y)``: field-frame direction from the robot to the point, deg in (-180, 180]
        * ``"field_distance_to"(x, y)``: distance from the robot to the point, mm
        * ``"field_to_robot_x"(x, y)``, ``"field_to_robot_y"(x, y)``: the point in robot
          coordinates (x forward, y left), mm

        Returns False with a diagnostic (:meth:`diagnostics`) for an unknown
        kernel, a wrong number of parameters or bad ``args``. A boolean symbol
        reads ``result != 0``, an enumerated one ``int(result)``.
        """
        ps = list(params)
        return self._core.native_function(name, type, enumeration, kernel, [(p.name, p.type) for p in ps],
                                          [p.enumeration for p in ps], list(args))

    def array_basic_behavior(self, name: str, params: Iterable[Param] = ()) -> tuple[int, list[int]]:
        """A basic behavior with no Python callback; returns ``(flag, parameter indices)`` in :attr:`output_array`.

        When the behavior runs in a tick, ``output_array[flag]`` becomes 1 and
        its parameter values (declaration order; booleans 0 / 1, enumerated
        values as integers) are written to the parameter indices. Every flag is
        cleared to 0 at the start of each :meth:`execute`; parameter elements
        keep the last values written.
        """
        ps = list(params)
        return self._core.array_basic_behavior(name, [(p.name, p.type) for p in ps], [p.enumeration for p in ps])

    def use_random_host(self, syms: str, seed: int, hold: int) -> None:
        """Binds every symbol of a ``.syms`` text to the seeded pseudo-random input model of the trace spec."""
        self._core.use_random_host(syms, seed, hold)

    def begin_tick(self, tick: int) -> None:
        """Advances the random input model (no-op without :meth:`use_random_host`)."""
        self._core.begin_tick(tick)

    def _input(self, name: str, type_: Any, enumeration: str) -> Symbol:
        self._core.add_input(name, type_, enumeration)
        return Symbol(self, name, type_, False)

    def _output(self, name: str, type_: Any, enumeration: str) -> Symbol:
        self._core.add_output(name, type_, enumeration)
        return Symbol(self, name, type_, True)

    # ---------------------------------------------------------------- loading and running
    def load(self, ic: str, *, agents: Sequence[str] = (), sha256: str = "") -> LoadResult:
        """Loads intermediate code; never raises for bad input (see :class:`LoadResult`).

        Every missing binding is reported in the one result. ``agents``: only the
        options these agents reach need their symbols registered (the first is
        selected). ``sha256``: the expected hex digest of ``ic``'s UTF-8 bytes
        (the ``.ic.sha256`` file ``xabsl compile`` writes); a mismatch is refused
        with ``digest-mismatch``.
        """
        ok, diags = self._core.load(ic, list(agents), sha256)
        self._core.take_diagnostics()  # the same diagnostics are in the result
        return LoadResult(ok, tuple(Diagnostic._from(d) for d in diags))

    @property
    def loaded(self) -> bool:
        return self._core.is_loaded()

    def agents(self) -> list[str]:
        return self._core.agents()

    def select_agent(self, name: str) -> bool:
        return self._core.select_agent(name)

    @property
    def selected_agent(self) -> str:
        return self._core.selected_agent()

    def execute(self, now_ms: int) -> None:
        """Runs one tick at time ``now_ms``; re-raises an exception raised by a Python callback."""
        self._core.execute(now_ms)

    def reset(self) -> None:
        """Restarts all options and timers at the next tick and clears the error flag."""
        self._core.reset()

    def save_state(self) -> bytes:
        """The complete run-time state between two ticks as an opaque blob (``b""`` if not loaded).

        It holds the engine's state (options, states, timers, parameters,
        internal symbols, cooperative-state counters, agent and root actions,
        the last activation tree) and the values of the plain symbols bound to
        engine storage (:meth:`decimal_input` ..., :meth:`decimal_output` ...).
        Not part of it: :attr:`input_array` and :attr:`output_array` (the host
        owns those values, including the array basic behaviors' flags and
        parameters), the :meth:`use_random_host` input model and whatever
        Python callbacks keep themselves.
        """
        return self._core.save_state()

    def restore_state(self, data: bytes) -> bool:
        """Restores a :meth:`save_state` blob; the next :meth:`execute` continues exactly as the saved engine's would.

        The engine must have loaded the same intermediate code with the same
        registrations (it may be a fresh engine in another process). A blob of
        another behavior or a damaged one is refused: False, a diagnostic
        ("state-mismatch" / "state-corrupt") and the engine unchanged.
        """
        return self._core.restore_state(data)

    def adopt_state(self, other: "Engine") -> int:
        """Hot reload: takes over the run-time state of `other`, an engine that ran another
        version of the behavior, where the names still match.

        Options that ran in `other`'s last tick and whose active state still exists continue in
        it with their option and state times; basic behaviors keep their activation times;
        output symbols of the same name and type keep their values. The rest starts afresh.
        Returns the number of options carried over, or -1 (a host error) when either engine has
        not loaded a behavior. The arrays of :meth:`array_input` / :meth:`array_output` belong to
        the host and are not carried over."""
        return self._core.adopt_state(other._core)

    def diagnostics(self) -> list[Diagnostic]:
        """Errors and messages reported since the last call (registration and run time)."""
        return [Diagnostic._from(d) for d in self._core.take_diagnostics()]

    @property
    def errors_occurred(self) -> bool:
        """Sticky: a failed load or a run-time error of the behavior (until :meth:`reset` or :meth:`clear_errors`)."""
        return self._core.errors_occurred()

    @property
    def host_errors_occurred(self) -> bool:
        """Sticky: a host mistake (registration, unknown names, registering after load, a refused state blob)."""
        return self._core.host_errors_occurred()

    def clear_host_errors(self) -> None:
        self._core.clear_host_errors()

    @property
    def runtime_error_count(self) -> int:
        return self._core.runtime_error_count()

    def prepare_incoming_messages(self) -> None:
        """Team protocol step 1 (call once per tick before execute when using cooperative states)."""
        self._core.prepare_incoming_messages()

    def set_agent_priority(self, priority: int) -> None:
        self._core.set_agent_priority(priority)

    def set_synchronization_ticks(self, ticks: int) -> None:
        self._core.set_synchronization_ticks(ticks)

    def process_incoming_message(self, message: TeamMessage) -> None:
        """Team protocol step 2: once per teammate message, after :meth:`prepare_incoming_messages`."""
        self._core.process_incoming_message(list(message.executed), list(message.entering),
                                            list(message.option_executed), message.priority)

    def generate_outgoing_message(self) -> TeamMessage:
        """Team protocol step 4, after :meth:`execute`: the message to send to the teammates."""
        executed, entering, option_executed, priority = self._core.generate_outgoing_message()
        return TeamMessage(tuple(executed), tuple(entering), tuple(option_executed), priority)

    # ---------------------------------------------------------------- root actions
    def option_parameters(self, option: str) -> list[Param]:
        """The parameters of `option` in declaration order (fully qualified names; an enumerated
        one names its enumeration). Raises :class:`RootActionError` for an unknown option."""
        return [Param(name, type_, self._core.enumeration_info(enum)["name"] if enum >= 0 else "")
                for name, type_, enum in self._option_info(option)["parameters"]]

    def enumeration_elements(self, enumeration: str) -> list[str]:
        """The element names of an enumeration of the loaded behavior, in value order of the IC."""
        return [name for name, _value in self._core.enumeration_info(self._enumeration_index(enumeration))["elements"]]

    def run_option(self, option: str, parameters: Mapping[str, Any] | None = None) -> None:
        """Runs `option` as the only root action from the next tick on, instead of the selected
        agent's root option, with `parameters` (by fully qualified or short name; the rest are
        0 / false / the first element): a number for a decimal parameter, a bool for a boolean
        one, an element name for an enumerated one. Everything is checked before anything
        changes; a mistake raises :class:`RootActionError` and the root actions stay as they
        were (an option that reaches unregistered symbols is refused by the engine, which
        leaves the agent's root option). :meth:`reset_root_actions` goes back to the agent's
        root option."""
        self._root_values(option, parameters or {})
        self.clear_root_actions()
        try:
            self.add_root_option(option, parameters)
        except RootActionError:
            self.reset_root_actions()
            raise

    def add_root_option(self, option: str, parameters: Mapping[str, Any] | None = None) -> int:
        """Appends `option` with `parameters` (as in :meth:`run_option`) to the root actions,
        which run in order each tick; returns its root index. Raises :class:`RootActionError`
        (nothing added) for an unknown option or parameter or a value of the wrong type."""
        values = self._root_values(option, parameters or {})
        if not self._core.add_root_option(option):
            raise RootActionError("; ".join(d.message for d in self.diagnostics() if d.severity == "error")
                                  or f"option '{option}' cannot run as a root action")
        root = self._core.root_action_count() - 1
        for name, value in values:
            self._set_root(root, name, value)
        return root

    def clear_root_actions(self) -> None:
        """Removes every root action: a tick then runs nothing until one is added."""
        self._core.clear_root_actions()

    def reset_root_actions(self) -> None:
        """Back to the selected agent's root option (all parameters default) as the only root action."""
        self._core.reset_root_actions()

    @property
    def root_action_count(self) -> int:
        return self._core.root_action_count()

    def _option_info(self, option: str) -> dict:
        index = self._core.find_option(option)
        if index < 0:
            known = self._core.option_names()
            hint = f" (options: {', '.join(known[:20])}{', ...' if len(known) > 20 else ''})" if known else \
                " (nothing is loaded)"
            raise RootActionError(f"no option '{option}'{hint}")
        return self._core.option_info(index)

    def _enumeration_index(self, enumeration: str) -> int:
        if enumeration not in self._enum_names:
            for i in range(self._core.enumeration_count()):
                self._enum_names[self._core.enumeration_info(i)["name"]] = i
        try:
            return self._enum_names[enumeration]
        except KeyError:
            raise RootActionError(f"no enumeration '{enumeration}'") from None

    def _root_values(self, option: str, parameters: Mapping[str, Any]) -> list[tuple[str, Any]]:
        """(fully qualified name, checked value) of each given parameter of `option`."""
        declared = {name: (type_, enum) for name, type_, enum in self._option_info(option)["parameters"]}
        out = []
        for given, value in parameters.items():
            name = given if given in declared else f"{option}.{given}"
            if name not in declared:
                raise RootActionError(f"option '{option}' has no parameter '{given}' (parameters: "
                                      f"{', '.join(declared) or 'none'})")
            type_, enum = declared[name]
            if type_ == SymbolType.BOOLEAN:
                if not isinstance(value, bool):
                    raise RootActionError(f"parameter '{name}' is boolean: true or false, not {value!r}")
            elif type_ == SymbolType.DECIMAL:
                if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                    raise RootActionError(f"parameter '{name}' is decimal: a finite number, not {value!r}")
                value = float(value)
            else:
                elements = [n for n, _v in self._core.enumeration_info(enum)["elements"]]
                if value not in elements:
                    raise RootActionError(f"parameter '{name}' is enumerated: one of {', '.join(elements)}, "
                                          f"not {value!r}")
            out.append((name, value))
        return out

    def _set_root(self, root: int, name: str, value: Any) -> None:
        if not self.set_root_parameter(name, value, root):  # checked before: a failure is a bug
            raise RootActionError("; ".join(d.message for d in self.diagnostics() if d.severity == "error"))

    def set_root_parameter(self, name: str, value: Any, root: int = 0) -> bool:
        """Sets a parameter of the root option (bool, number, or an element name for enumerations)."""
        if isinstance(value, bool):
            return self._core.set_root_boolean_parameter(root, name, value)
        if isinstance(value, str):
            return self._core.set_root_enumerated_parameter(root, name, value)
        return self._core.set_root_decimal_parameter(root, name, float(value))

    # ---------------------------------------------------------------- debugging
    def set_profiling(self, on: bool) -> None:
        """Profiling on or off (off at first): with it on, each node of :meth:`activation_tree`
        carries ``time_ns``, the time its execution took. Off, it costs nothing."""
        self._core.set_profiling(bool(on))

    @property
    def profiling(self) -> bool:
        return self._core.profiling()

    def output(self, name: str) -> Any:
        """Current value of an output or internal symbol (enumerated: the element name, or ``#N``)."""
        index, type_, enumeration = self._find_output(name)
        return self._display(type_, enumeration, self._core.output_value(index))

    def _find_output(self, name: str, type_: Any = None) -> tuple[int, Any, int]:
        # Output indices never change once a symbol is registered, so one lookup per name is enough.
        found = self._outputs.get((name, type_))
        if found is None:
            for n, t, enum, _value, _internal in self._core.outputs():
                if n == name and (type_ is None or t == type_):
                    found = self._outputs[(name, type_)] = (self._core.find_output(n, t), t, enum)
                    break
            else:
                raise KeyError(name)
        return found

    def active_states(self) -> Any:
        """``[option index, active state index]`` of each option of the last tick's activation tree, in pre-order.

        A numpy int32 array of shape (k, 2), cheap enough for every tick; map
        the indices to names with :meth:`option_names` / :meth:`state_names`.
        """
        return self._core.active_states()

    def option_names(self) -> list[str]:
        """Option names by option index (as in :meth:`active_states`)."""
        return self._core.option_names()

    def state_names(self, option: int) -> list[str]:
        """State names of an option by state index (as in :meth:`active_states`)."""
        return self._core.state_names(option)

    def outputs(self) -> dict[str, Any]:
        """All output symbols (host and internal) with their current values, sorted by name."""
        return {n: self._display(t, e, v) for n, t, e, v, _ in sorted(self._core.outputs(), key=lambda o: o[0].encode())}

    def activation_tree(self) -> list[ActivationNode]:
        """The last tick's activation tree: the root actions with their children."""
        flat = self._core.activation_tree()
        nodes: list[ActivationNode] = []
        roots: list[ActivationNode] = []
        for d in flat:
            info = (self._core.option_info(d["index"]) if d["kind"] == "option"
                    else self._core.basic_behavior_info(d["index"]))
            params = {p[0]: self._display(p[1], p[2], v) for p, v in zip(info["parameters"], d["values"])}
            n = ActivationNode(d["kind"], d["name"], d["depth"], d["time"], params, d["time_ns"])
            if d["kind"] == "option":
                n.state, n.state_time = d["state"], d["state_time"]
                n.previous_state, n.decision_leaf = d["previous_state"], d["decision_leaf"]
                n.decision_target, n.transitioned = d["decision_target"], d["transitioned"]
            nodes.append(n)
            (roots if d["parent"] < 0 else nodes[d["parent"]].children).append(n)
        return roots

    def _display(self, type_: Any, enumeration: int, value: Any) -> Any:
        if type_ == SymbolType.ENUMERATED:
            name = self._core.element_name(enumeration, value)
            return name if name is not None else f"#{value}"
        return value
