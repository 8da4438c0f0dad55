"""A small, strict reader of the intermediate code, written from the grammar of the IC spec (section 9).

Independent of the compiler's back end (it shares no code with it): it reads the text line by line,
insists on the exact layout (CR LF everywhere, single spaces, the trailing space of enumerated
values, the blank lines) and checks the cross references a loader resolves: options declared and
defined in the same order, initial states and transition targets that exist, option parameters
of the right option and type, called options that exist, internal symbols and enumerations.
With a symbol table (`.syms` text) it also checks the host-provided names and their types.

`read_ic(text) -> Program` raises `ICError` with the line number on the first problem.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field

NAME = r"[A-Za-z_][A-Za-z0-9_.]*"
_NAME = re.compile(NAME + r"\Z")
_INT = re.compile(r"(0|[1-9][0-9]*)\Z")
_NUM = re.compile(r"-?[0-9]+(\.[0-9]*)?(e[-+][0-9]+)?\Z")


class ICError(Exception):
    pass


@dataclass
class Option:
    name: str
    params: dict[str, tuple[str, str | None]]      # qualified name -> (letter, enumeration)
    states: list[tuple[str, str]] = field(default_factory=list)   # (name, coop text)
    initial: str = ""
    targets: list[bool] = field(default_factory=list)
    action_counts: list[int] = field(default_factory=list)
    # per state, its decision tree in pre-order: "i" for a condition, the target state for a leaf
    decisions: list[list[str]] = field(default_factory=list)


@dataclass
class Program:
    title: str
    enumerations: dict[str, list[str]]
    internal_symbols: dict[str, tuple[str, str | None]]
    options: dict[str, Option]
    agents: list[tuple[str, str]]
    lines: int = 0


@dataclass
class Host:
    """What a symbol table says the host provides."""
    enumerations: dict[str, list[str]] = field(default_factory=dict)
    inputs: dict[str, tuple[str, str | None, dict]] = field(default_factory=dict)
    outputs: dict[str, tuple[str, str | None]] = field(default_factory=dict)
    behaviors: dict[str, dict] = field(default_factory=dict)


def read_syms(text: str) -> Host:
    host = Host()
    owner: dict | None = None
    for raw in text.splitlines():
        if not raw or raw.startswith("#"):
            continue
        t = raw.split(" ")
        kind = t[0]
        if kind == "enum":
            host.enumerations[t[1]] = t[2:]
        elif kind in ("din", "bin"):
            owner = {}
            host.inputs[t[1]] = (kind[0], None, owner)
        elif kind == "ein":
            owner = {}
            host.inputs[t[2]] = ("e", t[1], owner)
        elif kind in ("dout", "bout"):
            host.outputs[t[1]] = (kind[0], None)
        elif kind == "eout":
            host.outputs[t[2]] = ("e", t[1])
        elif kind == "bb":
            owner = {}
            host.behaviors[t[1]] = owner
        elif kind in ("pd", "pb"):
            owner[t[1]] = (kind[1], None)
        elif kind == "pe":
            owner[t[2]] = ("e", t[1])
        else:
            raise ICError(f"syms: unknown line {raw!r}")
    return host


class _Reader:
    def __init__(self, text: str, host: Host | None, boolean_q: bool) -> None:
        if not text.endswith("\r\n"):
            raise ICError("the file does not end with CR LF")
        body = text[:-2].split("\r\n")
        for i, line in enumerate(body, 1):
            if "\n" in line or "\r" in line:
                raise ICError(f"line {i}: a line end other than CR LF")
        self.lines = body
        self.pos = 0
        self.host = host
        self.boolean_q = boolean_q
        self.enums: dict[str, list[str]] = {}
        self.symbols: dict[str, tuple[str, str | None]] = {}
        self.options: dict[str, Option] = {}
        self.option: Option | None = None

    # -- line primitives
    def fail(self, message: str):
        raise ICError(f"line {self.pos}: {message}")

    def line(self) -> str:
        if self.pos >= len(self.lines):
            self.pos += 1
            self.fail("unexpected end of file")
        s = self.lines[self.pos]
        self.pos += 1
        return s

    def tokens(self) -> list[str]:
        s = self.line()
        if s == "" or s.startswith(" ") or s.endswith(" ") or "  " in s:
            self.fail(f"bad spacing or empty line {s!r}")
        return s.split(" ")

    def blank(self) -> None:
        if self.line() != "":
            self.fail("an empty line expected")

    def int_line(self) -> int:
        t = self.tokens()
        if len(t) != 1 or not _INT.match(t[0]):
            self.fail(f"a count expected, got {t}")
        return int(t[0])

    def name(self, token: str) -> str:
        if not _NAME.match(token):
            self.fail(f"not a name: {token!r}")
        if len(token) > 99:
            self.fail(f"name longer than 99 characters: {token!r}")
        return token

    def enum_known(self, enum: str) -> list[str] | None:
        if enum in self.enums:
            return self.enums[enum]
        if self.host is not None:
            if enum not in self.host.enumerations:
                self.fail(f"unknown enumeration {enum}")
            return self.host.enumerations[enum]
        return None

    def decl(self, t: list[str], i: int) -> tuple[int, str, str, str | None]:
        """`d NAME` | `b NAME` | `e ENUM NAME` at t[i]; returns (next index, name, letter, enum)."""
        if i >= len(t):
            self.fail("a declaration expected")
        letter = t[i]
        if letter in ("d", "b"):
            if i + 1 >= len(t):
                self.fail("a name expected")
            return i + 2, self.name(t[i + 1]), letter, None
        if letter == "e":
            if i + 2 >= len(t):
                self.fail("an enumeration and a name expected")
            enum = self.name(t[i + 1])
            self.enum_known(enum)
            return i + 3, self.name(t[i + 2]), letter, enum
        self.fail(f"unknown type letter {letter!r}")

    # -- the file
    def program(self) -> Program:
        head = self.line()
        prefix = "// Intermediate code for the agents of "
        if not head.startswith(prefix):
            self.fail("bad header")
        title = head[len(prefix):]
        self.blank()
        for _ in range(self.int_line()):
            t = self.tokens()
            enum = self.name(t[0])
            if len(t) < 2 or not _INT.match(t[1]) or int(t[1]) != len(t) - 2:
                self.fail("bad element count")
            if int(t[1]) == 0:
                self.fail("an enumeration without elements")
            for el in t[2:]:
                if not el.startswith(enum + "."):
                    self.fail(f"element {el} not qualified with {enum}")
            if enum in self.enums:
                self.fail(f"enumeration {enum} twice")
            self.enums[enum] = t[2:]
        previous = None
        for _ in range(self.int_line()):
            t = self.tokens()
            i, name, letter, enum = self.decl(t, 0)
            if i != len(t):
                self.fail("extra tokens")
            if name in self.symbols:
                self.fail(f"internal symbol {name} twice")
            if previous is not None and previous.lower() > name.lower():
                self.fail("internal symbols not sorted")
            previous = name
            self.symbols[name] = (letter, enum)
        self.blank()
        order = []
        for _ in range(self.int_line()):
            t = self.tokens()
            name = self.name(t[0])
            if len(t) < 2 or not _INT.match(t[1]):
                self.fail("bad parameter count")
            params = {}
            i = 2
            for _ in range(int(t[1])):
                i, pname, letter, enum = self.decl(t, i)
                if not pname.startswith(name + "."):
                    self.fail(f"parameter {pname} not qualified with {name}")
                params[pname] = (letter, enum)
            if i != len(t):
                self.fail("extra tokens after the parameters")
            if name in self.options:
                self.fail(f"option {name} twice")
            if order and order[-1].lower() > name.lower():
                self.fail("options not sorted")
            order.append(name)
            self.options[name] = Option(name, params)
        self.blank()
        for name in order:
            self.option = self.options[name]
            self.definition(self.option)
        count = self.int_line()
        t = self.line().split(" ") if count else [self.line()]
        if count == 0:
            if t != [""]:
                self.fail("agents given for count 0")
            agents = []
        else:
            if len(t) != 2 * count:
                self.fail("agent line does not match the count")
            agents = [(t[2 * k], t[2 * k + 1]) for k in range(count)]
            for agent, root in agents:
                self.name(agent)
                if root not in self.options:
                    self.fail(f"agent {agent}: unknown root option {root}")
        if self.pos != len(self.lines):
            self.fail("text after the agents")
        return Program(title, self.enums, self.symbols, self.options, agents, len(self.lines))

    def definition(self, option: Option) -> None:
        n = self.int_line()
        if n == 0:
            self.fail(f"option {option.name} without states")
        for _ in range(n):
            t = self.tokens()
            name = self.name(t[0])
            coop = t[1:]
            if coop != ["n"] and not (len(coop) == 2 and coop[0] in ("c", "s") and _INT.match(coop[1])):
                self.fail(f"bad cooperation code {coop}")
            if any(s == name for s, _ in option.states):
                self.fail(f"state {name} twice")
            option.states.append((name, " ".join(coop)))
        self.blank()
        t = self.tokens()
        if len(t) != 1 or t[0] not in {s for s, _ in option.states}:
            self.fail(f"unknown initial state {t}")
        option.initial = t[0]
        for _ in range(n):
            flag = self.tokens()
            if flag not in (["0"], ["1"]):
                self.fail("target flag expected")
            option.targets.append(flag == ["1"])
            actions = self.int_line()
            option.action_counts.append(actions)
            for _ in range(actions):
                self.action()
            option.decisions.append([])
            self.statement(option.decisions[-1])
        self.blank()
        self.blank()
        self.blank()

    def action(self) -> None:
        t = self.tokens()
        if len(t) != 2:
            self.fail(f"bad action {t}")
        code, name = t[0], self.name(t[1])
        if code == "o":
            if name not in self.options:
                self.fail(f"unknown option {name}")
            self.plist(self.options[name].params)
        elif code == "a":
            params = None
            if self.host is not None:
                if name not in self.host.behaviors:
                    self.fail(f"unknown basic behavior {name}")
                params = self.host.behaviors[name]
            self.plist(params)
        elif code in ("d", "b", "e"):
            letter, enum = self.output(name)
            if letter is not None and letter != code:
                self.fail(f"{name} is not of type {code}")
            self.expr(code, enum)
        else:
            self.fail(f"unknown action code {code!r}")

    def output(self, name: str) -> tuple[str | None, str | None]:
        if name in self.symbols:
            return self.symbols[name]
        if self.host is not None:
            if name not in self.host.outputs:
                self.fail(f"unknown output symbol {name}")
            return self.host.outputs[name]
        return None, None

    def plist(self, params: dict | None) -> None:
        seen = set()
        for _ in range(self.int_line()):
            t = self.tokens()
            i, name, letter, enum = self.decl(t, 0)
            if i != len(t):
                self.fail("extra tokens in a parameter list")
            if name in seen:
                self.fail(f"parameter {name} twice")
            seen.add(name)
            if params is not None:
                if name not in params:
                    self.fail(f"unknown parameter {name}")
                if params[name] != (letter, enum):
                    self.fail(f"parameter {name}: type {letter} {enum} but declared {params[name]}")
            self.expr(letter, enum)

    def statement(self, nodes: list[str]) -> None:
        while True:   # `i` chains iteratively: the else branch is read by the next round
            t = self.tokens()
            if t == ["i"]:
                nodes.append("i")
                self.expr("b", None)
                self.statement(nodes)
                continue
            if len(t) == 2 and t[0] == "t":
                if t[1] not in {s for s, _ in self.option.states}:
                    self.fail(f"transition to unknown state {t[1]}")
                nodes.append(t[1])
                return
            self.fail(f"statement expected, got {t}")

    def expr(self, kind: str, enum: str | None) -> None:
        raw = self.line()
        if kind == "e" and raw.startswith("v "):
            if not raw.endswith(" ") or raw.endswith("  ") or raw.count(" ") != 2:
                self.fail(f"enumerated value without its single trailing space: {raw!r}")
            element = self.name(raw[2:-1])
            if enum is not None:
                elements = self.enum_known(enum)
                if elements is not None and element not in elements:
                    self.fail(f"{element} is no element of {enum}")
            return
        self.pos -= 1
        t = self.tokens()
        code = t[0]
        if code == "i" and len(t) == 2:
            name = self.name(t[1])
            params = None
            if self.host is not None:
                if name not in self.host.inputs:
                    self.fail(f"unknown input symbol {name}")
                letter, senum, params = self.host.inputs[name]
                if letter != kind or (kind == "e" and enum is not None and senum != enum):
                    self.fail(f"input symbol {name} has type {letter} {senum}, expected {kind} {enum}")
            self.plist(params)
            return
        if code == "o" and len(t) == 2:
            letter, senum = self.output(self.name(t[1]))
            if letter is not None and (letter != kind or (kind == "e" and enum is not None and senum != enum)):
                self.fail(f"symbol {t[1]} has type {letter}, expected {kind}")
            return
        if code == "p" and len(t) == 2:
            params = self.option.params
            if t[1] not in params:
                self.fail(f"{t[1]} is no parameter of option {self.option.name}")
            letter, penum = params[t[1]]
            if letter != kind or (kind == "e" and enum is not None and penum != enum):
                self.fail(f"parameter {t[1]} has type {letter}, expected {kind}")
            return
        if code == "q" and len(t) == 1:
            if kind == "b" and not self.boolean_q:
                self.fail("q in boolean context")
            self.expr("b", None)
            self.expr(kind, enum)
            self.expr(kind, enum)
            return
        if kind == "d":
            self.decimal(t)
        elif kind == "b":
            self.boolean(t)
        else:
            self.fail(f"enumerated expression expected, got {t}")

    def decimal(self, t: list[str]) -> None:
        code = t[0]
        if code in ("v", "c") and len(t) == 2:
            if not _NUM.match(t[1]):
                self.fail(f"bad number {t[1]!r}")
            if code == "v" and (t[1].endswith(".") or t[1] in ("-0",) or
                                ("." in t[1] and "e" not in t[1] and t[1].endswith("0"))):
                self.fail(f"literal not normalized: {t[1]!r}")
            return
        if len(t) == 1 and code in ("+", "-", "*", "d", "%"):
            self.expr("d", None)
            self.expr("d", None)
            return
        if t in (["s"], ["t"]):
            return
        self.fail(f"decimal expression expected, got {t}")

    def boolean(self, t: list[str]) -> None:
        code = t[0]
        if code == "v" and len(t) == 2 and t[1] in ("true", "false"):
            return
        if t in (["t"], ["x"]):
            return
        if t == ["c"]:
            # The left operand carries its enumeration; the right one is read in it.
            enum = self.enum_of_next()
            self.expr("e", enum)
            self.expr("e", enum)
            return
        if code in ("&", "|") and len(t) == 2 and _INT.match(t[1]):
            if int(t[1]) < 2:
                self.fail(f"{code} with fewer than 2 operands")
            for _ in range(int(t[1])):
                self.expr("b", None)
            return
        if t == ["!"]:
            self.expr("b", None)
            return
        if len(t) == 1 and code in ("=", "n", "<", "l", ">", "g"):
            self.expr("d", None)
            self.expr("d", None)
            return
        self.fail(f"boolean expression expected, got {t}")

    def enum_of_next(self) -> str | None:
        """The enumeration of the enumerated expression that starts at the next line, if known."""
        t = self.lines[self.pos].split(" ") if self.pos < len(self.lines) else []
        if len(t) != 2:
            return None   # a conditional or a literal: not determinable here
        code, name = t
        if code == "p" and name in self.option.params:
            return self.option.params[name][1]
        if code == "o":
            return self.output(name)[1]
        if code == "i" and self.host is not None and name in self.host.inputs:
            return self.host.inputs[name][1]
        if code == "v":
            self.pos += 1
            self.fail("an element literal as left operand of c cannot be loaded")
        return None


def read_ic(text: str, syms: str | None = None, boolean_q: bool = True) -> Program:
    """Read and check an IC file; `syms` (symbol-table text) enables the host-name checks.

    `boolean_q`: accept `q` in boolean context (our engine does, the reference engine does not).
    """
    host = read_syms(syms) if syms is not None else None
    return _Reader(text, host, boolean_q).program()
