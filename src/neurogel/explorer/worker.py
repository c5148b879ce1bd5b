"""The phase diagrams of a page, filled row by row in a process of their own.

A 30 x 30 diagram by the full model costs 0.3-0.8 s of CPU.  Filled in a thread of the
server it would share the interpreter with the page's thread, which answers the next change
(its headline within 150 ms): each of that thread's waits on the network would wait again
for the interpreter.  A :class:`DiagramProcess` fills them in a child process instead, and
hands each drawing back to the page as it comes; a newer request stops the diagram before
it within a point.

:func:`drawings` is what either side runs: the drawings of one diagram (a copy of its codes
after its first row, after each batch of rows, and after its last row).
"""

from __future__ import annotations

import multiprocessing
import os
import queue
import threading
import time
from collections.abc import Callable, Iterator
from typing import Any

from .model import Inputs
from .planes import PhaseDiagram, RowStates, phase_rows

__all__ = ["DRAW_EVERY", "NICENESS", "PARENT_CHECK", "DiagramProcess", "drawings"]

#: Seconds between two drawings of a diagram being filled (its first and last rows always
#: drawn).
DRAW_EVERY = 0.2

#: A request: ``(token, inputs, x_key, y_key, view, n)``.
Request = tuple[int, Inputs, str, str, str, int]


def drawings(inputs: Inputs, x_key: str, y_key: str, view: str, n: int, states: RowStates,
             stop: Callable[[], bool]) -> Iterator[tuple[PhaseDiagram | str, int]]:
    """``(diagram, rows filled)`` for the drawings of the ``n`` x ``n`` diagram of the plane
    (``x_key``, ``y_key``) (:func:`~neurogel.explorer.planes.phase_rows`, with ``states``
    kept from the diagrams before), or the message of an impossible plane; nothing more once
    ``stop()`` (asked before each point) is true."""
    try:
        d, rows = phase_rows(inputs, x_key, y_key, view, n, stop=stop, states=states)
    except ValueError as exc:
        yield str(exc), 0
        return
    drawn = time.perf_counter()
    for filled in rows:
        if stop():
            return
        if filled in (1, n) or time.perf_counter() - drawn >= DRAW_EVERY:
            drawn = time.perf_counter()
            yield PhaseDiagram(d.x_axis, d.y_axis, d.x, d.y, d.codes.copy(), d.x0, d.y0,
                               d.route), filled


#: How much lower the child's CPU priority is than the server's (:func:`os.nice`): on a
#: busy machine the page's answer to a change comes first, the diagram after.
NICENESS = 5

#: Seconds between two checks, by an idle child, that its parent is still there (a server
#: ended by a signal does not end its children).
PARENT_CHECK = 1.0


def _next_request(requests: Any) -> Request | None:
    """The latest of the waiting requests, once there is one; None at the end (a None
    request, or the parent gone)."""
    parent = multiprocessing.parent_process()
    while True:
        try:
            request = requests.get(timeout=PARENT_CHECK)
            break
        except queue.Empty:
            if parent is not None and not parent.is_alive():
                return None
    while request is not None:
        try:
            request = requests.get_nowait()
        except queue.Empty:
            break
    return request  # type: ignore[no-any-return]


def _serve(requests: Any, results: Any, latest: Any) -> None:
    """The child's loop: the latest request's drawings to ``results`` until the end, at a
    lower CPU priority than the page (:data:`NICENESS`)."""
    if hasattr(os, "nice"):
        os.nice(NICENESS)
    states: dict[tuple[str, str], RowStates] = {}
    try:
        while (request := _next_request(requests)) is not None:
            token, inputs, x_key, y_key, view, n = request
            key = (inputs.route, inputs.load)
            kept = states.setdefault(key, RowStates(*key))
            for drawing in drawings(inputs, x_key, y_key, view, n, kept,
                                    lambda t=token: latest.value != t):
                results.put((token, *drawing))
    except (EOFError, OSError, KeyboardInterrupt):  # the parent has gone
        return


class DiagramProcess:
    """A child process that fills the diagrams a page asks for, newest first.

    ``draw(token, diagram, rows)`` is called, in a reader thread of this process, for each
    drawing of the latest request; the page schedules its drawing from there.
    """

    def __init__(self, draw: Callable[[int, PhaseDiagram | str, int], None]) -> None:
        ctx = multiprocessing.get_context("spawn")
        self._latest = ctx.Value("q", 0, lock=False)
        self._requests: Any = ctx.Queue()
        self._results: Any = ctx.Queue()
        self._draw = draw
        self._process = ctx.Process(target=_serve, name="neurogel-diagrams", daemon=True,
                                    args=(self._requests, self._results, self._latest))
        self._process.start()
        self._reader = threading.Thread(target=self._read, name="neurogel-diagram-reader",
                                        daemon=True)
        self._reader.start()

    def submit(self, token: int, inputs: Inputs, x_key: str, y_key: str, view: str,
               n: int) -> None:
        """Fill this diagram; the one of an older token stops within a point."""
        self._latest.value = token
        self._requests.put((token, inputs, x_key, y_key, view, n))

    def supersede(self, token: int) -> None:
        """Stop every diagram older than ``token`` (a change with nothing to draw)."""
        self._latest.value = token

    def _read(self) -> None:
        while True:
            try:
                item = self._results.get()
            except (EOFError, OSError):
                return
            if item is None:
                return
            token, diagram, rows = item
            if token == self._latest.value:
                self._draw(token, diagram, rows)

    def close(self) -> None:
        """End the child and the reader."""
        self._latest.value = -1
        self._requests.put(None)
        self._results.put(None)
        self._process.join(5.0)
        if self._process.is_alive():
            self._process.terminate()
