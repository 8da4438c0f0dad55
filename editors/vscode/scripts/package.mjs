// Builds the extension package: `npm ci` (the committed lockfile) has installed the tools; this
// builds dist/ (scripts/build.mjs) and packs it with the grammar, the language configuration and
// the webview into build/xabsl-<version>.vsix with @vscode/vsce. Everything the extension runs is
// in dist/, so no node_modules go into the package.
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
execFileSync(process.execPath, [join(root, "scripts", "build.mjs")], { cwd: root, stdio: "inherit" });
const vsce = join(root, "node_modules", "@vscode", "vsce", "vsce");
// The extension is not published from here: no repository link, and the licence is the project's.
execFileSync(process.execPath, [vsce, "package", "--no-dependencies", "--out", out,
  "--allow-missing-repository", "--skip-license"], { cwd: root, stdio: "inherit" });
console.log(out);
