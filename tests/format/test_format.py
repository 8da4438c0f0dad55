"""`xabsl fmt` and `xabsl.format.format_source`: the layout rules and the formatter's guarantees.

Guarantees, on every behavior of the repository: the intermediate code compiled after formatting
is byte-identical to the one before; formatting is idempotent; every comment survives. Files that
do not parse are left untouched; `--check` and `--diff` write nothing; writes are atomic.
"""
from __future__ import annotations

import os
import random
import shutil
from pathlib import Path

import pytest
from hypothesis import given, settings, strategies as st

from xabsl.cli import main
from xabsl.compiler import compile_project
from xabsl.compiler.backends.ic import emit_ic
from xabsl.format import format_source
from xabsl.parser import parse_layout
from xabsl.source import SourceFile

REPO = Path(__file__).resolve().parents[2]


def _behaviors() -> dict[str, tuple[Path, list[str]]]:
    """(directory to copy, agents files inside it) for every behavior in the repository. The example
    behaviors are copied together: the ball chaser includes the soccer symbols."""
    examples = REPO / "examples" / "behaviors"
    found = {"examples": (examples, sorted(str(p.relative_to(examples)) for p in examples.rglob("agents.xabsl")))}
    for parent in (REPO / "tests" / "fixtures", REPO / "tests" / "golden"):
        for agents in sorted(parent.glob("*/agents.xabsl")):
            found[agents.parent.name] = (agents.parent, ["agents.xabsl"])
    return found


BEHAVIORS = _behaviors()


def sources(root: Path) -> list[Path]:
    return sorted(p for p in root.rglob("*") if p.suffix in (".xabsl", ".yabsl"))


def comments_of(text: str) -> list[str]:
    """Every comment (plain, doc and header), each line stripped: the formatter may re-indent them."""
    layout = parse_layout(SourceFile(Path("x.xabsl"), text))
    spans = list(layout.comments) + [t.span for t in layout.tokens if t.type in ("DOC_COMMENT", "INITIAL_COMMENT")]
    return sorted("\n".join(line.strip() for line in text[s.start:s.end].splitlines()) for s in spans)


def fmt(text: str) -> str:
    result = format_source(text)
    assert result.diagnostics == () and result.text is not None
    return result.text


@pytest.mark.parametrize("name", sorted(BEHAVIORS))
def test_repository_behaviors_compile_identically_after_formatting(name, tmp_path, capsys):
    original, agents_files = BEHAVIORS[name]
    assert agents_files, f"no behavior under {original}"
    copy = tmp_path / name
    shutil.copytree(original, copy)
    before = {a: emit_ic(_compiled(copy / a)) for a in agents_files}
    texts = {p: p.read_text() for p in sources(copy)}
    assert texts, f"no sources under {original}"

    assert main(["fmt", str(copy)]) == 0
    for path, text in texts.items():
        formatted = path.read_text()
        assert comments_of(formatted) == comments_of(text), path
        assert fmt(formatted) == formatted, f"formatting {path} again changes it"
    for agents, ic in before.items():
        assert emit_ic(_compiled(copy / agents)) == ic, agents
    capsys.readouterr()
    assert main(["fmt", "--check", str(copy)]) == 0


def _compiled(agents: Path):
    result = compile_project(agents)
    assert not result.has_errors, [d.message for d in result.diagnostics]
    return result.model


# ---- layout rules -------------------------------------------------------------------------------

def test_the_bundled_examples_are_in_the_canonical_layout(capsys):
    # `xabsl fmt --check` is what a project's CI would run; the examples set the standard.
    assert main(["fmt", "--check", str(REPO / "examples")]) == 0, capsys.readouterr().out


def test_canonical_layout_of_an_option():
    source = """/** doc */ option   demo
{
    float @p [0..1] "mm" ;
  common decision { if(@p>0.5)goto b; }
  initial state a{decision{else if ( state_time>1&&!(@p<2) ) {goto b;} else stay;}
   action{ out.x=-@p*2+f(a=1,b=- -2,) ; sub option(q=1) ; bb behavior() ; }}
  target state b capacity 2 { action{ } }
}"""
    assert fmt(source) == """/** doc */
option demo {
  float @p [0..1] "mm";
  common decision {
    if (@p > 0.5)
      goto b;
  }
  initial state a {
    decision {
      else if (state_time > 1 && !(@p < 2)) {
        goto b;
      }
      else
        stay;
    }
    action {
      out.x = -@p * 2 + f(a = 1, b = - -2);
      sub option(q = 1);
      bb behavior();
    }
  }
  target state b capacity 2 {
    action {}
  }
}
"""


def test_canonical_layout_of_declarations():
    source = """namespace s("S"){
enum e{a,b};
enum f internal {
 x, y
};
float input i [0..1] "mm" (float p;bool q;);
  float input j(
  /** doc */ float p;);
float const c=-4.5 "mm";const d = 2;
behavior b{float p;}
behavior none{
}
}
"""
    assert fmt(source) == """namespace s("S") {
  enum e { a, b };
  enum f internal {
    x,
    y
  };
  float input i [0..1] "mm" (float p; bool q;);
  float input j (
    /** doc */
    float p;
  );
  float const c = -4.5 "mm";
  const d = 2;
  behavior b {
    float p;
  }
  behavior none {}
}
"""


def test_agents_file_keeps_header_includes_and_blank_lines():
    source = """/***
Title: demo
*/


include   "a.xabsl" ;
include "b.xabsl";
// options
include "c.xabsl";
agent  x("X" ,root);

agent y("Y",root);
"""
    assert fmt(source) == """/***
Title: demo
*/

include "a.xabsl";
include "b.xabsl";
// options
include "c.xabsl";
agent x("X", root);

agent y("Y", root);
"""


def test_comments_stay_where_they_were():
    source = """// first
option x { // after the brace
  initial state a {
    decision {
      if (state_time > 1 && /* inline */ option_time < 2 // why
          || true)
        goto a;
      else
        stay; /* trailing */
    }
    action {
      y = 1 +
  // own line inside an expression
        2;

      // before the closing brace
    }
  }
    /* a block
       comment */
}
// last
"""
    out = fmt(source)
    assert comments_of(out) == comments_of(source)
    assert fmt(out) == out
    lines = out.splitlines()
    assert lines[0] == "// first"
    assert lines[1] == "option x { // after the brace"
    assert "      if (state_time > 1 && /* inline */ option_time < 2 // why" in lines
    assert "          || true)" in lines
    assert "        stay; /* trailing */" in lines
    assert "          // own line inside an expression" in lines
    assert lines[lines.index("      // before the closing brace") - 1] == ""
    assert "  /* a block\n     comment */" in out   # moved two columns left, continuation too
    assert lines[-1] == "// last"


def test_blank_lines_are_collapsed_and_never_before_a_closing_brace():
    out = fmt("option x {\n\n\n\n  initial state a {\n    action {\n      y = 1;\n\n\n      z = 2;\n\n    }\n\n  }\n}\n")
    assert out == "option x {\n\n  initial state a {\n    action {\n      y = 1;\n\n      z = 2;\n    }\n  }\n}\n"


def test_line_ends_are_kept():
    out = fmt("option x {\r\n  initial state a {\r\n action { y = 1; } }\r\n}\r\n")
    assert out == "option x {\r\n  initial state a {\r\n    action {\r\n      y = 1;\r\n    }\r\n  }\r\n}\r\n"


def test_whitespace_is_all_that_matters():
    """Any spacing and indentation of a file (with the same line breaks and blank lines) formats the same."""
    rng = random.Random(7)

    def pad(least: int) -> str:
        return "".join(rng.choice(" \t") for _ in range(rng.randint(least, 3)))

    def shaken_gap(gap: str) -> str:
        newlines = gap.count("\n")
        if newlines == 0:
            return pad(1 if gap else 0)
        return pad(0) + "\n" * (1 if newlines == 1 else rng.randint(2, 4)) + pad(0)

    paths = sources(REPO / "examples" / "behaviors") + sources(REPO / "tests" / "golden")
    assert len(paths) > 20
    for path in paths:
        text = path.read_text()
        layout = parse_layout(SourceFile(path, text))
        pieces = sorted([t.span for t in layout.tokens] + list(layout.comments), key=lambda s: s.start)
        out, pos = [], 0
        for span in pieces:
            out.append(shaken_gap(text[pos:span.start]))
            out.append(text[span.start:span.end])
            pos = span.end
        shaken = "".join(out) + "\n"
        assert shaken != text
        assert fmt(shaken) == fmt(text), path


# ---- the command ----------------------------------------------------------------------------------

UGLY = "option x{initial state a{action{y=1;}}}\n"
PRETTY = "option x {\n  initial state a {\n    action {\n      y = 1;\n    }\n  }\n}\n"


def test_check_exits_1_and_writes_nothing(tmp_path, capsys):
    path = tmp_path / "x.xabsl"
    path.write_text(UGLY)
    assert main(["fmt", "--check", str(path)]) == 1
    assert path.read_text() == UGLY
    assert f"would reformat {path}" in capsys.readouterr().err
    path.write_text(PRETTY)
    assert main(["fmt", "--check", str(path)]) == 0


def test_diff_prints_a_unified_diff(tmp_path, capsys):
    path = tmp_path / "x.xabsl"
    path.write_text(UGLY)
    assert main(["fmt", "--diff", str(path)]) == 1
    out = capsys.readouterr().out
    assert out.startswith(f"--- {path}\n+++ {path} (formatted)\n@@ ")
    assert "-option x{initial state a{action{y=1;}}}\n" in out and "+      y = 1;\n" in out
    assert path.read_text() == UGLY


def test_writes_are_atomic_and_keep_mode_and_encoding(tmp_path, capsys):
    path = tmp_path / "x.xabsl"
    path.write_bytes("// caf\xe9\noption x{initial state a{action{y=1;}}}\n".encode("latin-1"))
    os.chmod(path, 0o640)
    inode = path.stat().st_ino
    assert main(["fmt", str(tmp_path)]) == 0
    assert path.read_bytes() == ("// caf\xe9\n" + PRETTY).encode("latin-1")
    assert path.stat().st_mode & 0o777 == 0o640
    assert path.stat().st_ino != inode            # replaced by a rename, not rewritten in place
    assert [p.name for p in tmp_path.iterdir()] == ["x.xabsl"]   # no temporary file left
    assert "reformatted" in capsys.readouterr().err


def test_a_file_that_does_not_parse_is_left_untouched(tmp_path, capsys):
    bad = tmp_path / "bad.xabsl"
    good = tmp_path / "good.xabsl"
    bad.write_text("option x {\n  state a { action { x = ; } }\n}\n")
    good.write_text(UGLY)
    before = bad.stat().st_mtime_ns
    assert main(["fmt", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert f"{bad}:2:26: error[X2537]: unexpected `;`" in err
    assert bad.read_text() == "option x {\n  state a { action { x = ; } }\n}\n"
    assert bad.stat().st_mtime_ns == before
    assert good.read_text() == PRETTY   # the other files are still formatted


def test_format_source_reports_syntax_errors_without_text():
    result = format_source("option x {", "o.xabsl")
    assert result.text is None and not result.changed
    assert [d.code for d in result.diagnostics] == ["X2555"]
    assert str(result.diagnostics[0].span.file) == "o.xabsl"


def test_missing_path_is_a_usage_error(tmp_path, capsys):
    assert main(["fmt", str(tmp_path / "nothere")]) == 2
    assert "no such file or directory" in capsys.readouterr().err


# ---- comments anywhere (property) ----------------------------------------------------------------

_SAMPLES = [p for p in sources(REPO / "examples" / "behaviors") + sources(REPO / "tests" / "golden")
            if p.name != "agents.xabsl"][:12]
# each with a space first: `*` followed by `//` would lex as `*/`
_COMMENTS = [" // note\n", " /* note */", "\n/* two\n   lines */\n", "\n// own line\n", " /** doc? */ "]


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(_SAMPLES), st.lists(st.tuples(st.integers(0, 10_000), st.sampled_from(_COMMENTS)),
                                           min_size=1, max_size=6))
def test_comments_anywhere_survive_and_change_no_token(path, insertions):
    """Comments put between any two tokens: the file still formats (or, where a doc comment is not
    allowed, fails to parse before and after alike), keeps every comment and every token, and
    formatting it again changes nothing."""
    text = path.read_text()
    layout = parse_layout(SourceFile(path, text))
    gaps = [t.span.end for t in layout.tokens]
    for at, comment in sorted(((gaps[i % len(gaps)], c) for i, c in insertions), reverse=True):
        text = text[:at] + comment + text[at:]
    result = format_source(text)
    if result.text is None:   # only a misplaced doc comment may break it, with a syntax error that says where
        assert any("doc" in c for _i, c in insertions)
        assert any(d.is_error and d.span is not None for d in result.diagnostics), result.diagnostics
        return
    out = result.text
    assert comments_of(out) == comments_of(text)
    tokens = lambda t: [(k.type, str(k)) for k in parse_layout(SourceFile(path, t)).tokens if k.type != "COMMA"]
    assert tokens(out) == tokens(text)
    assert fmt(out) == out
