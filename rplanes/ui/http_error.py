"""The one exception of the web server: a request it refuses, with its status and message."""

from __future__ import annotations

from http import HTTPStatus
from typing import Any


class HttpError(Exception):
    """A request the server refuses: its status and the message the page shows.

    `extra` holds more keys of the JSON answer (e.g. a model's `problems`);
    `headers` more headers of the answer (e.g. `Allow` on a 405).
    """

    def __init__(
        self, status: HTTPStatus, message: str, headers: dict[str, str] | None = None, **extra: Any
    ) -> None:
        super().__init__(message)
        self.status = status
        self.message = message
        self.headers = headers or {}
        self.extra = extra
