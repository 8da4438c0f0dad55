"""Python API of the xabsl engine (a binding of the C++ engine in ``runtime_cpp``).

Typical use::

    from xabsl.runtime import Engine

    engine = Engine()
    engine.enumeration("game.phase", ["game.phase.ready", "game.phase.playing"])
    phase = engine.enumerated_input("game.phase", "game.phase")
    seen = engine.boolean_input("ball.seen")
    speed = engine.decimal_output("motion.speed")
    engine.basic_behavior("walk", lambda x, y, rot: ..., params=[Param.decimal("walk.x"), ...])
    result = engine.load(open("behavior.ic").read())
    if not result.ok:
        print(result.text())
    seen.value = True            # written into engine-owned storage, no callback per read
    engine.execute(now_ms)
    print(speed.value, engine.activation_tree())

Plain input and output symbols live in storage owned by the engine, so the
behavior reads them without calling back into Python; only input functions
(symbols with parameters) and basic behaviors call Python. Hosts that run many
engines per frame can avoid even those calls: array-bound symbols
(:meth:`Engine.array_input`, :meth:`Engine.array_output`) live in two numpy
arrays, :meth:`Engine.native_function` computes input functions in C++,
:meth:`Engine.array_basic_behavior` reports into the output array, and
:func:`execute_all` runs every engine of a frame with one call. ``xabsl run`` (see
:mod:`xabsl.runtime.run_command`) is the trace driver of the trace-format spec
built on this API.
"""
__all__ = [
    "ActivationNode",
    "Diagnostic",
    "Engine",
    "LoadResult",
    "Param",
    "RootActionError",
    "Symbol",
    "SymbolType",
    "TeamMessage",
    "execute_all",
    "format_number",
]


def __getattr__(name: str):
    # Lazy, so `xabsl.runtime.run_command` can be imported (for `xabsl --help`)
    # even where the compiled `_engine` module is not built.
    if name in __all__:
        from xabsl.runtime import engine

        return getattr(engine, name)
    raise AttributeError(f"module 'xabsl.runtime' has no attribute {name!r}")
