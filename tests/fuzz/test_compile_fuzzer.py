"""The compile fuzzer (fuzz/): its input format, its structure-aware mutations, its oracle on the
seeds and the odd inputs, and a short smoke run of the real atheris fuzzer (CI keeps this one;
scripts/fuzz runs the long campaigns)."""
from __future__ import annotations

import random
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "fuzz"))

import behavior_inputs as B  # noqa: E402


@pytest.fixture(scope="module")
def target(tmp_path_factory):
    import compile_fuzzer

    return compile_fuzzer.Target(tmp_path_factory.mktemp("scratch"))


def test_inputs_name_a_seed_file_or_replace_the_agents_file():
    files = B.seed_files()
    assert "tiny_soccer/Options/go_to_ball.xabsl" in files
    assert any(key.startswith("soccer/Options/") for key in files)
    assert B.split(B.join("tiny_soccer/Options/go_to_ball.xabsl", b"x\ny"), files) == (
        "tiny_soccer/Options/go_to_ball.xabsl", b"x\ny")
    # Not a known key (a path out of the scratch directory among them): the agents file, whole.
    assert B.split(b"../../etc/passwd\nx", files) == (B.DEFAULT_KEY, b"../../etc/passwd\nx")
    assert B.split(b"\xff\x00", files) == (B.DEFAULT_KEY, b"\xff\x00")


def test_the_seed_behaviors_can_be_narrowed_to_the_fixture(tmp_path):
    files = B.seed_files(["tiny_soccer"])
    assert files and all(key.startswith("tiny_soccer/") for key in files)
    assert set(files) < set(B.seed_files())
    seeds = B.SeedBehaviors(tmp_path, ["tiny_soccer"])
    assert not (tmp_path / "soccer").exists()
    # an input for a behavior left out replaces the fixture's agents file
    agents, changed = seeds.apply(B.join("soccer/agents.xabsl", b"x"))
    assert changed == tmp_path / "tiny_soccer" / "agents.xabsl"
    with pytest.raises(ValueError, match="unknown seed behaviors nope"):
        B.seed_files(["tiny_soccer", "nope"])
    with pytest.raises(ValueError, match="must include tiny_soccer"):
        B.seed_files(["soccer"])


def test_structure_aware_mutations():
    files = B.seed_files()
    key = "tiny_soccer/Options/go_to_ball.xabsl"
    body = files[key]
    mutator = B.Mutator(files, lambda data, size: data[::-1])
    rng = random.Random(5)
    lines = body.split(b"\n")
    swapped = B.Mutator._swap_lines(mutator, body, rng).split(b"\n")
    assert sorted(swapped) == sorted(lines)
    assert len(B.Mutator._duplicate_line(mutator, body, rng).split(b"\n")) == len(lines) + 1
    assert len(B.Mutator._delete_line(mutator, body, rng).split(b"\n")) == len(lines) - 1
    tokens = len(B._TOKEN.findall(body))
    assert len(B._TOKEN.findall(B.Mutator._insert_token(mutator, body, rng))) > tokens
    assert len(B._TOKEN.findall(B.Mutator._delete_token(mutator, body, rng))) == tokens - 1
    mutants = [mutator(B.join(key, body), 4096, seed) for seed in range(200)]
    assert all(len(m) <= 4096 for m in mutants)
    assert all(B.split(m, files)[0] in files for m in mutants)
    assert len(set(mutants)) > 150
    assert any(m.startswith(key.encode()) and B.split(m, files)[1] == body[::-1] for m in mutants)  # bytes
    assert any(not m.startswith(key.encode() + b"\n") for m in mutants)  # another file
    assert set(B._vocabulary(files)) >= {b"goto", b"ball.seen", b";", b'include "a\x00b";'}


def test_seeds_compile_and_load_and_odd_inputs_give_diagnostics(target):
    import compile_fuzzer

    assert {target.run(data) for data in B.seed_inputs()} == {"loaded"}
    odd = sorted(compile_fuzzer.ODD_SEEDS.iterdir())
    assert len(odd) >= 4
    assert {target.run(path.read_bytes()) for path in odd} == {"errors"}
    # The scratch copy is put back: the next input sees the original behavior again.
    assert target.run(B.join(B.DEFAULT_KEY, B.seed_files()[B.DEFAULT_KEY])) == "loaded"


def test_a_compiler_exception_is_a_finding(target, monkeypatch):
    import compile_fuzzer

    def broken(model, diagnostics=None):
        raise RuntimeError("planted")

    monkeypatch.setattr(compile_fuzzer, "emit_ic", broken)
    with pytest.raises(RuntimeError, match="planted"):
        target(B.seed_inputs()[0])


def test_an_input_that_edits_one_state_checks_the_state_reparse_against_the_whole_parse(target, monkeypatch):
    import compile_fuzzer
    from xabsl.parser import incremental

    key = "tiny_soccer/Options/kick_ball.xabsl"
    body = B.seed_files()[key]
    assert b"state_time > 400" in body
    edited = B.join(key, body.replace(b"state_time > 400", b"state_time > 4000"))
    checked = []
    monkeypatch.setattr(compile_fuzzer, "reparse_state",
                        lambda *args: checked.append(incremental.reparse_state(*args)) or checked[-1])
    assert target.run(edited) == "loaded"
    assert checked and checked[-1] is not None  # the short way was taken, and agreed

    def wrong(old, tree, new):  # the tree of the seed file, not of the edit
        return tree

    monkeypatch.setattr(compile_fuzzer, "reparse_state", wrong)
    with pytest.raises(compile_fuzzer.StateReparseDiffers):
        target.run(edited)


def test_an_incremental_analysis_is_checked_against_a_fresh_one(tmp_path, monkeypatch):
    import compile_fuzzer
    from xabsl.compiler.semantics import declarations

    target = compile_fuzzer.Target(tmp_path, ["tiny_soccer"])
    key = "tiny_soccer/Options/kick_ball.xabsl"
    body = B.seed_files()[key]
    checked = []
    check = compile_fuzzer.Target.check_incremental
    monkeypatch.setattr(compile_fuzzer.Target, "check_incremental",
                        lambda self, agents, result, produced: checked.append(result.reanalysed_options) or
                        check(self, agents, result, produced))
    assert target.run(B.join(key, body)) == "loaded"
    assert checked == []                                     # the first analysis resolves everything
    edit = B.join(key, body.replace(b"state_time > 400", b"state_time > 4000"))   # inside a body
    assert target.run(edit) == "loaded"
    assert checked == [{"kick_ball"}]                        # only that option again, and it agreed

    def stale(self, files):  # claims to have re-resolved the option, keeps its old body
        if [f.path for f in files] != self.model.files:
            return None
        return self.result({"kick_ball"})

    monkeypatch.setattr(declarations.Analyzer, "update", stale)
    with pytest.raises(compile_fuzzer.IncrementalAnalysisDiffers, match="kick_ball"):
        target.run(B.join(key, body))


def test_a_body_edit_of_the_seed_is_also_analysed_incrementally_and_compared(tmp_path, monkeypatch):
    """The main analysis is nearly always a whole one (the previous input changed declarations);
    a body edit of the seed is analysed once more in a Workspace that has seen only such edits."""
    import compile_fuzzer
    from xabsl.compiler.semantics import declarations

    target = compile_fuzzer.Target(tmp_path, ["tiny_soccer"])
    files = B.seed_files(["tiny_soccer"])
    kick, symbols = "tiny_soccer/Options/kick_ball.xabsl", "tiny_soccer/Symbols/soccer_symbols.xabsl"
    compared = []
    compare = compile_fuzzer.Target.compare
    monkeypatch.setattr(compile_fuzzer.Target, "compare", staticmethod(
        lambda reanalysed, incremental, whole, agents: compared.append(reanalysed) or
        compare(reanalysed, incremental, whole, agents)))
    body_edit = B.join(kick, files[kick].replace(b"state_time > 400", b"state_time > 4000"))
    declaration_edit = B.join(symbols, files[symbols].replace(b"ball.seen", b"ball.visible"))
    assert target.run(body_edit) == "loaded"                 # both workspaces analyse it whole
    assert target.run(declaration_edit) == "errors"          # not an edit of option bodies: skipped
    assert compared == []
    assert target.run(B.join(kick, files[kick])) == "loaded"   # the main one whole again, the other not
    assert compared == [{"kick_ball"}]

    def stale(self, files):  # claims to have re-resolved the option, keeps its old body
        if [f.path for f in files] != self.model.files:
            return None
        return self.result({"kick_ball"})

    assert target.run(declaration_edit) == "errors"
    monkeypatch.setattr(declarations.Analyzer, "update", stale)
    with pytest.raises(compile_fuzzer.IncrementalAnalysisDiffers, match="kick_ball"):
        target.run(body_edit)


@pytest.mark.parametrize("behaviors", [[], ["--behaviors", "tiny_soccer"]], ids=["all seeds", "fixture"])
def test_smoke_run_of_the_fuzzer(tmp_path, behaviors):
    corpus, findings = tmp_path / "corpus", tmp_path / "findings"
    findings.mkdir()
    fuzzer = [sys.executable, str(REPO / "fuzz" / "compile_fuzzer.py"), *behaviors]
    subprocess.run([*fuzzer, "--seeds", str(corpus)], check=True)
    seeds = [path.read_bytes().split(b"\n", 1)[0] for path in corpus.glob("seed-*")]
    assert (b"soccer/agents.xabsl" in seeds) == (not behaviors)
    run = subprocess.run([*fuzzer, "-runs=300", "-seed=1", "-max_len=16384", "-print_final_stats=1",
                          f"-artifact_prefix={findings}/", str(corpus)],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr[-3000:]
    assert "stat::number_of_executed_units: 300" in run.stderr
    assert not list(findings.iterdir())
