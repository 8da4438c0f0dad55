"""The Python trace formatter (over the binding's debug API) agrees with the C++ one, tick by tick,
on larger generated behaviors."""
import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

from xabsl.runtime import Engine
from xabsl.runtime.trace import _Formatter

ROOT = Path(__file__).resolve().parents[2]


def _bench_module():
    spec = importlib.util.spec_from_file_location("engine_speed", ROOT / "bench" / "engine_speed.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _compare(ic: Path, syms: Path, ticks: int, hold: int) -> None:
    e = Engine()
    e.use_random_host(syms.read_text(), 7, hold)
    result = e.load(ic.read_bytes().decode("latin-1"))
    assert result.ok, result.text()
    fmt = _Formatter(e)
    for t in range(ticks):
        e.begin_tick(t)
        e.execute(33 * t)
        assert fmt.line(t) == e._core.trace_line(t)
    assert not e.errors_occurred


@pytest.mark.parametrize("hold", [1, 7])
def test_generated_120_options(tmp_path, hold):
    ic, syms = _bench_module()._generated_synthetic(tmp_path, 120)
    _compare(ic, syms, 300, hold)


def test_compiled_synthetic(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(ROOT), SKBUILD_EDITABLE_VERBOSE="0")
    gen = subprocess.run([sys.executable, str(ROOT / "bench" / "synthetic.py"), str(tmp_path / "src")],
                         env=env, capture_output=True, text=True)
    # A generator or compiler failure is a failure of this test, never a reason to skip it.
    assert gen.returncode == 0, gen.stderr
    comp = subprocess.run([sys.executable, "-m", "xabsl", "compile", str(tmp_path / "src" / "agents.xabsl"),
                           "-o", str(tmp_path / "s.ic"), "--symbol-table", str(tmp_path / "s.syms")],
                          env=env, capture_output=True, text=True)
    assert comp.returncode == 0 and (tmp_path / "s.ic").exists(), comp.stderr
    _compare(tmp_path / "s.ic", tmp_path / "s.syms", 300, 1)
