"""The formatter's output stream: source tokens in order, canonical whitespace between them, and
the source's comments and blank lines carried over.

The layout rules (printer.py) walk the syntax tree and ask for each token by its kind; the writer
takes the next token of the source's token stream, checks that it is of that kind and writes its
text exactly as in the source. The output is therefore the source's token sequence with new
whitespace, which is what keeps the compiled code identical. Whitespace is requested, not written:
`space()` and `newline()` raise the separator before the next token, so a comment or blank line
found in between can be put in the right place first.

Comments are placed by where they were: a comment on the line of the token before it stays at the
end of that line; a comment on a line of its own gets a line of its own, indented like the code
after it. A line comment always ends its line; if that happens inside an expression, the
expression continues on the next line, indented by two more levels. One blank line is kept where
the source had one or more, at places the rules allow (between declarations, states, statements),
never directly before a closing brace.
"""
from __future__ import annotations

from ..parser import SourceLayout

INDENT = "  "
CONTINUATION = 2
"""Extra indentation levels of a line that continues a statement after a line comment."""

_NONE, _SPACE, _NEWLINE = 0, 1, 2


class LayoutMismatch(RuntimeError):
    """The layout rules and the token stream disagree (a bug of the formatter, not of the input)."""


class LayoutWriter:
    """Writes the tokens of one parsed file with the separators the layout rules ask for."""

    def __init__(self, layout: SourceLayout):
        self._text = layout.source.text
        self._tokens = layout.tokens
        self._comments = layout.comments
        self._next_token = 0
        self._next_comment = 0
        self._out: list[str] = []
        self._column = 0               # length of the output's current line
        self.indent = 0
        self._pending = _NONE          # separator requested before the next token
        self._blank_ok = False         # may the next line be preceded by a blank line
        self._break = False            # a comment ended the line: the next token starts a new one
        self._source_end = 0           # source offset after the last token or comment written

    # ---- what the layout rules call ---------------------------------------------------------

    def peek(self, ahead: int = 0) -> str | None:
        """The kind of a coming source token (None at the end of the file)."""
        i = self._next_token + ahead
        return self._tokens[i].type if i < len(self._tokens) else None

    def list_breaks(self) -> bool:
        """Whether the bracketed list opened by the next token was written over several lines
        (a line break after the opener) or holds a comment."""
        tokens, i = self._tokens, self._next_token
        opener, depth, j = tokens[i], 0, i
        while j < len(tokens):
            if tokens[j].type in ("LPAR", "LBRACE"):
                depth += 1
            elif tokens[j].type in ("RPAR", "RBRACE"):
                depth -= 1
                if depth == 0:
                    break
            j += 1
        if j >= len(tokens) or j == i + 1:
            return False
        if "\n" in self._text[opener.span.end:tokens[i + 1].span.start]:
            return True
        end = tokens[j].span.start
        for comment in self._comments[self._next_comment:]:   # in source order
            if comment.start >= end:
                return False
            if comment.start >= opener.span.end:
                return True
        return False

    def space(self) -> None:
        self._pending = max(self._pending, _SPACE)

    def newline(self, blank_ok: bool = False) -> None:
        """The next token starts a line; with `blank_ok`, after one blank line if the source had one."""
        self._pending = _NEWLINE
        self._blank_ok = blank_ok

    def glue(self) -> None:
        """No separator before the next token (unless a comment comes in between)."""
        self._pending = _NONE

    def token(self, *kinds: str) -> None:
        """Write the next source token, which must be of one of `kinds`."""
        tok = self._take(kinds)
        self._comments_before(tok.span.start)
        self._separate(tok.span.start)
        self._write(self._text[tok.span.start:tok.span.end])
        self._source_end = tok.span.end
        self._pending = _NONE

    def optional(self, kind: str) -> bool:
        """Write the next token if it is of `kind`; whether it was."""
        if self.peek() != kind:
            return False
        self.token(kind)
        return True

    def drop(self, kind: str) -> None:
        """Consume the next token (of `kind`) without writing it: a separator the layout leaves out."""
        tok = self._take((kind,))
        self._comments_before(tok.span.start)

    def comments_before_next(self) -> None:
        """Write the comments before the next token now, at the current indentation."""
        self._comments_before(self._next_start())

    def has_comment_before_next(self) -> bool:
        return (self._next_comment < len(self._comments)
                and self._comments[self._next_comment].start < self._next_start())

    def finish(self, line_end: str = "\n") -> str:
        """The formatted text: everything after the last token too, one line end at the end."""
        if self._next_token != len(self._tokens):
            raise LayoutMismatch(f"{len(self._tokens) - self._next_token} tokens left over at "
                                 f"line {self._tokens[self._next_token].span.line}")
        self.newline(blank_ok=True)
        self._comments_before(len(self._text))
        text = "".join(self._out).rstrip("\n")
        text = text + "\n" if text else ""
        return text.replace("\n", line_end) if line_end != "\n" else text

    # ---- inside -------------------------------------------------------------------------------

    def _next_start(self) -> int:
        """Where the next token starts (the end of the text after the last one)."""
        if self._next_token < len(self._tokens):
            return self._tokens[self._next_token].span.start
        return len(self._text)

    def _take(self, kinds):
        if self._next_token >= len(self._tokens):
            raise LayoutMismatch(f"expected {' or '.join(kinds)} at the end of the file")
        tok = self._tokens[self._next_token]
        if tok.type not in kinds:
            raise LayoutMismatch(f"expected {' or '.join(kinds)}, found {tok.type} at line {tok.span.line}")
        self._next_token += 1
        return tok

    def _blank_in_source(self, start: int) -> bool:
        return self._text.count("\n", self._source_end, start) >= 2

    def _line_start(self, blank: bool, continued: bool) -> None:
        if self._out:
            self._out.append("\n\n" if blank else "\n")
        levels = self.indent + (CONTINUATION if continued else 0)
        self._out.append(INDENT * levels)
        self._column = len(INDENT) * levels

    def _separate(self, start: int) -> None:
        """Write the separator before the token starting at source offset `start`."""
        if self._pending == _NEWLINE:
            self._line_start(self._blank_ok and self._blank_in_source(start), False)
        elif self._break:
            self._line_start(False, True)
        elif self._pending == _SPACE:
            self._write(" ")
        self._break = False
        self._blank_ok = False

    def _write(self, text: str) -> None:
        self._out.append(text)
        last = text.rfind("\n")
        self._column = self._column + len(text) if last < 0 else len(text) - last - 1

    def _comments_before(self, offset: int) -> None:
        comments = self._comments
        while self._next_comment < len(comments) and comments[self._next_comment].start < offset:
            span = comments[self._next_comment]
            self._next_comment += 1
            text = self._text[span.start:span.end]
            if not self._out:
                self._pending, self._blank_ok = _NEWLINE, True
            elif "\n" in self._text[self._source_end:span.start]:
                # a line of its own: at the indentation of the code that follows, or continuing
                # the statement it interrupts; the pending separator stays for that code
                if self._pending == _NEWLINE:
                    self._line_start(self._blank_ok and self._blank_in_source(span.start), False)
                else:
                    self._line_start(False, True)
                self._break = True
            else:
                self._write(" ")
                self._break = self._break or text.startswith("//")
            self._write(_reindent(text, span.col - 1, self._column))
            self._source_end = span.end


def _reindent(comment: str, old_column: int, new_column: int) -> str:
    """A comment's text with its continuation lines moved by as much as its first line moved
    (and no spaces at the ends of its lines).

    Lines are only moved left as far as all of them have leading spaces; a comment with tabs in
    its indentation is left as written."""
    lines = [line.rstrip() for line in comment.replace("\r\n", "\n").replace("\r", "\n").split("\n")]
    delta = new_column - old_column
    if len(lines) == 1 or delta == 0:
        return "\n".join(lines)
    rest = lines[1:]
    if any(line[:len(line) - len(line.lstrip())].count("\t") for line in rest):
        return "\n".join(lines)
    if delta > 0:
        rest = [" " * delta + line if line.strip() else line for line in rest]
    else:
        leading = min((len(line) - len(line.lstrip(" ")) for line in rest if line.strip()), default=0)
        cut = min(-delta, leading)
        rest = [line[cut:] if line.strip() else line.strip() for line in rest]
    return "\n".join([lines[0]] + rest)
