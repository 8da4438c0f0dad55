"""The XABSL language server (pygls): LSP requests answered from the analysis service.

Every answer comes from the snapshot `Workspace.analyze()` gives for the document's compilation
(projects.py) and the queries of `xabsl.lang` over it, the same ones the IDE uses; this module
only converts positions and values to the protocol. Diagnostics are published for every file of a compilation after each
change (debounced while typing). How malformed requests and failing handlers are answered is
protocol.py's business.
"""
from __future__ import annotations

import asyncio
import json
import logging
import re
from pathlib import Path

from lsprotocol import types as T
from pygls import uris
from pygls.exceptions import JsonRpcException, JsonRpcInternalError
from pygls.lsp.server import LanguageServer

from .. import __version__
from ..compiler import model as M
from ..format import LayoutMismatch, format_source
from .actions import quick_fixes
from .diagnostics import to_lsp
from .graph import option_graph
from .outline import document_symbols, folding_ranges, workspace_symbols
from ..lang.completion import CompletionKind
from ..lang.queries import Queries
from ..lang.rename import RenameRefused, name_range, plan_rename
from .positions import LspPositions
from .projects import Project, Projects
from .protocol import OPTION_GRAPH, OptionGraphParams, Protocol, guarded
from .signatures import signature_help
from .tokens import LEGEND, semantic_tokens

logger = logging.getLogger(__name__)

DEBOUNCE_S = 0.05           # quiet time after a change before diagnostics are recomputed
_WORD_BEFORE = re.compile(r"[@A-Za-z0-9_.]*$")
_COMPLETION_KINDS = {
    CompletionKind.OPTION: T.CompletionItemKind.Function, CompletionKind.BEHAVIOR: T.CompletionItemKind.Method,
    CompletionKind.STATE: T.CompletionItemKind.EnumMember, CompletionKind.SYMBOL: T.CompletionItemKind.Variable,
    CompletionKind.CONSTANT: T.CompletionItemKind.Constant, CompletionKind.ELEMENT: T.CompletionItemKind.EnumMember,
    CompletionKind.PARAMETER: T.CompletionItemKind.Variable, CompletionKind.BUILTIN: T.CompletionItemKind.Keyword,
    CompletionKind.KEYWORD: T.CompletionItemKind.Keyword,
}
_SNIPPET_FIELD = re.compile(r"\$\{([^}:]*)\}")


class XabslLanguageServer(LanguageServer):
    """The server state: the compilations of the open documents."""

    def __init__(self, agents_file: Path | None = None):
        super().__init__("xabsl", __version__, protocol_cls=Protocol,
                         text_document_sync_kind=T.TextDocumentSyncKind.Incremental)
        self.projects = Projects(agents_file)
        self.uris: dict[Path, str] = {}        # the URI the client uses for each open document
        self._pending: asyncio.TimerHandle | None = None
        self.shut_down = False

    def report_server_error(self, error, source):
        if isinstance(error, json.JSONDecodeError):
            # A body that is not JSON has no id to answer; JSON-RPC answers it with id null.
            self.protocol._send_response(None, None, T.ResponseError(
                code=T.ErrorCodes.ParseError, message=f"the message is not JSON: {error}"))
            return
        super().report_server_error(error, source)

    # -- documents and positions -------------------------------------------------------------

    @property
    def encoding(self) -> str:
        return self.workspace.position_encoding or T.PositionEncodingKind.Utf16

    def uri_of(self, path: Path) -> str:
        return self.uris.get(path) or uris.from_fs_path(str(path))

    def location(self, decl_or_span, analysis: Queries) -> T.Location:
        span = getattr(decl_or_span, "name_span", decl_or_span)
        return T.Location(self.uri_of(span.file), self.positions(span.file, analysis).span_range(span))

    def positions(self, path: Path, analysis: Queries | None = None) -> LspPositions:
        return self.projects.positions(path, self.encoding, analysis)

    def document(self, uri: str) -> tuple[Path, Project, Queries]:
        """The file, compilation and current analysis a request's document belongs to."""
        fs_path = uris.to_fs_path(uri)
        if not fs_path:
            raise JsonRpcException(code=T.ErrorCodes.InvalidParams, message=f"not a file URI: {uri}")
        path = Path(fs_path).resolve()
        project = self.projects.project_of(path)
        return path, project, project.analysis()

    def at(self, uri: str, position: T.Position) -> tuple[Path, Queries, int]:
        path, _, analysis = self.document(uri)
        return path, analysis, self.positions(path, analysis).offset(position)

    # -- diagnostics ---------------------------------------------------------------------------

    def schedule_diagnostics(self, delay: float = DEBOUNCE_S) -> None:
        if self._pending is not None:
            self._pending.cancel()
        self._pending = asyncio.get_running_loop().call_later(delay, self.publish_diagnostics)

    def publish_diagnostics(self) -> None:
        self._pending = None
        for project in list(self.projects.projects.values()):
            try:
                self._publish(project)
            except Exception:   # a bug in the analysis must not end the session
                logger.exception("analysis of %s failed", project.root)
                self.window_show_message(T.ShowMessageParams(
                    T.MessageType.Error, f"xabsl: the analysis of {project.root.name} failed (please report)"))

    def _publish(self, project: Project) -> None:
        analysis = project.analysis()
        by_file: dict[Path, list] = {}
        for diag in analysis.diagnostics:
            path = diag.path
            if path is not None:
                by_file.setdefault(Path(path), []).append(diag)
        def positions_of(path: Path) -> LspPositions:
            return self.positions(path, analysis)

        open_here = {p for p in self.projects.buffers if p in analysis.sources}
        sent = {}
        for path in set(project.published) | set(by_file) | open_here:
            lsp = [to_lsp(d, positions_of, self.uri_of) for d in by_file.get(path, [])]
            document = self.workspace.text_documents.get(self.uris.get(path, ""))
            version = document.version if document else None
            if project.published.get(path) != (version, lsp):   # unchanged files are not sent again
                self.text_document_publish_diagnostics(T.PublishDiagnosticsParams(
                    uri=self.uri_of(path), diagnostics=lsp, version=version))
            if lsp or document:
                sent[path] = (version, lsp)
        project.published = sent


def _snippet(text: str) -> str:
    """`${name}` fields of the completion module as numbered LSP snippet placeholders."""
    counter = iter(range(1, 1000))
    return _SNIPPET_FIELD.sub(lambda m: f"${{{next(counter)}:{m.group(1)}}}", text)


def create_server(agents_file: Path | None = None) -> XabslLanguageServer:
    """A language server for the behaviors of the client's workspace (or of `agents_file`)."""
    server = XabslLanguageServer(agents_file)

    @server.feature(T.INITIALIZE)
    def initialize(params: T.InitializeParams):
        options = params.initialization_options or {}
        agents = options.get("agentsFile") if isinstance(options, dict) else None
        folders = [uris.to_fs_path(f.uri) for f in params.workspace_folders or []]
        if params.root_uri:
            folders.append(uris.to_fs_path(params.root_uri))
        server.projects = Projects(Path(agents) if agents else server.projects.agents_file,
                                   [Path(f) for f in folders if f])

    @server.feature(T.SHUTDOWN)
    def shutdown(params):
        server.shut_down = True

    # -- document sync -------------------------------------------------------------------------

    def _buffer_from_client(uri: str) -> None:
        fs_path = uris.to_fs_path(uri)
        if fs_path:
            path = Path(fs_path).resolve()
            server.uris[path] = uri
            server.projects.set_buffer(path, server.workspace.get_text_document(uri).source)
            server.projects.project_of(path)

    @server.feature(T.TEXT_DOCUMENT_DID_OPEN)
    def did_open(params: T.DidOpenTextDocumentParams):
        _buffer_from_client(params.text_document.uri)
        server.schedule_diagnostics(0)

    @server.feature(T.TEXT_DOCUMENT_DID_CHANGE)
    def did_change(params: T.DidChangeTextDocumentParams):
        _buffer_from_client(params.text_document.uri)
        server.schedule_diagnostics()

    @server.feature(T.TEXT_DOCUMENT_DID_CLOSE)
    def did_close(params: T.DidCloseTextDocumentParams):
        fs_path = uris.to_fs_path(params.text_document.uri)
        if fs_path:
            server.projects.drop_buffer(Path(fs_path).resolve())
            server.schedule_diagnostics(0)

    @server.feature(T.WORKSPACE_DID_CHANGE_WATCHED_FILES)
    def did_change_watched_files(params: T.DidChangeWatchedFilesParams):
        for change in params.changes:
            fs_path = uris.to_fs_path(change.uri)
            if fs_path:
                server.projects.changed_on_disk(Path(fs_path))
        server.schedule_diagnostics(0)

    # -- requests at a position ------------------------------------------------------------------

    @server.feature(T.TEXT_DOCUMENT_COMPLETION, T.CompletionOptions(trigger_characters=["@", ".", "(", ","]))
    @guarded
    def completion(params: T.CompletionParams):
        path, analysis, offset = server.at(params.text_document.uri, params.position)
        text = server.projects.text(path, analysis)
        line_start = text.rfind("\n", 0, offset) + 1   # the word being completed, on this line
        prefix_start = offset - len(_WORD_BEFORE.search(text, line_start, offset).group())
        replace = server.positions(path, analysis).range(prefix_start, offset)
        items = []
        for c in analysis.completions_at(path, offset):
            snippet = "${" in c.insert_text
            items.append(T.CompletionItem(
                label=c.label, kind=_COMPLETION_KINDS[c.kind], detail=c.detail,
                text_edit=T.TextEdit(replace, _snippet(c.insert_text) if snippet else c.insert_text),
                insert_text_format=T.InsertTextFormat.Snippet if snippet else T.InsertTextFormat.PlainText))
        return T.CompletionList(is_incomplete=False, items=items)

    @server.feature(T.TEXT_DOCUMENT_HOVER)
    @guarded
    def hover(params: T.HoverParams):
        path, analysis, offset = server.at(params.text_document.uri, params.position)
        target = analysis.target_at(path, offset)
        text = analysis.hover_at(path, offset)
        if text is None:
            return None
        head, _, doc = text.partition("\n\n")
        value = f"```xabsl\n{head}\n```" + (f"\n\n{doc}" if doc else "")
        span = analysis.name_span_at(path, offset) or target.name_span
        return T.Hover(T.MarkupContent(T.MarkupKind.Markdown, value),
                       range=server.positions(path, analysis).span_range(span))

    @server.feature(T.TEXT_DOCUMENT_SIGNATURE_HELP, T.SignatureHelpOptions(trigger_characters=["(", ","]))
    @guarded
    def signature(params: T.SignatureHelpParams):
        path, analysis, offset = server.at(params.text_document.uri, params.position)
        return signature_help(analysis, server.projects.text(path, analysis), offset)

    @server.feature(T.TEXT_DOCUMENT_DEFINITION)
    @guarded
    def definition(params: T.DefinitionParams):
        path, analysis, offset = server.at(params.text_document.uri, params.position)
        span = analysis.definition_at(path, offset)
        return server.location(span, analysis) if span is not None else None

    @server.feature(T.TEXT_DOCUMENT_REFERENCES)
    @guarded
    def references(params: T.ReferenceParams):
        path, analysis, offset = server.at(params.text_document.uri, params.position)
        spans = analysis.references_at(path, offset)
        if spans and not params.context.include_declaration:
            spans = spans[1:]
        unique = {(s.file, s.start): s for s in spans}
        return [server.location(s, analysis) for s in unique.values()]

    @server.feature(T.TEXT_DOCUMENT_DOCUMENT_HIGHLIGHT)
    @guarded
    def highlight(params: T.DocumentHighlightParams):
        """The places in this file that name what the cursor is on; the declaration as a write."""
        path, analysis, offset = server.at(params.text_document.uri, params.position)
        target = analysis.target_at(path, offset)
        positions = server.positions(path, analysis)
        unique = {s.start: s for s in analysis.references_at(path, offset) if s.file == path}
        return [T.DocumentHighlight(positions.span_range(s), T.DocumentHighlightKind.Write
                                    if s == target.name_span else T.DocumentHighlightKind.Read)
                for s in unique.values()]

    @server.feature(T.TEXT_DOCUMENT_PREPARE_RENAME)
    @guarded
    def prepare_rename(params: T.PrepareRenameParams):
        path, analysis, offset = server.at(params.text_document.uri, params.position)
        target = analysis.target_at(path, offset)
        if target is None:
            raise RenameRefused("nothing that can be renamed is named here")
        span = analysis.name_span_at(path, offset)
        if span is None:
            return None
        start, end = name_range(server.projects.text(path, analysis), span.start, span.end, target.name)
        return T.PrepareRenamePlaceholder(server.positions(path, analysis).range(start, end), target.name)

    @server.feature(T.TEXT_DOCUMENT_RENAME, T.RenameOptions(prepare_provider=True))
    @guarded
    def rename(params: T.RenameParams):
        path, analysis, offset = server.at(params.text_document.uri, params.position)
        plan = plan_rename(analysis, path, offset, params.new_name, lambda p: server.projects.text(p, analysis))
        capabilities = _workspace_edit_capabilities(server)
        can_rename_files = bool(capabilities and capabilities.document_changes and capabilities.resource_operations
                                and T.ResourceOperationKind.Rename in capabilities.resource_operations)
        if plan.file_rename is not None and not can_rename_files:
            raise RenameRefused("renaming an option or namespace renames its file, which this editor cannot do")
        by_file: dict[Path, list[T.TextEdit]] = {}
        for edit in plan.edits:
            positions = server.positions(edit.path, analysis)
            by_file.setdefault(edit.path, []).append(T.TextEdit(positions.range(edit.start, edit.end), edit.new_text))
        if not (capabilities and capabilities.document_changes):   # the plain form every client takes
            return T.WorkspaceEdit(changes={server.uri_of(file): edits for file, edits in by_file.items()})
        changes: list = []
        for file, edits in by_file.items():
            document = server.workspace.text_documents.get(server.uris.get(file, ""))
            changes.append(T.TextDocumentEdit(
                T.OptionalVersionedTextDocumentIdentifier(server.uri_of(file), document.version if document else None),
                edits))
        if plan.file_rename is not None:
            old, new = plan.file_rename
            changes.append(T.RenameFile(old_uri=server.uri_of(old), new_uri=uris.from_fs_path(str(new)),
                                        options=T.RenameFileOptions(overwrite=False, ignore_if_exists=False)))
        return T.WorkspaceEdit(document_changes=changes)

    @server.feature(T.TEXT_DOCUMENT_CODE_ACTION,
                    T.CodeActionOptions(code_action_kinds=[T.CodeActionKind.QuickFix]))
    @guarded
    def code_action(params: T.CodeActionParams):
        path, _, analysis = server.document(params.text_document.uri)
        positions = server.positions(path, analysis)
        start, end = positions.offset(params.range.start), positions.offset(params.range.end)
        actions = []
        for fix in quick_fixes(analysis, path, start, end, positions.text):
            edit = T.TextEdit(positions.range(fix.start, fix.end), fix.new_text)
            actions.append(T.CodeAction(
                title=fix.title, kind=T.CodeActionKind.QuickFix, is_preferred=fix.preferred or None,
                diagnostics=[to_lsp(fix.diagnostic, lambda p: server.positions(p, analysis), server.uri_of)],
                edit=T.WorkspaceEdit(changes={server.uri_of(path): [edit]})))
        return actions

    # -- whole-document requests -------------------------------------------------------------------

    @server.feature(T.TEXT_DOCUMENT_DOCUMENT_SYMBOL)
    @guarded
    def document_symbol(params: T.DocumentSymbolParams):
        path, _, analysis = server.document(params.text_document.uri)
        return document_symbols(analysis, path, server.positions(path, analysis))

    @server.feature(T.WORKSPACE_SYMBOL)
    @guarded
    def workspace_symbol(params: T.WorkspaceSymbolParams):
        found = []
        for project in list(server.projects.projects.values()):
            analysis = project.analysis()
            found += workspace_symbols(analysis, params.query, lambda decl: server.location(decl, analysis))
        return found

    @server.feature(T.TEXT_DOCUMENT_SEMANTIC_TOKENS_FULL, LEGEND)
    @guarded
    def tokens(params: T.SemanticTokensParams):
        path, _, analysis = server.document(params.text_document.uri)
        return T.SemanticTokens(data=semantic_tokens(analysis, path, server.positions(path, analysis)))

    @server.feature(T.TEXT_DOCUMENT_FOLDING_RANGE)
    @guarded
    def folding(params: T.FoldingRangeParams):
        path, _, analysis = server.document(params.text_document.uri)
        return folding_ranges(analysis, path)

    @server.feature(T.TEXT_DOCUMENT_FORMATTING)
    @guarded
    def formatting(params: T.DocumentFormattingParams):
        """The canonical layout of `xabsl fmt`, as one edit of the whole document."""
        path, _, analysis = server.document(params.text_document.uri)
        positions = server.positions(path, analysis)
        try:
            result = format_source(positions.text, path)
        except LayoutMismatch:
            raise JsonRpcInternalError(message="xabsl: the formatter lost track of this file; "
                                               "nothing was changed (please report)") from None
        if result.text is None:
            first = result.diagnostics[0]
            where = f"{path.name}:{first.span.line}:{first.span.col}: " if first.span else ""
            raise JsonRpcException(code=T.LSPErrorCodes.RequestFailed,
                                   message=f"not formatted, the file does not parse: {where}{first.message}")
        if not result.changed:
            return []
        return [T.TextEdit(positions.range(0, len(positions.text)), result.text)]

    @server.feature(OPTION_GRAPH)
    @guarded
    def graph(params: OptionGraphParams):
        """The option graph of the option at a position (the VS Code extension's webview)."""
        path, _, analysis = server.document(params.uri)
        offset = server.positions(path, analysis).offset(params.position)
        target = analysis.target_at(path, offset)
        name = target.name if isinstance(target, M.Option) else analysis.option_at(path)
        return option_graph(analysis, name, path, offset,
                            lambda span: server.positions(span.file, analysis).span_range(span), server.uri_of,
                            expand_common=params.expand_common)

    return server


def _workspace_edit_capabilities(server: XabslLanguageServer) -> T.WorkspaceEditClientCapabilities | None:
    workspace = server.client_capabilities.workspace
    return workspace.workspace_edit if workspace else None
