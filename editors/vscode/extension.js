// @ts-check
// The XABSL extension: the language client that starts `xabsl lsp` (everything language-related
// comes from the server) and the "Show option graph" webview, which shows the live option graph of
// the option under the cursor (DOT from the server's `xabsl/optionGraph` request, the graph builder
// of the IDE, laid out in the webview by @viz-js/viz). scripts/build.mjs bundles it into dist/.
"use strict";

const fs = require("fs");
const path = require("path");
const vscode = require("vscode");
const { LanguageClient, TransportKind } = require("vscode-languageclient/node");

const OPTION_GRAPH = "xabsl/optionGraph";
const GRAPH_DELAY_MS = 150; // after the last edit or cursor move, so typing is never waited on

/** @type {LanguageClient | undefined} */
let client;

/** @returns {LanguageClient} */
function createClient() {
  const config = vscode.workspace.getConfiguration("xabsl");
  const [command, ...args] = config.get("server.command") ?? ["xabsl", "lsp"];
  const agentsFile = config.get("agentsFile") || undefined;
  return new LanguageClient("xabsl", "XABSL", { command, args, transport: TransportKind.stdio }, {
    documentSelector: [{ scheme: "file", language: "xabsl" }],
    synchronize: { fileEvents: vscode.workspace.createFileSystemWatcher("**/*.{xabsl,yabsl}") },
    initializationOptions: agentsFile ? { agentsFile } : undefined,
  });
}

/** The webview of the option graph: one panel, following the active XABSL editor. */
class GraphPanel {
  /** @param {vscode.ExtensionContext} context */
  constructor(context) {
    this.context = context;
    const roots = [vscode.Uri.joinPath(context.extensionUri, "media"), vscode.Uri.joinPath(context.extensionUri, "dist")];
    this.panel = vscode.window.createWebviewPanel("xabsl.optionGraph", "Option graph",
      { viewColumn: vscode.ViewColumn.Beside, preserveFocus: true },
      { enableScripts: true, localResourceRoots: roots, retainContextWhenHidden: true });
    this.panel.webview.html = this.html();
    /** @type {NodeJS.Timeout | undefined} */
    this.timer = undefined;
    this.expandCommon = false;
    /** @type {vscode.TextEditor | undefined} the editor whose option is shown */
    this.editor = undefined;
    this.panel.webview.onDidReceiveMessage((message) => this.onMessage(message));
    this.subscriptions = [
      vscode.window.onDidChangeTextEditorSelection((e) => this.schedule(e.textEditor)),
      vscode.window.onDidChangeActiveTextEditor((editor) => editor && this.schedule(editor)),
      vscode.workspace.onDidChangeTextDocument((e) => {
        const editor = vscode.window.activeTextEditor;
        if (editor && e.document === editor.document) this.schedule(editor);
      }),
    ];
    this.panel.onDidDispose(() => {
      this.subscriptions.forEach((s) => s.dispose());
      clearTimeout(this.timer);
      GraphPanel.current = undefined;
    });
  }

  /** @returns {string} */
  html() {
    const webview = this.panel.webview;
    const media = vscode.Uri.joinPath(this.context.extensionUri, "media");
    const template = fs.readFileSync(path.join(this.context.extensionPath, "media", "graph-view.html"), "utf8");
    const values = {
      csp: `default-src 'none'; img-src ${webview.cspSource} data:; style-src ${webview.cspSource}; `
        + `script-src ${webview.cspSource} 'wasm-unsafe-eval';`,
      style: webview.asWebviewUri(vscode.Uri.joinPath(media, "graph-view.css")).toString(),
      script: webview.asWebviewUri(vscode.Uri.joinPath(media, "graph-view.js")).toString(),
      viz: webview.asWebviewUri(vscode.Uri.joinPath(this.context.extensionUri, "dist", "viz.js")).toString(),
    };
    return template.replace(/\{\{(\w+)\}\}/g, (_, key) => values[/** @type {keyof values} */ (key)]);
  }

  /** @param {vscode.TextEditor} editor */
  schedule(editor) {
    if (editor.document.languageId !== "xabsl") return;
    clearTimeout(this.timer);
    this.timer = setTimeout(() => this.update(editor), GRAPH_DELAY_MS);
  }

  /** @param {vscode.TextEditor} editor */
  async update(editor) {
    if (!client) return;
    this.editor = editor;
    try {
      const { line, character } = editor.selection.active;
      const graph = await client.sendRequest(OPTION_GRAPH, {
        uri: client.code2ProtocolConverter.asUri(editor.document.uri), position: { line, character },
        expandCommon: this.expandCommon });
      this.panel.title = graph.option ? `Option graph: ${graph.option}` : "Option graph";
      this.panel.webview.postMessage({ type: "graph", graph });
    } catch (error) {
      this.panel.webview.postMessage({ type: "graph", graph: { ok: false, error: String(error) } });
    }
  }

  /**
   * From the webview: a click on a state node (show its declaration), or the "expand the common
   * decision" switch (draw the graph again).
   * @param {{type: string, uri: string, range: any, value: boolean}} message
   */
  async onMessage(message) {
    if (message.type === "expandCommon") {
      this.expandCommon = message.value;
      if (this.editor) this.update(this.editor);
      return;
    }
    if (message.type !== "reveal") return;
    const { start, end } = message.range;
    const range = new vscode.Range(start.line, start.character, end.line, end.character);
    const editor = await vscode.window.showTextDocument(vscode.Uri.parse(message.uri),
      { viewColumn: vscode.ViewColumn.One, selection: range });
    editor.revealRange(range, vscode.TextEditorRevealType.InCenterIfOutsideViewport);
  }

  /** @param {vscode.ExtensionContext} context */
  static show(context) {
    if (GraphPanel.current) GraphPanel.current.panel.reveal(vscode.ViewColumn.Beside, true);
    else GraphPanel.current = new GraphPanel(context);
    const editor = vscode.window.activeTextEditor;
    if (editor) GraphPanel.current.update(editor);
  }
}
/** @type {GraphPanel | undefined} */
GraphPanel.current = undefined;

/** @param {vscode.ExtensionContext} context */
async function activate(context) {
  client = createClient();
  context.subscriptions.push(
    vscode.commands.registerCommand("xabsl.showOptionGraph", () => GraphPanel.show(context)),
    vscode.commands.registerCommand("xabsl.restartServer", async () => {
      if (client) await client.stop();
      client = createClient();
      await client.start();
    }),
  );
  await client.start();
}

async function deactivate() {
  if (client) await client.stop();
}

module.exports = { activate, deactivate };
