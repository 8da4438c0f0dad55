"""Exit statuses of every subcommand: 1 the behavior has errors, 2 a usage error or unusable input
(a clear message, never a traceback), 70 an internal error (a bug: a short "please report"
message, the traceback only with `--traceback` or XABSL_TRACEBACK=1).

User errors are provoked as a user makes them, in a real `python -m xabsl` process. A bug cannot
be provoked without one, so the internal-error tests put a fault into one pipeline function: in
process (monkeypatch) for check, compile, doc and fmt, and in a real process (a fault installed
before the CLI starts) for the exit status, `--traceback`, the environment variable and the
language server, which answers the failed request and goes on serving.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from fixture_paths import TINY_SOCCER
from lsp.lsp_client import LspClient, ResponseError, position_of
from xabsl import cli

REPO = Path(__file__).resolve().parents[1]
SOCCER = REPO / "examples" / "behaviors" / "soccer"
BALL_CHASER = REPO / "examples" / "behaviors" / "ball_chaser"
TIMEOUT_S = 120

# Installs a fault in the front end, then runs the CLI as the console script does.
FAULTY_CLI = """
import sys
import xabsl.compiler

def compile_project(*args, **kwargs):
    raise RuntimeError("injected fault")

xabsl.compiler.compile_project = compile_project
sys.argv = ["xabsl", *sys.argv[1:]]
from xabsl.cli import entry
entry()
"""

# Installs a fault in the formatter, then serves the language server.
FAULTY_LSP = """
import sys
import xabsl.format

def format_source(*args, **kwargs):
    raise RuntimeError("injected fault")

xabsl.format.format_source = format_source
sys.argv = ["xabsl", "lsp"]
from xabsl.cli import entry
entry()
"""


def _env(**extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k != cli.TRACEBACK_ENV}
    return {**env, **extra}


def xabsl(*args, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    """`python -m xabsl ARGS` in the repository, as a user runs it."""
    return subprocess.run([sys.executable, "-m", "xabsl", *map(str, args)], cwd=REPO, capture_output=True,
                          text=True, env=env or _env(), timeout=TIMEOUT_S)


def faulty_xabsl(*args, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", FAULTY_CLI, *map(str, args)], cwd=REPO, capture_output=True,
                          text=True, env=env or _env(), timeout=TIMEOUT_S)


@pytest.fixture
def broken_behavior(tmp_path) -> Path:
    """The tiny_soccer fixture with a `goto` to a state that does not exist."""
    root = tmp_path / "broken"
    shutil.copytree(TINY_SOCCER, root, ignore=shutil.ignore_patterns("expected"))
    option = root / "Options" / "go_to_ball.xabsl"
    text = option.read_text()
    assert "goto arrived" in text
    option.write_text(text.replace("goto arrived", "goto arived", 1))
    return root


# ---- the table ----------------------------------------------------------------------------------

def test_help_and_readme_list_the_exit_statuses():
    result = xabsl("--help")
    assert result.returncode == 0, result.stderr
    for row in ("0    success", "1    the behavior has errors", "2    usage error", "70   internal error",
                "130  interrupted", "--traceback"):
        assert row in result.stdout, row
    readme = (REPO / "README.md").read_text(encoding="utf-8")
    assert "| 70 |" in readme and "--traceback" in readme and cli.TRACEBACK_ENV in readme


# ---- user errors: 1 or 2, a message, no traceback -----------------------------------------------

def _user_error_cases(tmp: Path) -> list[tuple[list, str]]:
    missing = tmp / "missing.xabsl"
    bad_toml = tmp / "bad.toml"
    bad_toml.write_text("garbage [[[\n")
    not_a_result = tmp / "old.json"
    not_a_result.write_text("{")
    return [
        (["check", missing], "missing.xabsl: no such file"),
        (["check", TINY_SOCCER, "--format", "xml"], "invalid choice: 'xml'"),
        (["compile", TINY_SOCCER], "give at least one output"),
        (["compile", TINY_SOCCER, "-o", tmp / "no" / "dir" / "out.ic"], "cannot write"),
        (["doc", missing, "-o", tmp / "site"], "no such file"),
        (["doc", TINY_SOCCER, "-o", REPO / "README.md"], "is not a directory"),
        (["fmt", missing], "no such file or directory"),
        (["diff", "no-such-revision", TINY_SOCCER / "agents.xabsl"], "unknown revision 'no-such-revision'"),
        (["diff", "HEAD", TINY_SOCCER / "agents.xabsl", "--html", REPO / "README.md"], "cannot write"),
        (["run", "--ic", tmp / "missing.ic"], "cannot read"),
        (["run", "--ic", tmp / "missing.ic", "--ticks", "many"], "invalid int value: 'many'"),
        (["sim", SOCCER, "--seconds", "-1"], "--seconds must be between 0 and 36000"),
        (["sim", SOCCER, "--profile", "nao"], "--profile: no profile 'nao' (profiles: aibo)"),
        (["sim", SOCCER, "--solution", "ball_model"], "--solution wants MODULE=NAME"),
        (["sim", SOCCER, "--solution", "ball_model=nope", "--seconds", "1"], "module ball_model has no solution"),
        (["sim", SOCCER, "--log", tmp / "no" / "dir" / "game.jsonl", "--seconds", "1"], "cannot write"),
        (["test", bad_toml], "bad.toml:1:9: not valid TOML"),
        (["test", tmp], "no scenario files"),
        (["tournament", BALL_CHASER, SOCCER, "--games", "3"], "--games must be even"),
        (["tournament", BALL_CHASER, SOCCER, "--games", "2", "--against", not_a_result], "not a tournament result"),
        (["edit", missing, "--no-browser"], "does not exist"),
        (["lsp", "--agents", missing], "no such file"),
        (["frobnicate"], "invalid choice: 'frobnicate'"),
        ([], "usage: xabsl"),
    ]


def test_user_errors_are_status_2_with_a_message(tmp_path):
    wrong = []
    for args, message in _user_error_cases(tmp_path):
        result = xabsl(*args)
        if (result.returncode != cli.EXIT_USAGE or message not in result.stderr or "Traceback" in result.stderr
                or "xabsl: internal error" in result.stderr):
            wrong.append(f"xabsl {' '.join(map(str, args))}: status {result.returncode}\n{result.stderr}")
    assert wrong == []


def test_a_behavior_with_errors_is_status_1(broken_behavior, tmp_path):
    for args in (["check", broken_behavior], ["compile", broken_behavior, "-o", tmp_path / "out.ic"],
                 ["doc", broken_behavior, "-o", tmp_path / "site"]):
        result = xabsl(*args)
        output = result.stdout + result.stderr
        assert result.returncode == cli.EXIT_ERRORS, output
        assert "error[X5552]: option `go_to_ball` has no state `arived`" in output, output
        assert "Traceback" not in output and "xabsl: internal error" not in output
    assert not (tmp_path / "out.ic").exists()
    result = xabsl("sim", SOCCER, "--agent", "nobody", "--seconds", "1")
    assert result.returncode == cli.EXIT_ERRORS and "no agent `nobody`" in result.stderr, result.stderr


# ---- internal errors: 70 and a short message ----------------------------------------------------

def _fail(*args, **kwargs):
    raise RuntimeError("injected fault")


def _assert_internal_error(err: str, command: str, traceback: bool = False) -> None:
    assert "xabsl: internal error: RuntimeError: injected fault\n" in err, err
    assert f"please report it, with the output of `xabsl --traceback {command}`" in err, err
    assert ("Traceback (most recent call last)" in err) is traceback, err


def test_a_bug_in_check_is_status_70_not_1(monkeypatch, capsys):
    import xabsl.compiler
    monkeypatch.setattr(xabsl.compiler, "compile_project", _fail)
    assert cli.main(["check", str(TINY_SOCCER)]) == cli.EXIT_INTERNAL_ERROR
    _assert_internal_error(capsys.readouterr().err, f"check {TINY_SOCCER}")
    assert cli.main(["--traceback", "check", str(TINY_SOCCER)]) == cli.EXIT_INTERNAL_ERROR
    err = capsys.readouterr().err
    _assert_internal_error(err, f"check {TINY_SOCCER}", traceback=True)
    assert "in _check" in err   # the frames of the subcommand, down to the fault


def test_the_message_names_a_bare_exception_and_quotes_the_command(monkeypatch, capsys, tmp_path):
    import xabsl.compiler

    def fail(*args, **kwargs):
        raise AssertionError()

    monkeypatch.setattr(xabsl.compiler, "compile_project", fail)
    root = tmp_path / "my behavior"
    shutil.copytree(TINY_SOCCER, root, ignore=shutil.ignore_patterns("expected"))
    assert cli.main(["check", str(root)]) == cli.EXIT_INTERNAL_ERROR
    assert capsys.readouterr().err == ("xabsl: internal error: AssertionError\n"
                                       "this is a bug in xabsl; please report it, with the output of "
                                       f"`xabsl --traceback check '{root}'`\n")


def test_a_bug_in_a_back_end_is_status_70_and_writes_nothing(monkeypatch, capsys, tmp_path):
    from xabsl.compiler.backends import ic
    monkeypatch.setattr(ic, "emit_ic", _fail)
    out = tmp_path / "out.ic"
    assert cli.main(["compile", str(TINY_SOCCER), "-o", str(out)]) == cli.EXIT_INTERNAL_ERROR
    _assert_internal_error(capsys.readouterr().err, f"compile {TINY_SOCCER} -o {out}")
    assert list(tmp_path.iterdir()) == []


def test_a_bug_in_the_documentation_generator_is_status_70_not_2(monkeypatch, capsys, tmp_path):
    import docs_gen
    monkeypatch.setattr(docs_gen, "generate_site", _fail)
    out = tmp_path / "site"
    assert cli.main(["doc", str(TINY_SOCCER), "-o", str(out)]) == cli.EXIT_INTERNAL_ERROR
    _assert_internal_error(capsys.readouterr().err, f"doc {TINY_SOCCER} -o {out}")


def test_a_bug_the_formatter_catches_is_status_70_and_leaves_that_file(monkeypatch, capsys, tmp_path):
    from xabsl.format import LayoutMismatch, fmt_command
    ugly = "option x{initial state a{action{y=1;}}}\n"
    victim, other = tmp_path / "victim.xabsl", tmp_path / "other.xabsl"
    victim.write_text(ugly)
    other.write_text(ugly)
    real = fmt_command.format_source

    def format_source(text, path=None):
        if path == victim:
            raise LayoutMismatch("3 tokens left over at the end")
        return real(text, path)

    monkeypatch.setattr(fmt_command, "format_source", format_source)
    assert cli.main(["fmt", str(tmp_path)]) == cli.EXIT_INTERNAL_ERROR
    err = capsys.readouterr().err
    assert f"xabsl: internal error: {victim}: LayoutMismatch: 3 tokens left over at the end" in err, err
    assert "please report it" in err and "1 file reformatted, 0 unchanged, 1 file not formatted" in err, err
    assert victim.read_text() == ugly and other.read_text() != ugly


def test_a_bug_in_a_real_process_is_status_70_with_the_traceback_on_request():
    result = faulty_xabsl("check", TINY_SOCCER)
    assert result.returncode == cli.EXIT_INTERNAL_ERROR, result.stderr
    _assert_internal_error(result.stderr, f"check {TINY_SOCCER}")
    assert result.stderr.count("\n") == 2   # two lines, nothing else
    for flag, env in ((["--traceback"], _env()), ([], _env(XABSL_TRACEBACK="1"))):
        result = faulty_xabsl(*flag, "check", TINY_SOCCER, env=env)
        assert result.returncode == cli.EXIT_INTERNAL_ERROR, result.stderr
        _assert_internal_error(result.stderr, f"check {TINY_SOCCER}", traceback=True)
    result = faulty_xabsl("check", TINY_SOCCER, env=_env(XABSL_TRACEBACK="0"))
    _assert_internal_error(result.stderr, f"check {TINY_SOCCER}")


def test_the_language_server_answers_a_bug_with_an_error_and_goes_on(tmp_path, monkeypatch):
    behavior = tmp_path / "tiny_soccer"
    shutil.copytree(TINY_SOCCER, behavior, ignore=shutil.ignore_patterns("expected"))
    real_popen = subprocess.Popen
    with monkeypatch.context() as m:   # the client starts the faulty server instead of `xabsl lsp`
        m.setattr(subprocess, "Popen", lambda _command, **kw: real_popen([sys.executable, "-c", FAULTY_LSP], **kw))
        server = LspClient()
    try:
        server.initialize(behavior)
        path = behavior / "Options" / "go_to_ball.xabsl"
        text = path.read_text()
        uri = server.open(path)
        server.diagnostics(uri, 1)
        with pytest.raises(ResponseError) as failed:
            server.request("textDocument/formatting", {"textDocument": {"uri": uri},
                                                       "options": {"tabSize": 2, "insertSpaces": True}})
        assert failed.value.code == -32603 and "internal error" in failed.value.message
        assert "injected fault" in failed.value.message
        hover = server.request("textDocument/hover", {"textDocument": {"uri": uri},
                                                      "position": position_of(text, "goto arrived", 6)})
        assert "arrived" in hover["contents"]["value"]
    finally:
        status = server.close()
    log = "".join(server.stderr_lines)
    assert log.count("RuntimeError: injected fault") == 1, log   # logged once, with its traceback
    assert status == cli.EXIT_OK
