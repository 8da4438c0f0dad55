"""Small hand-built Models for the graph and page unit tests (independent of the analyzer)."""
from __future__ import annotations

from pathlib import Path

from xabsl.compiler import model as M
from xabsl.source import Span

FILE = Path("Options/demo.xabsl")


def span(n: int = 0) -> Span:
    return Span(FILE, n, n + 1, n + 1, 1, n + 1, 2)


def state(name: str, initial: bool = False, target: bool = False) -> M.State:
    return M.State(name, initial, target, None, None, None, [], span(), span())


def goto(target: M.State) -> M.Transition:
    return M.Transition(target, False, span())


def stay(current: M.State | None) -> M.Transition:
    return M.Transition(current, True, span())


def if_(condition, then, orelse, description: str = "") -> M.IfNode:
    return M.IfNode(condition, description, then, orelse, span())


def boolean_input(name: str) -> M.InputSymbol:
    return M.InputSymbol(name, M.BOOLEAN, [], None, None, "a flag", span(), span(), None)


def ref(symbol: M.InputSymbol) -> M.InputRef:
    return M.InputRef(symbol, [], span())


def demo_model(extra_state: bool = False) -> M.Model:
    """Option `demo` (states idle/run/done, a common decision to `done`) calling `sub` and the
    basic behavior `walk`; option `sub`; agent `player` with root `demo`."""
    seen = boolean_input("ball.seen")
    over = boolean_input("game.over")
    quote = boolean_input('odd"name\\x')
    idle, run, done = state("idle", initial=True), state("run"), state("done", target=True)
    idle.decision = if_(ref(seen), goto(run), stay(idle), "ball seen")
    run.decision = if_(M.Not(ref(seen), span()), goto(idle),
                       if_(ref(quote), goto(idle), stay(run), "a <quoted> \"case\""))
    states = [idle, run, done]
    if extra_state:
        extra = state("extra")
        extra.decision = goto(idle)
        states.insert(1, extra)
    walk = M.BasicBehavior("walk", [], "Walks.", span(), span(), None)
    sub_state = state("only", initial=True, target=True)
    sub = M.Option(M.OptionHeader("sub", [], FILE, span()), "A sub option.", [sub_state], None, [], span())
    idle.actions = [M.BehaviorCall(walk, [], span())]
    run.actions = [M.OptionCall(sub.header, [], span())]
    demo = M.Option(M.OptionHeader("demo", [], FILE, span()), "The demo option.", states,
                    if_(ref(over), goto(done), None, "game over"), [], span())
    agent = M.Agent("player", "Player", demo.header, "", span(), span())
    model = M.Model(Path("agents.xabsl"), [FILE])
    model.agents = [agent]
    model.options = {"demo": demo, "sub": sub}
    model.input_symbols = [seen, over, quote]
    model.basic_behaviors = {"walk": walk}
    return model
