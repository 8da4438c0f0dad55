"""atheris target: `xabsl check`, `xabsl compile` and every back end on mutated behaviors.

    .venv/bin/python fuzz/compile_fuzzer.py [--behaviors NAMES] [libFuzzer options] CORPUS_DIR
                                                        (scripts/fuzz runs it)

Each input replaces one source file of a seed behavior (see behavior_inputs.py). One execution:
analysis through the Workspace, as `xabsl check` does, with every diagnostic rendered as text and
JSON; the graphs the editor and the documentation draw, from whatever the parser recovered;
then, when there is no error, the intermediate code, the symbol table, the JSON model and the
keyword list, and the intermediate code loaded into the C++ engine against that symbol table.
A finding is any exception, a diagnostic that does not render, compiled output that the engine
refuses, a re-parse of one edited state (the input read as an edit of the seed file) that
differs from the whole parse, or an incremental analysis (only the option bodies changed since
the previous analysis resolved again, as in the editor) whose diagnostics, JSON model or
intermediate code differ from a fresh analysis of the same files. An input that changes only
option bodies of the seed file is also analysed that way, in a second Workspace that has seen
only such inputs since the seed, so that more inputs exercise the editor's incremental path.
With `--seeds DIR` it writes the seed inputs into DIR and exits.
`--behaviors tiny_soccer` keeps to the fixture (comma-separated names of SEED_BEHAVIORS in
behavior_inputs.py): a third of the time per execution of the whole seed set, whose options
are many more.
"""
from __future__ import annotations

import gc
import inspect
import json
import sys
import tempfile
from pathlib import Path

import atheris

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from xabsl import diagnostics as D  # noqa: E402
from xabsl.compiler import graphs  # noqa: E402
from xabsl.compiler.backends.ic import emit_ic  # noqa: E402
from xabsl.compiler.backends.keywords import emit_keywords  # noqa: E402
from xabsl.compiler.backends.model_json import emit_model_json  # noqa: E402
from xabsl.compiler.backends.symtab import emit_symtab  # noqa: E402
from xabsl.compiler.project import ParseCache  # noqa: E402
from xabsl.compiler.semantics.declarations import same_declarations  # noqa: E402
from xabsl.compiler.workspace import Workspace  # noqa: E402
from xabsl.parser.incremental import reparse_state  # noqa: E402
from xabsl.parser.parse import parse  # noqa: E402
from xabsl.source import SourceFile  # noqa: E402
from behavior_inputs import Mutator, SeedBehaviors, seed_inputs  # noqa: E402
from xabsl.runtime.engine import Engine  # noqa: E402  (C++: libFuzzer's own target covers it)


ODD_SEEDS = Path(__file__).resolve().parent / "seeds"


class CompiledOutputRefused(Exception):
    """The engine does not load intermediate code the compiler emitted without errors."""


class StateReparseDiffers(Exception):
    """Re-parsing one edited state gave another tree than parsing the whole file."""


class IncrementalAnalysisDiffers(Exception):
    """Analysing only the changed option bodies gave other results than analysing everything."""


def outputs(result) -> tuple:
    """What an analysis gives: its diagnostics and, without errors, the JSON model and (when there
    are agents) the intermediate code and the symbol table (the back ends refuse a Model with errors)."""
    if result.has_errors:
        return result.diagnostics, None
    model = result.model
    compiled = (emit_ic(model), emit_symtab(model)) if model.agents else None
    return result.diagnostics, (emit_model_json(model), compiled)


class Target:
    """One execution per input. Each seed behavior keeps one Workspace from input to input, as the
    editor keeps one while its user types, so an input is analysed incrementally against the
    previous one (only the options it touches are resolved again), through the same code path."""

    def __init__(self, scratch: Path, names: list[str] | None = None) -> None:
        self.behaviors = SeedBehaviors(scratch, names)
        self.cache = ParseCache()
        self.workspaces: dict[Path, Workspace] = {}
        self.seed_edit_workspaces: dict[Path, Workspace] = {}
        self.original_trees: dict[Path, tuple[SourceFile, object] | None] = {}

    def __call__(self, data: bytes) -> None:
        self.run(data)

    def run(self, data: bytes) -> str:
        """One execution; returns how far it got: "errors", "no agent" or "loaded"."""
        agents, changed = self.behaviors.apply(data)
        workspace = self.workspaces.get(agents)
        if workspace is None:
            workspace = self.workspaces[agents] = Workspace(agents, parse_cache=self.cache)
        # Two writes within the file system's time resolution can leave size and mtime equal:
        # forget what was read, so the texts are read again (parses stay cached by content).
        workspace.invalidate()
        result = workspace.analyze()
        for diagnostic in result.diagnostics:
            D.render_text(diagnostic, result.sources.get, relative_to=agents.parent)
        json.loads(D.render_json(result.diagnostics))
        self.check_state_reparse(changed, result.sources.get(changed))
        produced = outputs(result)
        if result.reanalysed_options is not None:
            self.check_incremental(agents, result, produced)
        self.check_seed_edit(agents, changed, result.sources.get(changed), produced)
        model = result.model
        self.draw(model, changed)
        if result.has_errors:
            return "errors"
        compiled = produced[1][1]
        if compiled is None:
            # `xabsl compile` refuses to write intermediate code for it (XB109).
            return "no agent"
        ic, symbols = compiled
        emit_keywords(model)
        engine = Engine()
        engine.use_random_host(symbols, 1, 1)
        loaded = engine.load(ic)
        if not loaded.ok:
            raise CompiledOutputRefused(loaded.text())
        return "loaded"

    def check_state_reparse(self, path: Path, source: SourceFile | None) -> None:
        """The input as an edit of the seed file: when only one state of it changed, re-parsing
        that state must give the tree the analysis parsed whole (or re-parsed) from the input."""
        if path not in self.original_trees:
            original = SourceFile(path, self.behaviors.original_text(path))
            tree, diagnostics = parse(original)
            self.original_trees[path] = None if diagnostics else (original, tree)
        if source is None or self.original_trees[path] is None:
            return
        reparsed = reparse_state(*self.original_trees[path], source)
        if reparsed is not None and reparsed != self.cache.get(path, source.text, source.encoding).ast:
            raise StateReparseDiffers(str(path))

    def check_incremental(self, agents: Path, result, produced: tuple) -> None:
        """An incremental result must equal a fresh analysis of the same files (a new Workspace
        with the shared parse cache: the parses are the same, the semantic analysis is new)."""
        fresh = Workspace(agents, parse_cache=self.cache).analyze()
        self.compare(result.reanalysed_options, produced, outputs(fresh), agents)

    def check_seed_edit(self, agents: Path, path: Path, source: SourceFile | None, produced: tuple) -> None:
        """An input that edits only option bodies of the seed file, analysed incrementally in a
        Workspace that has seen only such inputs, must give what the main analysis (nearly always
        a whole one) `produced`."""
        if source is None:
            return
        seed = self.cache.get(path, self.behaviors.original_text(path), "utf-8").ast
        if not same_declarations(seed, self.cache.get(path, source.text, source.encoding).ast):
            return
        workspace = self.seed_edit_workspaces.get(agents)
        if workspace is None:  # its own parse cache: the main one keeps only the last text of a file
            workspace = self.seed_edit_workspaces[agents] = Workspace(agents)
        workspace.invalidate()
        incremental = workspace.analyze()
        if incremental.reanalysed_options is not None:
            self.compare(incremental.reanalysed_options, outputs(incremental), produced, agents)

    @staticmethod
    def compare(reanalysed, incremental: tuple, whole: tuple, agents: Path) -> None:
        """`outputs` of an incremental analysis (`reanalysed`: its options resolved again) against
        those of a whole one."""
        if incremental != whole:
            raise IncrementalAnalysisDiffers(f"{sorted(reanalysed)} in {agents}")

    @staticmethod
    def draw(model, changed: Path) -> None:
        """The graphs of the options in the changed file (all of them would be slow), the agents'
        trees and the call graph."""
        for option in model.options.values():
            if option.file != changed:
                continue
            graphs.option_graph_dot(model, option.name)
            for state in option.states:
                graphs.decision_tree_dot(model, option.name, state.name)
        for agent in model.agents:
            graphs.agent_tree_dot(model, agent.name)
        graphs.call_graph_dot(model)


def instrument_xabsl() -> None:
    """Coverage for the project's own functions only (instrumenting the standard library too
    makes every execution ten times slower). The editable install imports xabsl through its own
    loader, which atheris's import hook skips, so the loaded functions are instrumented."""
    for obj in gc.get_objects():
        if inspect.isfunction(obj) and (obj.__module__ or "").startswith("xabsl"):
            atheris.instrument_func(obj)


def write_seeds(directory: Path, names: list[str] | None = None) -> None:
    """The seed corpus: every file of the seed behaviors, and the odd inputs of fuzz/seeds/."""
    directory.mkdir(parents=True, exist_ok=True)
    for number, data in enumerate(seed_inputs(names)):
        (directory / f"seed-{number:03d}").write_bytes(data)
    for odd in sorted(ODD_SEEDS.iterdir()):
        (directory / f"odd-{odd.name}").write_bytes(odd.read_bytes())


def main(argv: list[str]) -> None:
    names = None
    if "--behaviors" in argv[:-1]:
        at = argv.index("--behaviors")
        names = argv[at + 1].split(",")
        argv = argv[:at] + argv[at + 2:]
    if len(argv) == 3 and argv[1] == "--seeds":
        write_seeds(Path(argv[2]), names)
        return
    scratch = tempfile.TemporaryDirectory(prefix="xabsl-fuzz-")
    target = Target(Path(scratch.name), names)
    # atheris.Mutate is looked up per call: Setup() rebinds it to the fuzzing core's.
    mutator = Mutator(target.behaviors.originals, lambda data, max_size: atheris.Mutate(data, max_size))
    instrument_xabsl()
    # The modules, the seed behaviors and their parses live as long as the campaign: keep them out
    # of the collector's passes, which every execution's garbage would otherwise make walk them all.
    gc.freeze()
    atheris.Setup(argv, target, custom_mutator=mutator)
    atheris.Fuzz()


if __name__ == "__main__":
    main(sys.argv)
