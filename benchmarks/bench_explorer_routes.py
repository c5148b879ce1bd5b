"""Benchmark of the explorer by the full model against the meta-model, with its targets.

    python benchmarks/bench_explorer_routes.py            # 30 x 30 diagrams, 8 changes a route
    python benchmarks/bench_explorer_routes.py --quick    # 4 changes a route

The explorer answers by the full model (:data:`neurogel.routes.DEFAULT_ROUTE`); the
meta-model, the closed forms it answered by before, is the baseline, measured in the same run
on the same points.  It reports

* server side, one process: the state by each route alone
  (:func:`neurogel.explorer.model.state_of` on ready groups) and the whole answer to a change
  (:func:`neurogel.explorer.model.evaluate`: Table I -> groups -> drugs -> state; by the
  meta-model it solves the full model as well, for the difference it shows) at four points
  (Table I; blebbistatin 0.8; tip force 15 pN with blebbistatin 1 and
  E tau 5 MPa s; the growth cone with E tau 5 MPa s), and the 30 x 30 phase diagram
  (:func:`neurogel.explorer.planes.phase_rows`: the time to its first row and to its last)
  in four planes, by each route;
* when ``/usr/bin/chromium`` exists, in headless Chromium on ``neurogel explore``: for each
  route, changes of a control typed into the page (the blebbistatin dose with the growth
  cone, the tip force when towing), each to a value not seen before, timed in the page with
  ``performance.now()`` from the Enter key press to the headline's new text, and to the
  drawing of the complete diagram; the partial drawings seen in between are counted (the
  rows are drawn as they come).  Then as many changes typed 100 ms after the previous
  headline, while the diagram of the change before is still being filled (headline only).

Targets (the full model): the headline within 150 ms of every change (both kinds), the
30 x 30 diagram complete within 2 s.  The script prints whether each is met and exits with 1
when one is not.  The load averages before and after are printed: the machine may be shared.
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
from pathlib import Path

from bench_explorer import _load, _median  # the same measures as the closed-form bench

from neurogel.explorer.controls import GROWTH_CONE, TIP_FORCE, default_physical
from neurogel.explorer.model import ROUTES, Inputs, evaluate, state_of
from neurogel.explorer.planes import phase_rows
from neurogel.routes import DEFAULT_ROUTE

HEADLINE_TARGET = 0.150  # s, key press to the full model's headline
DIAGRAM_TARGET = 2.0  # s, key press to the full model's complete 30 x 30 diagram
N = 30
CHROMIUM = Path("/usr/bin/chromium")
BASELINE = "metamodel"

ISSUE = dict(physical={**default_physical(), "E_tau": 5e6}, doses={"blebbistatin": 1.0})
POINTS = {
    "Table I, growth cone": Inputs(),
    "blebbistatin 0.8, growth cone": Inputs(doses={"blebbistatin": 0.8}),
    "tip force 15 pN, blebbistatin 1, E tau 5": Inputs(load=TIP_FORCE, force_pN=15.0,
                                                       **ISSUE),
    "E tau 5 MPa s, growth cone": Inputs(physical=ISSUE["physical"]),
}
PLANES = [
    (Inputs(), "physical:sigma_mu", "physical:chi_cbar", "physical",
     "growth cone, (sigma_mu, chi c), the page's default"),
    (Inputs(doses={"blebbistatin": 0.6}), "group:a", "group:eps", "dimensionless",
     "growth cone, (a, eps)"),
    (Inputs(), "dose:blebbistatin", "dose:nocodazole", "physical",
     "growth cone, (blebbistatin, nocodazole)"),
    (Inputs(load=TIP_FORCE, force_pN=15.0, **ISSUE), "physical:sigma_mu", "physical:chi_cbar",
     "physical", "tip force 15 pN, issue point, (sigma_mu, chi c)"),
]


def _diagram(inputs: Inputs, x: str, y: str, view: str) -> tuple[float, float, float]:
    """Seconds to the first row and to the last of a 30 x 30 diagram, and its CPU time."""
    t0, c0 = time.perf_counter(), time.process_time()
    _, rows = phase_rows(inputs, x, y, view, N)
    first = None
    for _ in rows:
        first = first if first is not None else time.perf_counter() - t0
    return float(first), time.perf_counter() - t0, time.process_time() - c0


def server_side(repeat: int) -> dict[str, list[float]]:
    """Print the server-side table; return the full model's diagram times."""
    for inputs in POINTS.values():  # compile and warm both routes
        for route in ROUTES:
            evaluate(inputs.with_changes(route=route))
    print(f"{'server side (median)':<58s} {'metamodel':>12s} {'full':>12s}   full / meta")
    for label, inputs in POINTS.items():
        ev = evaluate(inputs)
        t = {r: _median(lambda r=r, p=ev.params, load=inputs.load: state_of(p, load, r),
                        repeat) for r in ROUTES}
        state = ev.state.state.value if ev.state is not None else "failed"
        print(f"state: {label} ({state})"[:58].ljust(58)
              + f" {1e3 * t[BASELINE]:9.3f} ms {1e3 * t[DEFAULT_ROUTE]:9.3f} ms"
              f"   {t[DEFAULT_ROUTE] / t[BASELINE]:8.1f}x")
        t = {r: _median(lambda r=r, i=inputs: evaluate(i.with_changes(route=r)), repeat)
             for r in ROUTES}
        print("  evaluate(inputs) by the route (the meta-model's: and the full)".ljust(58)
              + f" {1e3 * t[BASELINE]:9.3f} ms {1e3 * t[DEFAULT_ROUTE]:9.3f} ms")
    full: list[float] = []
    for inputs, x, y, view, label in PLANES:
        out = {r: _diagram(inputs.with_changes(route=r), x, y, view) for r in ROUTES}
        full.append(out[DEFAULT_ROUTE][1])
        print(f"diagram 30x30, {label}"[:58].ljust(58)
              + f" {1e3 * out[BASELINE][1]:9.0f} ms {1e3 * out[DEFAULT_ROUTE][1]:9.0f} ms"
              f"   {out[DEFAULT_ROUTE][1] / out[BASELINE][1]:8.1f}x"
              f"   (first row {1e3 * out[DEFAULT_ROUTE][0]:.0f} ms, "
              f"CPU {1e3 * out[DEFAULT_ROUTE][2]:.0f} ms)")
    return {"diagram": full}


#: Page script: the time of each Enter key press (capture phase, before the widget sees it).
_KEYDOWN = """document.addEventListener('keydown', (e) => {
  if (e.key === 'Enter') { window.__ngKey = performance.now(); }
}, true);"""

#: Run before a change on the headline and the diagram's status element: records, in ms
#: after the key press, when the headline's text first differs from its text before, and
#: every drawing of the diagram (rows drawn, complete) until the complete one.
_WATCH = """([headline, status]) => {
  const before = headline.textContent;
  const token = status.getAttribute('data-token');
  const t = {drawings: []};
  window.__ngTiming = t;
  const hroot = headline.getRootNode();
  const hobs = new MutationObserver(() => {
    const now = hroot.querySelector('.ng-state');
    if (!now || now.textContent === before) { return; }
    hobs.disconnect();
    t.headline = performance.now() - window.__ngKey;
  });
  hobs.observe(hroot, {subtree: true, childList: true, attributes: true,
                       characterData: true});
  const sroot = status.getRootNode();
  const sobs = new MutationObserver(() => {
    const s = sroot.querySelector('.ng-phase-status');
    if (!s || s.getAttribute('data-token') === token) { return; }
    const rows = s.getAttribute('data-rows'), complete = s.getAttribute('data-complete');
    const last = t.drawings[t.drawings.length - 1];
    if (last && last.rows === rows && last.token === s.getAttribute('data-token')) { return; }
    t.drawings.push({rows: rows, token: s.getAttribute('data-token'),
                     at: performance.now() - window.__ngKey});
    if (complete === 'true') { sobs.disconnect(); t.diagram = performance.now() - window.__ngKey; }
  });
  sobs.observe(sroot, {subtree: true, childList: true, attributes: true});
}"""


def _type(page: object, css: str, value: str) -> None:
    box = page.locator(f"{css} input").first  # type: ignore[attr-defined]
    box.fill(value)
    box.press("Enter")


def _control(load: str, k: int, even: float, odd: float, force: float) -> tuple[str, str]:
    """The control and the value of the ``k``-th change in a load mode: a blebbistatin dose
    (``even + 0.01 k`` or ``odd + 0.01 k``) with the growth cone, a force (``force + 0.5 k``
    pN) under a tip force; no value comes twice in a run."""
    if load == GROWTH_CONE:
        return ".ng-dose-blebbistatin", f"{(even if k % 2 == 0 else odd) + 0.01 * k:.2f}"
    return ".ng-force", f"{force + 0.5 * k:.1f}"


def browser(changes: int) -> dict[str, dict[str, list[float]]]:
    """Per route: headline and complete-diagram times (s) of ``changes`` changes in each
    load mode, and the number of partial drawings of each diagram."""
    from playwright.sync_api import sync_playwright

    from neurogel.explorer.server import free_port

    port = free_port()
    proc = subprocess.Popen([sys.executable, "-m", "neurogel.cli.main", "explore", "--port",
                             str(port)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)
    args = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
            "--disable-background-networking", "--disable-component-update", "--disable-sync"]
    labels = {"full": "full model (default)", "metamodel": "meta-model (approximation)"}
    out: dict[str, dict[str, list[float]]] = {}
    try:
        assert proc.stdout is not None
        for line in proc.stdout:
            if "serving at" in line:
                break
        with sync_playwright() as pw, tempfile.TemporaryDirectory() as profile:
            ctx = pw.chromium.launch_persistent_context(
                profile, executable_path=str(CHROMIUM), headless=True, args=args,
                viewport={"width": 1600, "height": 1100})
            ctx.add_init_script(_KEYDOWN)
            for route in (BASELINE, DEFAULT_ROUTE):
                page = ctx.new_page()
                page.set_default_timeout(60_000)
                page.goto(f"http://127.0.0.1:{port}/")
                page.locator('.ng-phase-status[data-complete="true"]').wait_for(
                    state="attached")
                page.locator(".ng-route select").select_option(label=labels[route])
                page.locator(f'.ng-phase-status[data-complete="true"][data-route="{route}"]'
                             ).wait_for(state="attached")
                res: dict[str, list[float]] = {}
                for load in (GROWTH_CONE, TIP_FORCE):
                    page.locator(".ng-load button", has_text=load).click()
                    page.locator('.ng-phase-status[data-complete="true"]').wait_for(
                        state="attached")
                    page.wait_for_timeout(2500)  # the load's own diagram completes
                    for k in range(changes):  # each change after the last diagram
                        css, value = _control(load, k, 0.80, 0.20, 15.0)
                        headline = page.locator(".ng-state").first.element_handle()
                        status = page.locator(".ng-phase-status").first.element_handle()
                        page.evaluate(_WATCH, [headline, status])
                        _type(page, css, value)
                        page.wait_for_function("() => window.__ngTiming.diagram !== undefined"
                                               " && window.__ngTiming.headline !== undefined")
                        t = page.evaluate("window.__ngTiming")
                        for key, value in (("headline", 1e-3 * t["headline"]),
                                           ("diagram", 1e-3 * t["diagram"]),
                                           ("partial", float(len(t["drawings"]) - 1))):
                            res.setdefault(key, []).append(value)
                            res.setdefault(f"{key}, {load}", []).append(value)
                        page.wait_for_timeout(300)
                    for k in range(changes):  # each change 100 ms after the last headline
                        css, value = _control(load, k, 0.45, 0.15, 20.0)
                        headline = page.locator(".ng-state").first.element_handle()
                        status = page.locator(".ng-phase-status").first.element_handle()
                        page.evaluate(_WATCH, [headline, status])
                        _type(page, css, value)
                        page.wait_for_function("() => window.__ngTiming.headline !== undefined")
                        t = page.evaluate("window.__ngTiming")
                        for key in ("busy", f"busy, {load}"):
                            res.setdefault(key, []).append(1e-3 * t["headline"])
                        page.wait_for_timeout(100)
                    page.wait_for_timeout(2500)  # the last diagram completes
                out[route] = res
                page.close()
            ctx.close()
    finally:
        proc.terminate()
        proc.wait(15)
    return out


def main() -> int:
    """Parse arguments, measure, print the tables and the targets; 1 if a target is missed."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="4 changes a route and mode")
    args = parser.parse_args()
    changes, repeat = (4, 5) if args.quick else (8, 9)
    print(f"machine: {platform.machine()} {platform.processor() or ''}, {os.cpu_count()} cpus, "
          f"python {platform.python_version()}, load average {_load()}")
    server = server_side(repeat)
    met = True
    if CHROMIUM.exists():
        trips = browser(changes)
        print(f"\n{'in the page (ms), per change: median (max)':<58s} "
              f"{'metamodel':>12s} {'full':>12s}")
        for load in (GROWTH_CONE, TIP_FORCE):
            for key, what, scale in (("headline", "key press -> new headline", 1e3),
                                     ("busy", "the same, a diagram still being filled", 1e3),
                                     ("diagram", "key press -> complete 30x30 diagram", 1e3),
                                     ("partial", "partial drawings before it", 1.0)):
                b, f = trips[BASELINE][f"{key}, {load}"], trips[DEFAULT_ROUTE][f"{key}, {load}"]
                print(f"{load}: {what}".ljust(58)
                      + f" {scale * statistics.median(b):5.0f} ({scale * max(b):4.0f})"
                      f" {scale * statistics.median(f):5.0f} ({scale * max(f):4.0f})")
        full = trips[DEFAULT_ROUTE]
        for name, value, target in (("headline", max(full["headline"] + full["busy"]),
                                     HEADLINE_TARGET),
                                    ("diagram", max(full["diagram"]), DIAGRAM_TARGET)):
            ok = value <= target
            met &= ok
            print(f"target, full model, {name} <= {1e3 * target:.0f} ms in the page: "
                  f"{'met' if ok else 'NOT met'} (slowest change {1e3 * value:.0f} ms)")
    else:
        print("browser: skipped (/usr/bin/chromium absent); targets not checked")
    slowest = max(server["diagram"])
    ok = slowest <= DIAGRAM_TARGET
    met &= ok
    print(f"target, full model, 30x30 diagram computed <= {DIAGRAM_TARGET:.0f} s (server side): "
          f"{'met' if ok else 'NOT met'} (slowest plane {slowest:.2f} s)")
    print(f"load average after: {_load()}")
    return 0 if met else 1


if __name__ == "__main__":
    raise SystemExit(main())
