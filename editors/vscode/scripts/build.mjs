// Builds dist/: extension.js bundled with the language client into one CommonJS file (VS Code
// provides `vscode`), and the @viz-js/viz ES module the webview loads. Run after `npm ci`;
// scripts/package.mjs runs it before packing. The output is git-ignored.
import { build } from "esbuild";
import { copyFileSync, mkdirSync } from "node:fs";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";

const root = resolve(dirname(fileURLToPath(import.meta.url)), "..");
const dist = join(root, "dist");
mkdirSync(dist, { recursive: true });

await build({
  entryPoints: [join(root, "extension.js")],
  bundle: true,
  platform: "node",
  format: "cjs",
  target: "node20",
  external: ["vscode"],
  minify: true,
  legalComments: "eof",
  outfile: join(dist, "extension.js"),
  logLevel: "warning",
});
copyFileSync(join(root, "node_modules", "@viz-js", "viz", "dist", "viz.js"), join(dist, "viz.js"));
