"""The protocol's edges: requests pygls cannot read, handlers that fail, and the extension request.

pygls only logs a request whose parameters do not have the protocol's shape, and the client would
wait for an answer for ever; here it gets an invalid-params error that says what is wrong. A
handler that fails unexpectedly answers with an internal error without a traceback, and a refused
rename with the reason. Either way the server keeps running.
"""
from __future__ import annotations

import functools
import json
import logging

import attrs
import cattrs
from lsprotocol import types as T
from pygls.exceptions import JsonRpcException, JsonRpcInternalError
from pygls.protocol import LanguageServerProtocol

from ..lang.rename import RenameRefused

logger = logging.getLogger(__name__)

OPTION_GRAPH = "xabsl/optionGraph"


@attrs.define
class OptionGraphParams:
    """`xabsl/optionGraph`: the document, the position whose option is shown, and whether the
    common decision is drawn from every state instead of once."""
    uri: str
    position: T.Position = attrs.field(factory=lambda: T.Position(0, 0))
    expand_common: bool = attrs.field(default=False, alias="expandCommon")


@attrs.define
class OptionGraphRequest:
    id: int | str
    params: OptionGraphParams
    method: str = OPTION_GRAPH
    jsonrpc: str = "2.0"


class _Unreadable:
    """A request whose parameters do not have the protocol's shape (answered with an error)."""

    def __init__(self, msg_id, method: str, reason: str):
        self.id, self.method, self.reason = msg_id, method, reason


class Protocol(LanguageServerProtocol):
    """pygls' protocol, plus an error response for requests it cannot structure (pygls only logs
    those, and the client would wait for an answer for ever)."""

    def get_message_type(self, method: str):
        return OptionGraphRequest if method == OPTION_GRAPH else super().get_message_type(method)

    def structure_message(self, data):
        try:
            return super().structure_message(data)
        except JsonRpcException as exc:
            if isinstance(data, dict) and "jsonrpc" in data and "id" in data and "method" in data:
                cause = exc.__cause__
                if isinstance(cause, cattrs.ClassValidationError):
                    reason = "; ".join(cattrs.transform_error(cause, path="message")[:3])
                else:
                    reason = str(cause or exc)
                return _Unreadable(data["id"], str(data["method"]), reason)
            raise

    def handle_message(self, message):
        if isinstance(message, _Unreadable):
            self._send_response(message.id, None, T.ResponseError(
                code=T.ErrorCodes.InvalidParams,
                message=f"invalid parameters for {message.method}: {message.reason}"))
            return
        super().handle_message(message)


def guarded(handler):
    """Turn an unexpected exception into an internal-error response without a traceback."""
    @functools.wraps(handler)
    def run(params):
        try:
            return handler(params)
        except RenameRefused as exc:
            raise JsonRpcException(code=T.LSPErrorCodes.RequestFailed, message=str(exc)) from None
        except JsonRpcException:
            raise
        except Exception as exc:
            logger.exception("%s failed", handler.__name__)
            raise JsonRpcInternalError(message=f"xabsl: internal error in {handler.__name__}: "
                                               f"{type(exc).__name__}: {exc} (please report)") from None
    return run


class AnsweredErrors(logging.Filter):
    """Drops pygls' log records (with their tracebacks) for the errors answered above: a request
    that cannot be read, a body that is not JSON, a refusal. Internal errors stay in the log, once,
    from `guarded`."""

    def filter(self, record: logging.LogRecord) -> bool:
        if not record.name.startswith("pygls"):
            return True
        if isinstance(record.msg, str) and record.msg.startswith("Unable to deserialize message"):
            return False
        error = record.exc_info[1] if record.exc_info else None
        return not isinstance(error, (JsonRpcException, json.JSONDecodeError))

