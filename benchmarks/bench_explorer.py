"""Benchmark of the explorer's response times: one command, ratios against baselines measured
in the same run and against the 200 ms response budget.

    python benchmarks/bench_explorer.py            # 30 x 30 diagrams, 3 pages x 7 changes
    python benchmarks/bench_explorer.py --quick    # 15 x 15, 2 pages x 3 changes
    python benchmarks/bench_explorer.py --with-location   # and the page as before the fix

It reports (medians of repeated calls)

* the closed-form answer to a control change (:func:`neurogel.explorer.model.evaluate`:
  Table I -> groups -> treatments -> state) against the baseline of the bare library call
  (:func:`neurogel.analytic.neurite.neurite_state_metamodel` on ready groups);
* the phase diagram (computed in the page's worker thread, first 12 x 12 then full size) in a
  plane of groups, of physical parameters and of doses, against the budget;
* the server-side update of the page (:meth:`ExplorerApp.update`, with the diagram drawn
  synchronously) against the budget;
* when ``/usr/bin/chromium`` exists: the round trip in headless Chromium from pressing Enter
  on a dose to the new state on the page, served by ``neurogel explore``, on several fresh page
  loads: the first change after each load (the page drawn completely, phase diagram included,
  and left to settle for a second) apart from the later changes.  It is timed twice: in the
  page (``performance.now()`` from the key press to the animation frame after the new state
  entered the DOM) and as Playwright sees it (its ``wait_for`` polls, which adds tens of ms).

The load averages (1, 5, 15 min) before and after are printed: the machine may be shared.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from neurogel.analytic.neurite import neurite_state_metamodel
from neurogel.explorer.model import Inputs, evaluate
from neurogel.explorer.planes import phase_diagram
from neurogel.physical import PAPER_PHYSICAL

BUDGET = 0.2  # s, the response the issue asks of the closed-form parts
CHROMIUM = Path("/usr/bin/chromium")


def _median(func: Callable[[], object], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        func()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def _load() -> str:
    return " / ".join(f"{x:.2f}" for x in os.getloadavg()) + " (1 / 5 / 15 min)"


def _row(label: str, seconds: float, ratio: str) -> None:
    print(f"{label:<66s} {1e3 * seconds:9.2f} ms   {ratio}")


#: Page script: the time of the Enter key press (capture phase, before the widget sees it).
_KEYDOWN = """document.addEventListener('keydown', (e) => {
  if (e.key === 'Enter') { window.__ngTiming = {key: performance.now()}; }
}, true);"""

#: Run on the state element before the change: records when the new state is in the DOM and
#: the next animation frame after that (the frame that paints it).
_WATCH = """(el, state) => {
  const root = el.getRootNode();
  const observer = new MutationObserver(() => {
    if (!root.querySelector(`.ng-state[data-state="${state}"]`)) { return; }
    observer.disconnect();
    const t = window.__ngTiming;
    t.shown = performance.now();
    requestAnimationFrame(() => { t.painted = performance.now(); });
  });
  observer.observe(root, {subtree: true, childList: true, attributes: true,
                          characterData: true});
}"""


#: ``neurogel explore`` as it was served before the first-change fix: with Panel's Location
#: component (see :mod:`neurogel.explorer.server`), for the ``--with-location`` baseline.
_SERVE_WITH_LOCATION = """import sys
import panel as pn
panel_serve = pn.serve
pn.serve = lambda *args, **kwargs: panel_serve(*args, **{**kwargs, "location": True})
from neurogel.explorer.server import serve
serve(port=int(sys.argv[1]))
"""


def _browser_round_trip(pages: int, changes: int, location: bool = False
                        ) -> list[list[tuple[float, float]]]:
    """Per change, for each of ``pages`` fresh page loads: seconds from the Enter key press on
    a dose to the frame painting the new state, timed in the page, and to Playwright seeing
    it (which adds the polling of its ``wait_for``).  ``location`` serves the page with
    Panel's Location component, as before the first-change fix."""
    from playwright.sync_api import sync_playwright

    from neurogel.explorer.server import free_port

    port = free_port()
    command = ([sys.executable, "-c", _SERVE_WITH_LOCATION] if location else
               [sys.executable, "-m", "neurogel.cli.main", "explore", "--port"])
    proc = subprocess.Popen([*command, str(port)], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    try:
        assert proc.stdout is not None
        for line in proc.stdout:
            if "serving at" in line:
                break
        args = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                "--no-first-run", "--disable-background-networking",
                "--disable-component-update", "--disable-sync"]
        out = []
        with sync_playwright() as pw, tempfile.TemporaryDirectory() as profile:
            ctx = pw.chromium.launch_persistent_context(
                profile, executable_path=str(CHROMIUM), headless=True, args=args)
            ctx.add_init_script(_KEYDOWN)
            for _ in range(pages):
                page = ctx.new_page()
                page.set_default_timeout(60_000)
                page.goto(f"http://127.0.0.1:{port}/")
                page.locator('.ng-state[data-valid="true"]').wait_for()
                page.locator(".ng-phase-status").wait_for(state="attached")
                page.locator(".ng-phase canvas").first.wait_for()
                page.wait_for_timeout(1000)
                box = page.locator(".ng-dose-blebbistatin input").first
                trips = []
                for k in range(changes):
                    dose, state = ("0.8", "motile") if k % 2 == 0 else ("0", "static")
                    box.fill(dose)
                    page.locator(".ng-state").first.evaluate(_WATCH, state)
                    t0 = time.perf_counter()
                    box.press("Enter")
                    page.locator(f'.ng-state[data-state="{state}"]').wait_for()
                    seen = time.perf_counter() - t0
                    page.wait_for_function("() => window.__ngTiming && "
                                           "window.__ngTiming.painted !== undefined")
                    t = page.evaluate("window.__ngTiming")
                    trips.append((1e-3 * (t["painted"] - t["key"]), seen))
                    page.wait_for_timeout(300)  # the diagram follows; the next change is new
                out.append(trips)
                page.close()
            ctx.close()
        return out
    finally:
        proc.terminate()
        proc.wait(15)


def main() -> None:
    """Parse arguments, run the measurements, print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="reduced sizes")
    parser.add_argument("--with-location", action="store_true",
                        help="also time the page served with Panel's Location component "
                        "(the state before the first-change fix), as a baseline")
    args = parser.parse_args()
    n, repeat, pages, changes = (15, 3, 2, 3) if args.quick else (30, 5, 3, 7)
    print(f"machine: {platform.machine()} {platform.processor() or ''}, {os.cpu_count()} cpus, "
          f"python {platform.python_version()}, load average {_load()}")

    treated = Inputs(doses={"blebbistatin": 0.6, "taxol": 0.3})
    groups = PAPER_PHYSICAL.to_dimensionless()
    base = _median(lambda: neurite_state_metamodel(groups), 200)
    ev = _median(lambda: evaluate(treated), 50)
    _row("baseline: neurite_state_metamodel(groups)", base, "1 (baseline)")
    _row("control change: evaluate(Table I + 2 drugs)", ev,
         f"{ev / base:7.1f} x baseline, {ev / BUDGET:.3f} of budget")
    planes = [("group:Qmu", "group:Qc", "dimensionless", "groups (Qmu, Qc)"),
              ("physical:sigma_mu", "physical:chi_cbar", "physical", "Table I (sigma_mu, chi c)"),
              ("dose:blebbistatin", "dose:nocodazole", "physical", "doses (blebbistatin, "
               "nocodazole)")]
    for size in (12, n):  # the page draws a 12 x 12 diagram first, then the full one
        for xk, yk, view, label in planes:
            t = _median(lambda xk=xk, yk=yk, view=view, size=size:
                        phase_diagram(treated, xk, yk, view, size), repeat)
            _row(f"phase diagram {size}x{size}, {label}", t,
                 f"{t / base:7.0f} x baseline, {t / BUDGET:.3f} of budget")

    from neurogel.explorer.app import ExplorerApp

    app = ExplorerApp(grid=n)
    app.layout()
    doses = iter([0.6, 0.0] * repeat)
    t = _median(lambda: setattr(app.doses["blebbistatin"], "value", next(doses)), repeat)
    app.close()
    _row("page update, server side (summary + loads + diagram)", t,
         f"{t / ev:7.1f} x evaluate, {t / BUDGET:.3f} of budget")
    if CHROMIUM.exists():
        runs = [("", False)] + ([("before fix, ", True)] if args.with_location else [])
        for tag, location in runs:
            trips = _browser_round_trip(pages, changes, location)
            for i, how in ((0, "timed in page"), (1, "seen by Playwright")):
                later = [c[i] for page in trips for c in page[1:]]
                first = [page[0][i] for page in trips]
                rt, ft = statistics.median(later), statistics.median(first)
                _row(f"browser, {tag}{how}: later changes (median of {len(later)})", rt,
                     f"{rt / ev:7.1f} x evaluate, {rt / BUDGET:.3f} of budget "
                     f"(max {1e3 * max(later):.0f} ms)")
                _row(f"browser, {tag}{how}: first change (median of {pages} loads)", ft,
                     f"{ft / rt:7.2f} x later changes, {ft / BUDGET:.3f} of budget "
                     f"(each: {', '.join(f'{1e3 * t:.0f}' for t in first)} ms)")
    else:
        print("browser round trip: skipped (/usr/bin/chromium absent)")
    print(f"load average after: {_load()}")


if __name__ == "__main__":
    main()
