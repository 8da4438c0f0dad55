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
    with zipfile.ZipFile(out) as vsix:
        names = set(vsix.namelist())
        manifest = json.loads(vsix.read("extension/package.json"))
        grammar = json.loads(vsix.read("extension/syntaxes/xabsl.tmLanguage.json"))
    for name in ("extension/extension.js", "extension/language-configuration.json",
                 "extension/media/graph-view.html", "extension/media/graph-view.js", "extension/media/graph-view.css",
                 "extension/node_modules/@viz-js/viz/dist/viz.js",
                 "extension.vsixmanifest"):
        assert name in names, name
    assert not any(n.startswith(("extension/test/", "extension/scripts/")) for n in names)
    assert not any("vscode-tmgrammar-test" in n or "@vscode/vsce" in n for n in names)   # dev tools stay out
    [language] = manifest["contributes"]["languages"]
    assert language["extensions"] == [".xabsl", ".yabsl"]
    assert manifest["contributes"]["grammars"][0]["scopeName"] == grammar["scopeName"] == "source.xabsl"
    assert "xabsl.showOptionGraph" in {c["command"] for c in manifest["contributes"]["commands"]}
    assert manifest["contributes"]["configuration"]["properties"]["xabsl.server.command"]["default"] == ["xabsl", "lsp"]
    # the language client, and what it requires, resolve inside the unpacked package
    unpacked = tmp_path / "unpacked"
    with zipfile.ZipFile(out) as vsix:
        vsix.extractall(unpacked)
    script = ("const paths = [process.argv[1]];"
              "for (const m of ['vscode-languageclient/node', 'vscode-languageserver-protocol', 'vscode-jsonrpc',"
              " 'minimatch', 'semver']) require.resolve(m, { paths });")
    resolved = subprocess.run([shutil.which("node") or "node", "-e", script, str(unpacked / "extension")],
                              capture_output=True, text=True, timeout=60)
    assert resolved.returncode == 0, resolved.stderr


def test_extension_type_checks_against_the_vscode_api():
    """extension.js and the webview script, checked by TypeScript against @types/vscode of the
    lowest VS Code the manifest allows and the language client's own declarations."""
    result = subprocess.run([str(npm_tool("tsc")), "-p", "jsconfig.json"], cwd=EXTENSION,
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
