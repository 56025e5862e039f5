"""`rplanes ui`: the seed RPLANES's mouse-and-menus (its Figure 8) as a local web page.

A small HTTP server on 127.0.0.1 (the standard library's ThreadingHTTPServer)
serves one static page and a JSON API over the same Python API the command line
uses: the models and the menus they fill, uploads read by the loader, and plan
jobs that solve in a thread, report progress and can be stopped keeping the best
plan so far. `server` is the HTTP plumbing, `routes` the endpoints, `app` the
state (models and jobs), `forms` the request bodies, `jobs` the solves.
"""

from __future__ import annotations

from rplanes.ui.server import UiServer, make_server, serve

__all__ = ["UiServer", "make_server", "serve"]
