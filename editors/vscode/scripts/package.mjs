// Builds the extension package: `npm ci` (the committed lockfile) has installed the dependencies;
// this packs extension.js, the grammar, the language configuration, the webview and the
// production dependencies into build/xabsl-<version>.vsix with @vscode/vsce.
// Usage: node scripts/package.mjs [--out FILE]
import { execFileSync } from "node:child_process";
import { mkdirSync, readFileSync } from "node:fs";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";

const root = resolve(dirname(fileURLToPath(import.meta.url)), "..");
const { version } = JSON.parse(readFileSync(join(root, "package.json"), "utf8"));
const outIndex = process.argv.indexOf("--out");
const out = outIndex > 0 ? resolve(process.argv[outIndex + 1]) : join(root, "build", `xabsl-${version}.vsix`);
mkdirSync(dirname(out), { recursive: true });
const vsce = join(root, "node_modules", "@vscode", "vsce", "vsce");
// The extension is not published from here: no repository link, and the licence is the project's.
execFileSync(process.execPath, [vsce, "package", "--out", out, "--allow-missing-repository", "--skip-license"],
  { cwd: root, stdio: "inherit" });
console.log(out);
