"""The one exception of imitate_client: every refusal, error and failure to reach the server."""

from __future__ import annotations

import json
from typing import Any


class ImitateError(Exception):
    """The server refused a request or failed, or could not be reached.

    ``status`` is the HTTP status (None when no answer came: a refused connection, a timeout);
    ``code`` the server's stable error code (`not_found`, `unauthorized`, `invalid`, …, see the
    API's `Error`), or the client's own for what has no answer: `connection`, `timeout`,
    `unexpected_answer`; ``message`` the server's explanation.
    """

    def __init__(self, code: str, message: str, status: int | None = None, *, method: str = "", path: str = ""):
        self.code = code
        self.message = message
        self.status = status
        self.method = method
        self.path = path
        # The job as it ended, for `job_failed` (Imitate.wait).
        self.job: Any = None
        where = f"{method} {path}: " if method else ""
        shown = f"{status} {code}" if status is not None else code
        super().__init__(f"{where}{shown}: {message}")

    @classmethod
    def from_answer(cls, status: int, content: bytes, *, method: str, path: str) -> ImitateError:
        """The error of an answer with the API's `{"error": {"code", "message"}}` body, or of one
        without it (a proxy's page, an empty 5xx), which keeps its status and its text."""
        try:
            error = json.loads(content)["error"]
            code, message = str(error["code"]), str(error["message"])
        except (ValueError, KeyError, TypeError):
            text = content.decode("utf-8", errors="replace").strip()
            code, message = "unexpected_answer", text[:500] or "(no body)"
        return cls(code, message, status, method=method, path=path)
