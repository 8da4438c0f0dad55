// Prints the tokens the IDE's and the VS Code extension's highlighters make of source files, as
// JSON {path: [[from, to, name], ...]} with UTF-16 offsets into the file's text (line ends as LF).
//   node highlight_tokens.mjs codemirror FILE...   the CodeMirror language (editor/static/js),
//                                                  names are its token names
//   node highlight_tokens.mjs textmate FILE...     the TextMate grammar (editors/vscode), names
//                                                  are a token's scopes, outermost first, joined by spaces
// Read by tests/test_lexers_agree.py, which maps the names to token classes.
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

const [mode, ...files] = process.argv.slice(2);
const lex = { codemirror: codemirrorTokens, textmate: textmateTokens }[mode];
if (!lex) {
  console.error("usage: node highlight_tokens.mjs codemirror|textmate FILE...");
  process.exit(2);
}
/** @type {Record<string, [number, number, string][]>} */
const out = {};
for (const file of files) out[file] = await lex(readFileSync(file, "utf8").replace(/\r\n?/g, "\n"));
process.stdout.write(JSON.stringify(out));
