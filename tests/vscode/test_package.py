"""The committed build script packs the extension into a .vsix with @vscode/vsce."""
from __future__ import annotations

import json
import shutil
import subprocess
import zipfile

from vscode_paths import EXTENSION, npm_tool


def test_package_builds_a_vsix_with_everything_the_extension_loads(tmp_path):
    npm_tool("vsce")
    out = tmp_path / "xabsl.vsix"
    result = subprocess.run([shutil.which("node") or "node", "scripts/package.mjs", "--out", str(out)],
                            cwd=EXTENSION, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "WARNING" not in result.stdout + result.stderr
    with zipfile.ZipFile(out) as vsix:
        names = set(vsix.namelist())
        manifest = json.loads(vsix.read("extension/package.json"))
        grammar = json.loads(vsix.read("extension/syntaxes/xabsl.tmLanguage.json"))
        vsix.extractall(tmp_path / "unpacked")
    for name in ("extension/dist/extension.js", "extension/dist/viz.js", "extension/language-configuration.json",
                 "extension/media/graph-view.html", "extension/media/graph-view.js", "extension/media/graph-view.css",
                 "extension.vsixmanifest"):
        assert name in names, name
    assert not any(n.startswith(("extension/node_modules/", "extension/test/", "extension/scripts/")) for n in names)
    assert manifest["main"] == "./dist/extension.js"
    [language] = manifest["contributes"]["languages"]
    assert language["extensions"] == [".xabsl", ".yabsl"]
    assert manifest["contributes"]["grammars"][0]["scopeName"] == grammar["scopeName"] == "source.xabsl"
    assert "xabsl.showOptionGraph" in {c["command"] for c in manifest["contributes"]["commands"]}
    assert manifest["contributes"]["configuration"]["properties"]["xabsl.server.command"]["default"] == ["xabsl", "lsp"]
    # the bundle needs nothing at run time but VS Code's `vscode` module and Node's own modules
    script = ("const { builtinModules } = require('module');"
              "const code = require('fs').readFileSync(process.argv[1], 'utf8');"
              "const needed = [...code.matchAll(/require\\(\"([^\"]+)\"\\)/g)].map(m => m[1]);"
              "const foreign = needed.filter(n => n !== 'vscode' && !builtinModules.includes(n.replace(/^node:/, '')));"
              "if (!needed.includes('vscode') || foreign.length) { console.error(needed); process.exit(1); }")
    bundle = tmp_path / "unpacked" / "extension" / "dist" / "extension.js"
    checked = subprocess.run([shutil.which("node") or "node", "-e", script, str(bundle)],
                             capture_output=True, text=True, timeout=60)
    assert checked.returncode == 0, checked.stderr


def test_extension_type_checks_against_the_vscode_api():
    """extension.js and the webview script, checked by TypeScript against @types/vscode of the
    lowest VS Code the manifest allows and the language client's own declarations."""
    result = subprocess.run([str(npm_tool("tsc")), "-p", "jsconfig.json"], cwd=EXTENSION,
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
