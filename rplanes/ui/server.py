"""The `rplanes ui` HTTP server: one static page and a JSON API, on 127.0.0.1 only.

The standard library's ThreadingHTTPServer is enough for one user's page on
their own machine and adds no dependency; each request runs in its own thread,
each solve in a job thread (`rplanes.ui.jobs`). This module is the plumbing:
it checks the Host, reads the body, hands the request to the routes
(`rplanes.ui.routes`, which lists the endpoints) and sends the answer; the
state is `rplanes.ui.app`, the bodies are read by `rplanes.ui.forms`.

POST bodies must be JSON (`Content-Type: application/json`), so that another
site's page cannot post a plain form here; a request whose Host is not this
machine's loopback name is refused, against DNS rebinding.
"""

from __future__ import annotations

import sys
import traceback
from collections.abc import Iterable
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

from rplanes.inputs import InputError, load_json
from rplanes.ui.app import App
from rplanes.ui.http_error import HttpError
from rplanes.ui.routes import Answer, json_answer, route

HOST = "127.0.0.1"
MAX_BODY = 2 * 1024 * 1024  # bytes of one request body (a model file is a few KiB)
REQUEST_SECONDS = 30  # the longest pause while a client sends one request


class Handler(BaseHTTPRequestHandler):
    """Answer one request from the page; never lets an exception reach the server."""

    server: UiServer
    server_version = "rplanes-ui"
    protocol_version = "HTTP/1.1"
    # Seconds a client may pause while sending: a body shorter than its Content-Length
    # would otherwise hold its thread for ever.
    timeout = REQUEST_SECONDS

    def log_message(self, format: str, *args: Any) -> None:
        if self.server.verbose:
            super().log_message(format, *args)

    def do_GET(self) -> None:
        self._answer("GET")

    def do_HEAD(self) -> None:
        self._answer("HEAD")

    def do_POST(self) -> None:
        self._answer("POST")

    def do_PUT(self) -> None:
        self._answer("PUT")

    def do_DELETE(self) -> None:
        self._answer("DELETE")

    def do_PATCH(self) -> None:
        self._answer("PATCH")

    def do_OPTIONS(self) -> None:
        self._answer("OPTIONS")

    def _answer(self, method: str) -> None:
        try:
            self._check_host()
            # HEAD is GET without the body (`_send` leaves it out)
            path = self.path.split("?", 1)[0]
            self._send(route(self.server.app, "GET" if method == "HEAD" else method, path, self))
        except HttpError as error:
            answer = json_answer({"error": error.message, **error.extra}, error.status)
            self._send(Answer(answer.status, answer.body, answer.kind, error.headers))
        except (BrokenPipeError, ConnectionResetError):  # the page went away
            self.close_connection = True
        except Exception as error:  # a bug: answer 500 with what it was, keep serving
            print(f"rplanes ui: error on {method} {self.path}:", file=sys.stderr)
            traceback.print_exc(file=sys.stderr)
            message = f"internal error: {type(error).__name__}: {error}"
            try:
                self._send(json_answer({"error": message}, HTTPStatus.INTERNAL_SERVER_ERROR))
            except OSError:
                self.close_connection = True

    def _check_host(self) -> None:
        host = self.headers.get("Host")
        if host is None:
            return
        name = host.rsplit(":", 1)[0] if not host.endswith("]") else host
        # Host names are case-insensitive (RFC 9110 section 4.2.3): LOCALHOST is localhost.
        if name.lower() not in ("127.0.0.1", "localhost", "[::1]"):
            raise HttpError(
                HTTPStatus.FORBIDDEN, f"this server answers only on localhost, not {host}"
            )

    def body(self) -> Any:
        """Return the request's JSON body, or raise a 4xx saying what is wrong with it."""
        kind = self.headers.get("Content-Type", "").split(";")[0].strip().lower()
        length_text = self.headers.get("Content-Length")
        if length_text is None:
            raise HttpError(HTTPStatus.LENGTH_REQUIRED, "send a Content-Length")
        try:
            length = int(length_text)
        except ValueError:
            raise HttpError(HTTPStatus.BAD_REQUEST, "bad Content-Length") from None
        if length < 0:
            self.close_connection = True
            raise HttpError(
                HTTPStatus.BAD_REQUEST,
                f"bad Content-Length {length}: a body's length is 0 or more bytes",
            )
        if length > MAX_BODY:
            self.close_connection = True
            raise HttpError(
                HTTPStatus.REQUEST_ENTITY_TOO_LARGE,
                f"a request body holds at most {MAX_BODY} bytes",
            )
        try:
            raw = self.rfile.read(length)
        except TimeoutError:
            self.close_connection = True
            raise HttpError(
                HTTPStatus.REQUEST_TIMEOUT, f"the body did not come within {REQUEST_SECONDS} s"
            ) from None
        if len(raw) < length:
            self.close_connection = True
            raise HttpError(
                HTTPStatus.BAD_REQUEST,
                f"the body ended after {len(raw)} of its {length} bytes (Content-Length)",
            )
        if kind != "application/json":
            raise HttpError(
                HTTPStatus.UNSUPPORTED_MEDIA_TYPE, "send JSON, with Content-Type: application/json"
            )
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError:
            raise HttpError(HTTPStatus.BAD_REQUEST, "the body is not UTF-8") from None
        try:
            return load_json(text, "the body", "request body", expect=object)
        except InputError as error:
            raise HttpError(HTTPStatus.BAD_REQUEST, error.problem.message) from None

    def _send(self, answer: Answer) -> None:
        self.send_response(answer.status)
        self.send_header("Content-Type", answer.kind)
        self.send_header("Content-Length", str(len(answer.body)))
        self.send_header("X-Content-Type-Options", "nosniff")
        for key, value in answer.headers.items():
            self.send_header(key, value)
        if self.close_connection:
            self.send_header("Connection", "close")
        self.end_headers()
        if self.command != "HEAD":
            self.wfile.write(answer.body)


class UiServer(ThreadingHTTPServer):
    """The HTTP server with the app's state; one thread per request."""

    daemon_threads = True

    def __init__(self, app: App, port: int = 0, verbose: bool = False) -> None:
        """Listen on 127.0.0.1:`port` (0: any free port)."""
        self.app = app
        self.verbose = verbose
        super().__init__((HOST, port), Handler)

    @property
    def url(self) -> str:
        """Return the page's address."""
        return f"http://{HOST}:{self.server_address[1]}/"

    def handle_error(self, request: Any, client_address: Any) -> None:
        """Print a request's unexpected error (the handler answers 500 already) and go on."""
        if self.verbose:
            super().handle_error(request, client_address)


def make_server(
    paths: Iterable[str | Path] = (), port: int = 0, bundled: bool = True, verbose: bool = False
) -> UiServer:
    """Return a server (not yet serving) for the bundled models and the model files `paths`."""
    return UiServer(App(paths, bundled), port, verbose)


def serve(paths: Iterable[str | Path] = (), port: int = 8765, verbose: bool = False) -> None:
    """Serve the page until interrupted (Ctrl-C); every running solve is stopped on the way out."""
    server = make_server(paths, port, verbose=verbose)
    print(f"rplanes ui: serving {server.url} (Ctrl-C to stop)", file=sys.stderr, flush=True)
    try:
        server.serve_forever()
    finally:
        for job in list(server.app.jobs.values()):
            job.stop.set()
        server.server_close()
