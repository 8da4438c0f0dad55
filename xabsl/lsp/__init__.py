"""The XABSL language server (`xabsl lsp`): diagnostics, completion, navigation, rename, symbols,
semantic tokens, folding, quick fixes and formatting over stdio, from the analysis service
(`xabsl.compiler.workspace.Workspace`) that the CLI and the IDE use."""
