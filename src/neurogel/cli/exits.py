"""The exit-code policy of every command, and the one place that turns failures into it.

=====  ==================================================================================
code   meaning
=====  ==================================================================================
0      a decided answer (a state collapse / static / motile, a number with its status, or
       "no such state here", status NO_SOLUTION)
1      a solver failure or an undecided state (the output still says which, with ``null``
       for the values that were not computed), or an operating-system failure while working
2      bad input: an invalid option, parameter, file or output location, refused before
       any work with a message naming the option
130    interrupted (Ctrl-C): one line on standard error, finished work kept
=====  ==================================================================================

:func:`guarded` wraps every command: :class:`~neurogel.parameters.ParameterError` and
:class:`ValueError` (invalid input) exit 2, :class:`OSError` (a folder that vanished, a full
disk) and :class:`~concurrent.futures.BrokenExecutor` (worker processes killed) exit 1,
:class:`KeyboardInterrupt` exits 130, each with one line and no traceback; a
:class:`~neurogel.parameters.PlausibilityWarning` is printed as one ``warning:`` line.
:func:`exit_for` maps a result's state and status to 0 or 1; :func:`finish_sweep` gives 1 to
a sweep none of whose points is decided.
"""

from __future__ import annotations

import functools
import warnings
from collections.abc import Callable, Iterable, Mapping
from concurrent.futures import BrokenExecutor
from typing import Any, TypeVar

import typer

from ..parameters import ParameterError, PlausibilityWarning
from ..results import State, Status

__all__ = ["ANSWER", "BAD_INPUT", "FAILURE", "INTERRUPTED", "exit_for", "fail", "finish",
           "finish_all", "finish_sweep", "guarded", "is_decided"]

ANSWER = 0
FAILURE = 1
BAD_INPUT = 2
INTERRUPTED = 130

_DECIDED = frozenset({State.COLLAPSE.value, State.STATIC.value, State.MOTILE.value})

F = TypeVar("F", bound=Callable[..., Any])


def is_decided(state: object) -> bool:
    """True for the states collapse, static and motile (not undecided, failed or missing)."""
    return str(getattr(state, "value", state)) in _DECIDED


def exit_for(state: object = None, status: int | None = None) -> int:
    """Exit code of a result: 0 when decided; without a state, 0 for a non-negative status
    or :attr:`~neurogel.results.Status.NO_SOLUTION` (the state asked about does not exist
    there: a decided answer, e.g. no static state to test for stability above Q_s)."""
    if state is not None:
        return ANSWER if is_decided(state) else FAILURE
    if status is None or int(status) >= 0 or int(status) == Status.NO_SOLUTION:
        return ANSWER
    return FAILURE


def finish(state: object = None, status: int | None = None) -> None:
    """Leave the command with :func:`exit_for` when it is not 0 (after printing the result)."""
    code = exit_for(state, status)
    if code != ANSWER:
        raise typer.Exit(code=code)


def finish_all(states: Iterable[object]) -> None:
    """Leave with 1 when any of several results (e.g. before and after a treatment, or one
    per tip force) is not decided."""
    if not all(is_decided(s) for s in states):
        raise typer.Exit(code=FAILURE)


def finish_sweep(counts: Mapping[str, int]) -> None:
    """Leave with 1 when a sweep holds points and none of them is decided (every one failed
    or is undecided): it answered nothing, so it cannot exit as an answer.  A sweep with some
    decided points exits 0; its counts and failures say which were not."""
    if sum(counts.values()) and not any(n for s, n in counts.items() if is_decided(s)):
        fail(f"no point of the sweep was decided (counts {dict(counts)}); the failures "
             "above say why", FAILURE)


def fail(exc: BaseException | str, code: int = BAD_INPUT) -> None:
    """Print ``error: <message>`` in one line and exit with ``code`` (default 2)."""
    typer.echo(f"error: {exc}", err=True)
    raise typer.Exit(code=code)


def _warning_line(show: Callable[..., None], message: Warning | str, category: type[Warning],
                  *args: Any, **kwargs: Any) -> None:
    """Show a :class:`~neurogel.parameters.PlausibilityWarning` as one ``warning:`` line
    (other warnings through ``show``, as Python shows them)."""
    if issubclass(category, PlausibilityWarning):
        typer.echo(f"warning: {message}", err=True)
    else:
        show(message, category, *args, **kwargs)


def guarded(func: F) -> F:
    """Decorator applying the exit-code policy to the exceptions of a command."""

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("default", PlausibilityWarning)
                warnings.showwarning = functools.partial(_warning_line, warnings.showwarning)
                return func(*args, **kwargs)
        except (ParameterError, ValueError) as exc:
            fail(exc)
        except (OSError, BrokenExecutor) as exc:  # a full disk, killed worker processes
            fail(exc, FAILURE)
        except KeyboardInterrupt:
            typer.echo("interrupted", err=True)
            raise typer.Exit(code=INTERRUPTED) from None

    return wrapper  # type: ignore[return-value]
