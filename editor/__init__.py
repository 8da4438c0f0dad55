"""The xabsl behavior IDE (server in editor/server, browser front end in editor/static)."""
