// What the IDE's and the VS Code extension's highlighters make of source files, for
// tests/test_lexers_agree.py (which maps their token names to token classes). Offsets are UTF-16
// offsets into a file's text with LF line ends.
//   node highlight_tokens.mjs codemirror FILE...   {path: [[from, to, name], ...]}: the tokens of the
//                                                  CodeMirror language (editor/static/js), by the
//                                                  names its syntax tree gives them
//   node highlight_tokens.mjs textmate FILE...     the same for the TextMate grammar (editors/vscode);
//                                                  a name is the token's scopes, outermost first
//   node highlight_tokens.mjs in-comment-or-string reads {path: [offset, ...]} from stdin, prints
//                                                  {path: [bool, ...]}: the editor's inCommentOrString
//                                                  (which keeps completion out of comments) there
import { readFileSync } from "node:fs";
import { createRequire } from "node:module";
import { fileURLToPath } from "node:url";

const REPO = fileURLToPath(new URL("../../", import.meta.url));
const EXTENSION = `${REPO}editors/vscode/`;

/** @param {string} text @returns {Promise<[number, number, string][]>} */
async function codemirrorTokens(text) {
  const { xabslLanguage } = await import(`${REPO}editor/static/js/xabsl-language.js`);
  const tree = xabslLanguage.parser.parse(text);
  if (tree.length !== text.length) throw new Error(`the CodeMirror parse stopped at ${tree.length} of ${text.length}`);
  /** @type {[number, number, string][]} */
  const tokens = [];
  tree.iterate({ enter(node) { if (node.name !== "Document") tokens.push([node.from, node.to, node.name]); } });
  return tokens;
}

let grammar = null;

/** The extension's grammar, with the TextMate engine and regular expressions VS Code uses. */
async function textmateGrammar() {
  if (grammar) return grammar;
  // vscode-textmate and vscode-oniguruma come with vscode-tmgrammar-test (the extension's lockfile)
  const require = createRequire(`${EXTENSION}package.json`);
  const textmate = require("vscode-textmate");
  const oniguruma = require("vscode-oniguruma");
  const wasm = readFileSync(require.resolve("vscode-oniguruma/release/onig.wasm"));
  await oniguruma.loadWASM(wasm.buffer.slice(wasm.byteOffset, wasm.byteOffset + wasm.byteLength));
  const path = `${EXTENSION}syntaxes/xabsl.tmLanguage.json`;
  const registry = new textmate.Registry({
    onigLib: Promise.resolve({
      createOnigScanner: (patterns) => new oniguruma.OnigScanner(patterns),
      createOnigString: (s) => new oniguruma.OnigString(s),
    }),
    loadGrammar: async (scope) => (scope === "source.xabsl" ? textmate.parseRawGrammar(readFileSync(path, "utf8"), path) : null),
  });
  grammar = { textmate, grammar: await registry.loadGrammar("source.xabsl") };
  return grammar;
}

/** @param {string} text @returns {Promise<[number, number, string][]>} */
async function textmateTokens(text) {
  const { textmate, grammar: g } = await textmateGrammar();
  /** @type {[number, number, string][]} */
  const tokens = [];
  let stack = textmate.INITIAL;
  let offset = 0;
  for (const line of text.split("\n")) {
    const result = g.tokenizeLine(line, stack);
    for (const t of result.tokens) {
      const end = Math.min(t.endIndex, line.length);
      if (end > t.startIndex) tokens.push([offset + t.startIndex, offset + end, t.scopes.join(" ")]);
    }
    stack = result.ruleStack;
    offset += line.length + 1;
  }
  return tokens;
}

/** @param {string} path */
const readSource = (path) => readFileSync(path, "utf8").replace(/\r\n?/g, "\n");

const [mode, ...files] = process.argv.slice(2);
const lex = { codemirror: codemirrorTokens, textmate: textmateTokens }[mode];
if (mode === "in-comment-or-string") {
  const { inCommentOrString } = await import(`${REPO}editor/static/js/xabsl-language.js`);
  const offsets = JSON.parse(readFileSync(0, "utf8"));
  /** @type {Record<string, boolean[]>} */
  const inside = {};
  for (const [path, list] of Object.entries(offsets)) {
    const text = readSource(path);
    inside[path] = list.map((/** @type {number} */ pos) => inCommentOrString(text, pos));
  }
  process.stdout.write(JSON.stringify(inside));
} else if (lex) {
  /** @type {Record<string, [number, number, string][]>} */
  const out = {};
  for (const file of files) out[file] = await lex(readSource(file));
  process.stdout.write(JSON.stringify(out));
} else {
  console.error("usage: node highlight_tokens.mjs codemirror|textmate FILE... | in-comment-or-string");
  process.exitCode = 2;
}
