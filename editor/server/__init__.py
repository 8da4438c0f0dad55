"""The xabsl IDE server: file API, websocket editor protocol and the `xabsl edit` command."""
