// @ts-check
// XABSL syntax highlighting as a CodeMirror StreamLanguage, following the lexical rules of the
// language spec, section 1: keywords are decided on the maximal run of [A-Za-z0-9_.-] (so
// `goto_ball` and `state_time.x` are names), dots belong to names, `@name` is an option parameter,
// `/***` header, `/**` doc and `/*` block comments (no nesting; the first `*/` closes), strings and
// ranges `[...]` may span lines.
import { StreamLanguage, LanguageSupport, HighlightStyle, syntaxHighlighting, tags } from "../vendor/codemirror.js";

const CONTROL = new Set(["if", "else", "goto", "stay"]);
const DEFINITION = new Set(["option", "state", "agent", "namespace", "behavior", "enum", "include",
  "common", "decision", "action", "function"]);
const MODIFIER = new Set(["initial", "target", "input", "output", "internal", "const", "capacity",
  "synchronized"]);
const TYPES = new Set(["bool", "float"]);
const ATOMS = new Set(["true", "false"]);
const BUILTINS = new Set(["state_time", "option_time", "action_done", "conflict"]);
/** Keywords after which the next name is being defined. */
const DEFINES = new Set(["option", "state", "agent", "namespace", "behavior"]);

/** Every keyword of spec section 1.4. */
export const KEYWORDS = [...CONTROL, ...DEFINITION, ...MODIFIER, ...TYPES, ...ATOMS, ...BUILTINS].sort();

/**
 * Whether offset `pos` of `text` lies inside a comment, a string or a range literal, as the
 * parser's lexer splits the text (spec 1.3, 1.7, 1.8: comments do not nest, and the search for
 * a comment's end starts after its opener, so an empty-looking doc comment runs on to the next
 * end; strings and ranges have no escapes and may span lines; `[` starts a range only when a `]`
 * follows somewhere). A comment or string still open at the end of the text (being typed)
 * contains `pos` too.
 * @param {string} text  the whole text @param {number} pos
 */
export function inCommentOrString(text, pos) {
  let i = 0;
  while (i < pos) {
    const two = text.slice(i, i + 2);
    let end = -1;
    if (two === "//") end = text.indexOf("\n", i);
    else if (two === "/*") {
      const opener = text.startsWith("/***", i) ? 4 : text.startsWith("/**", i) ? 3 : 2;
      end = text.indexOf("*/", i + opener);
      if (end >= 0) end += 2;
    } else if (text[i] === '"') { end = text.indexOf('"', i + 1); if (end >= 0) end += 1; }
    else if (text[i] === "[" && (end = text.indexOf("]", i + 1)) >= 0) end += 1;
    else { i++; continue; }
    if (end < 0 || end > pos) return true; // still open at pos
    i = end;
  }
  return false;
}

/**
 * The lexer state, with what indentation needs: `depth` open braces, `parens` open parentheses,
 * `header` inside the condition of an `if`, `dangling` an `if (...)` or `else` still waiting for
 * its statement (which is indented one level more).
 * @typedef {{comment: null|"doc"|"block", string: null|"string"|"range", after: null|"goto"|"define",
 *            depth: number, parens: number, header: boolean, dangling: boolean}} LexState
 */

/** @type {import("@codemirror/language").StreamParser<LexState>} */
const parser = {
  name: "xabsl",
  startState: () => ({ comment: null, string: null, after: null, depth: 0, parens: 0, header: false, dangling: false }),
  copyState: (s) => ({ ...s }),
  token(stream, state) {
    if (state.comment) {
      const style = state.comment === "doc" ? "docComment" : "comment";
      if (stream.skipTo("*/")) { stream.pos += 2; state.comment = null; } else stream.skipToEnd();
      return style;
    }
    if (state.string) {
      const close = state.string === "string" ? '"' : "]";
      const style = state.string === "string" ? "string" : "range";
      if (stream.skipTo(close)) { stream.next(); state.string = null; } else stream.skipToEnd();
      return style;
    }
    if (stream.eatSpace()) return null;
    if (stream.match("//")) { stream.skipToEnd(); return "comment"; }
    if (stream.match(/^\/\*\*\*?/)) {
      state.comment = "doc";
      if (stream.skipTo("*/")) { stream.pos += 2; state.comment = null; } else stream.skipToEnd();
      return "docComment";
    }
    if (stream.match("/*")) {
      state.comment = "block";
      if (stream.skipTo("*/")) { stream.pos += 2; state.comment = null; } else stream.skipToEnd();
      return "comment";
    }
    const word = stream.match(/^[A-Za-z_][A-Za-z0-9_.-]*/, false);
    if (word) {
      const run = /** @type {RegExpMatchArray} */ (word)[0];
      if (KEYWORDS.includes(run)) {
        stream.pos += run.length;
        state.after = run === "goto" ? "goto" : DEFINES.has(run) ? "define" : state.after === "define" ? "define" : null;
        if (run === "if") { state.header = true; state.parens = 0; }
        else if (run === "else") state.dangling = true;
        if (CONTROL.has(run)) return "controlKeyword";
        if (TYPES.has(run)) return "typeName";
        if (ATOMS.has(run)) return "bool";
        if (BUILTINS.has(run)) return "builtin";
        if (MODIFIER.has(run)) return "modifier";
        return "definitionKeyword";
      }
      stream.match(/^[A-Za-z_][A-Za-z0-9_.]*/);
      const after = state.after;
      state.after = null;
      if (after === "goto") return "stateName";
      if (after === "define") return "definedName";
      return "variableName";
    }
    if (stream.match(/^@[A-Za-z_][A-Za-z0-9_.]*/)) { state.after = null; return "parameter"; }
    if (stream.match(/^\d+(\.\d*)?/)) { state.after = null; return "number"; }
    if (stream.peek() === '"') {
      stream.next();
      state.string = "string";
      if (stream.skipTo('"')) { stream.next(); state.string = null; } else stream.skipToEnd();
      return "string";
    }
    if (stream.peek() === "[") {
      stream.next();
      state.string = "range";
      if (stream.skipTo("]")) { stream.next(); state.string = null; } else stream.skipToEnd();
      return "range";
    }
    if (stream.match(/^(<=|>=|==|!=|&&|\|\||[%!<>+\-*/=?:|])/)) { state.after = null; return "operator"; }
    const ch = stream.next();
    if (ch === "(") state.parens++;
    else if (ch === ")" && --state.parens <= 0 && state.header) { state.header = false; state.dangling = true; state.parens = 0; }
    else if (ch === "{") { state.depth++; state.dangling = false; }
    else if (ch === "}") { state.depth = Math.max(0, state.depth - 1); state.dangling = false; }
    else if (ch === ";") state.dangling = false;
    if (ch === "(" || ch === ")" || ch === "{" || ch === "}") return "bracket";
    if (ch === ";" || ch === ",") return "punctuation";
    return "invalid";
  },
  languageData: {
    commentTokens: { line: "//", block: { open: "/*", close: "*/" } },
    closeBrackets: { brackets: ["(", "{", '"'] },
    indentOnInput: /^\s*(\}|else)$/,
  },
  tokenTable: {
    docComment: tags.docComment,
    controlKeyword: tags.controlKeyword,
    definitionKeyword: tags.definitionKeyword,
    modifier: tags.modifier,
    typeName: tags.typeName,
    bool: tags.bool,
    builtin: tags.standard(tags.variableName),
    stateName: tags.labelName,
    definedName: tags.definition(tags.variableName),
    parameter: tags.special(tags.variableName),
    range: tags.special(tags.string),
    invalid: tags.invalid,
  },
  // Braces indent by one unit, so does the statement of an `if (...)` or `else` without braces;
  // a line starting with `}` or `else` goes back to the level of its block or `if`.
  indent(state, textAfter, context) {
    if (state.comment || state.string) return null;
    const closing = /^\s*\}/.test(textAfter);
    const level = closing ? state.depth - 1 : state.depth + (state.dangling && !/^\s*else\b/.test(textAfter) ? 1 : 0);
    return Math.max(0, level) * context.unit;
  },
};

export const xabslLanguage = StreamLanguage.define(parser);

export const xabslHighlight = HighlightStyle.define([
  { tag: tags.comment, color: "#6a737d", fontStyle: "italic" },
  { tag: tags.docComment, color: "#2f7d32", fontStyle: "italic" },
  { tag: tags.controlKeyword, color: "#a626a4", fontWeight: "bold" },
  { tag: tags.definitionKeyword, color: "#0b5cad", fontWeight: "bold" },
  { tag: tags.modifier, color: "#0b5cad" },
  { tag: tags.typeName, color: "#b15c00" },
  { tag: tags.bool, color: "#b15c00" },
  { tag: tags.standard(tags.variableName), color: "#c2185b" },
  { tag: tags.labelName, color: "#6b3fa0", fontWeight: "bold" },
  { tag: tags.definition(tags.variableName), color: "#0b5cad" },
  { tag: tags.special(tags.variableName), color: "#00838f" },
  { tag: tags.number, color: "#b15c00" },
  { tag: tags.string, color: "#2e7d32" },
  { tag: tags.special(tags.string), color: "#795548" },
  { tag: tags.operator, color: "#555" },
  { tag: tags.invalid, color: "#d32f2f", textDecoration: "underline wavy" },
]);

/** The XABSL language with its highlighting, as one extension. */
export function xabsl() {
  return new LanguageSupport(xabslLanguage, [syntaxHighlighting(xabslHighlight)]);
}
