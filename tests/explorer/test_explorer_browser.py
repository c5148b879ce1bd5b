"""End-to-end tests of ``neurogel explore`` in headless Chromium (Debian's ``chromium``).

The module starts the real command on a free port of 127.0.0.1, drives the page with
Playwright and compares what it displays with the library computed here for the same input.
Screenshots go to ``test-artifacts/explorer/``.
"""

from __future__ import annotations

import json
import queue
import socket
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

CHROMIUM = Path("/usr/bin/chromium")
pytestmark = [
    pytest.mark.browser,
    pytest.mark.skipif(not CHROMIUM.exists(),
                       reason="browser tests need Debian's chromium at /usr/bin/chromium "
                       "(apt-get install chromium)"),
]
sync_api = pytest.importorskip("playwright.sync_api")

from neurogel.analytic import metamodel  # noqa: E402
from neurogel.axoplasm import AxoplasmProblem, TipCoupling, simulate  # noqa: E402
from neurogel.explorer.controls import TIP_FORCE, default_physical  # noqa: E402
from neurogel.explorer.model import Inputs, evaluate, towed_state  # noqa: E402
from neurogel.explorer.server import free_port  # noqa: E402
from neurogel.neurite.whole import solve_neurite_full  # noqa: E402
from neurogel.physical import PAPER_PHYSICAL  # noqa: E402
from neurogel.treatments import treat  # noqa: E402

ARTIFACTS = Path(__file__).resolve().parents[2] / "test-artifacts" / "explorer"
LAUNCH_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
               "--no-first-run", "--disable-background-networking",
               "--disable-component-update", "--disable-sync"]
SCALES = PAPER_PHYSICAL.scales
TIMEOUT_MS = 30_000


def _start(command: list[str]) -> tuple[subprocess.Popen[str], str]:
    """Start a server command and wait for the address it prints."""
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)
    lines: queue.Queue[str] = queue.Queue()
    assert proc.stdout is not None
    threading.Thread(target=lambda: [lines.put(x) for x in proc.stdout],  # type: ignore[union-attr]
                     daemon=True).start()
    url, seen, deadline = "", [], time.monotonic() + 120.0
    while not url and time.monotonic() < deadline and proc.poll() is None:
        try:
            line = lines.get(timeout=1.0)
        except queue.Empty:
            continue
        seen.append(line)
        if "serving at" in line:
            url = line.split("serving at", 1)[1].strip()
    if not url:
        proc.kill()
        pytest.fail(f"{' '.join(command)} did not start: {''.join(seen)}")
    return proc, url


def _stop(proc: subprocess.Popen[str]) -> None:
    proc.terminate()
    try:
        proc.wait(15.0)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait(5.0)


@pytest.fixture(scope="module")
def server() -> Iterator[str]:
    """``neurogel explore --port N`` in a subprocess; yields the address it prints."""
    port = free_port()
    proc, url = _start([sys.executable, "-m", "neurogel.cli.main", "explore", "--port",
                        str(port)])
    assert url == f"http://127.0.0.1:{port}/"
    yield url
    _stop(proc)


@pytest.fixture(scope="module")
def browser_context() -> Iterator[object]:
    with sync_api.sync_playwright() as pw, tempfile.TemporaryDirectory() as profile:
        ctx = pw.chromium.launch_persistent_context(
            profile, executable_path=str(CHROMIUM), headless=True, args=LAUNCH_ARGS,
            viewport={"width": 1600, "height": 1100})
        yield ctx
        ctx.close()


@pytest.fixture(scope="module")
def page(server: str, browser_context) -> Iterator[object]:
    """One page for the module (a page load costs seconds); each test restores what it
    changes."""
    pg = browser_context.new_page()
    pg.set_default_timeout(TIMEOUT_MS)
    pg.goto(server)
    pg.locator('.ng-state[data-valid="true"]').wait_for()
    yield pg
    pg.close()


def _shot(pg, name: str) -> None:
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    pg.screenshot(path=str(ARTIFACTS / f"{name}.png"), full_page=True)


def _type(pg, css: str, value: str) -> None:
    box = pg.locator(f"{css} input").first
    box.fill(value)
    box.press("Enter")


def _value(pg, css: str, attr: str = "data-value") -> float:
    return float(pg.locator(css).first.get_attribute(attr))


def _outward_address() -> str:
    """The address of the interface that routes outwards (no packet is sent)."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        try:
            s.connect(("198.51.100.1", 9))  # TEST-NET-2: only the routing table is read
        except OSError:
            return ""
        return str(s.getsockname()[0])


def test_server_binds_only_the_loopback_interface(server):
    port = int(server.rsplit(":", 1)[1].strip("/"))
    with socket.create_connection(("127.0.0.1", port), timeout=5.0):
        pass
    external = _outward_address()
    if not external or external.startswith("127."):
        pytest.skip("this machine has no non-loopback interface to test against")
    with pytest.raises(OSError):
        socket.create_connection((external, port), timeout=5.0).close()


def test_page_shows_the_default_state_of_the_library(page):
    expected = solve_neurite_full(PAPER_PHYSICAL.to_dimensionless()).state
    assert page.locator(".ng-state").first.get_attribute("data-state") == "static"
    assert page.locator(".ng-state").first.get_attribute("data-route") == "full"
    length = expected.length * SCALES.length.magnitude
    assert page.locator(".ng-state").first.inner_text() == \
        f"state: static {length:.4g} µm (full model)"
    assert _value(page, ".ng-length") == pytest.approx(
        expected.length * SCALES.length.magnitude, rel=1e-12)
    page.locator(".ng-phase-status").wait_for(state="attached")  # the diagram is drawn
    page.locator(".ng-phase canvas").first.wait_for()
    _shot(page, "default")
    page.locator(".ng-view button", has_text="dimensionless").click()
    page.locator('.ng-length[data-unit=""]').wait_for()
    assert _value(page, ".ng-length") == pytest.approx(expected.length, rel=1e-12)
    page.locator(".ng-view button", has_text="physical").click()
    page.locator('.ng-length[data-unit="µm"]').wait_for()


def test_blebbistatin_dose_changes_state_and_velocity_to_the_library_values(page):
    _type(page, ".ng-dose-blebbistatin", "0.8")
    page.locator('.ng-state[data-state="motile"]').wait_for()
    expected = solve_neurite_full(treat(PAPER_PHYSICAL.to_dimensionless(),
                                        "blebbistatin", 0.8)).state
    velocity = expected.velocity * SCALES.velocity.magnitude
    assert expected.state.value == "motile"
    assert _value(page, ".ng-velocity") == pytest.approx(velocity, rel=1e-12)
    assert f"{velocity:.4g} µm/h" in page.locator(".ng-velocity").first.inner_text()
    page.wait_for_timeout(500)  # let the phase diagram follow
    _shot(page, "blebbistatin-0.8")
    _type(page, ".ng-dose-blebbistatin", "0")
    page.locator('.ng-state[data-state="static"]').wait_for()


def test_invalid_dose_shows_its_message_and_no_picture(page):
    _type(page, ".ng-dose-nocodazole", "1.5")
    error = page.locator(".ng-error")
    error.wait_for()
    assert "nocodazole" in error.inner_text() and "allowed range is [0, 1]" in \
        error.inner_text()
    assert page.locator(".ng-state").first.get_attribute("data-valid") == "false"
    assert not page.locator(".ng-phase").first.is_visible()
    _shot(page, "invalid-dose")
    _type(page, ".ng-dose-nocodazole", "0")
    page.locator('.ng-state[data-valid="true"]').wait_for()
    assert page.locator(".ng-error").count() == 0
    page.locator(".ng-phase").first.wait_for(state="visible")  # its first rows drawn


def test_tip_force_gives_the_towed_state(page):
    page.locator(".ng-load button", has_text="tip force").click()
    page.locator(".ng-load-Q_applied").wait_for()
    _type(page, ".ng-force", "30")
    page.locator('.ng-state[data-state="motile"]').wait_for()
    p = PAPER_PHYSICAL.to_dimensionless().replace(Q=SCALES.load_from_force_pN(30.0))
    expected = towed_state(p, "full").velocity * SCALES.velocity.magnitude
    assert _value(page, ".ng-velocity") == pytest.approx(expected, rel=1e-12)
    page.locator(".ng-load button", has_text="growth cone").click()
    page.locator('.ng-state[data-state="static"]').wait_for()


def _start_run(page):
    """Start a run and return the status element of that run once it has finished (a page
    shared by several tests still shows the previous run's status until the new one lands)."""
    last = page.locator(".ng-sim-state[data-run]")
    previous = int(last.get_attribute("data-run")) if last.count() else 0
    page.locator(".ng-start button").click()
    done = page.locator(f'.ng-sim-state[data-phase="finished"][data-run="{previous + 1}"]')
    done.wait_for()
    return done


def test_simulation_finishes_with_the_library_state(page):
    page.locator(".ng-solver select").select_option("front law")
    done = _start_run(page)
    p = PAPER_PHYSICAL.to_dimensionless()
    Q_tip = solve_neurite_full(p).state.Q_tip
    traj = metamodel.integrate_front(p.replace(Q=Q_tip), 2.0 / SCALES.length.magnitude,
                                     24 * 3600.0 / SCALES.time.magnitude)
    assert done.get_attribute("data-state") == traj.state.value
    assert _value(page, ".ng-sim-state", "data-length") == pytest.approx(
        traj.length[-1] * SCALES.length.magnitude, rel=1e-12)
    _shot(page, "simulation-finished")
    page.locator(".ng-solver select").select_option("free boundary")


def test_free_boundary_run_shows_the_solver_result_and_profiles(page):
    page.locator(".ng-solver select").select_option("free boundary")
    _type(page, ".ng-duration", "0.01")
    done = _start_run(page)
    p = PAPER_PHYSICAL.to_dimensionless()
    Q_tip = solve_neurite_full(p).state.Q_tip
    ref = simulate(AxoplasmProblem(p.replace(Q=Q_tip), 2.0 / SCALES.length.magnitude,
                                   0.01 * 3600.0 / SCALES.time.magnitude,
                                   coupling=TipCoupling.growth_cone(p.replace(Q=Q_tip))))
    assert done.get_attribute("data-state") == ref.state.value
    assert _value(page, ".ng-sim-state", "data-length") == pytest.approx(
        ref.length * SCALES.length.magnitude, rel=1e-12)
    page.locator(".ng-profiles canvas").first.wait_for()
    _shot(page, "simulation-free-boundary")
    _type(page, ".ng-duration", "24")


def _patches(frames: list[object]) -> list[dict]:
    """The document patches among websocket frames (headers and buffers left out)."""
    out = []
    for frame in frames:
        if isinstance(frame, str) and frame.startswith('{"events"'):
            out.append(json.loads(frame))
    return out


def _change_patches(pg, frames: list[object], dose: str, state: str) -> list[dict]:
    """Type a blebbistatin dose and return the patches the server sent until the new state
    and the redrawn phase diagram were shown."""
    token = pg.locator(".ng-phase-status").first.get_attribute("data-token")
    start = len(frames)
    _type(pg, ".ng-dose-blebbistatin", dose)
    pg.locator(f'.ng-state[data-state="{state}"]').wait_for()
    pg.locator(f'.ng-phase-status:not([data-token="{token}"])').wait_for(state="attached")
    pg.wait_for_timeout(500)  # the full-size diagram follows the coarse one
    return _patches(frames[start:])


def _patched(patches: list[dict]) -> set[tuple[str, str, str]]:
    return {(e["kind"], e["model"]["id"], e.get("attr", "")) for p in patches
            for e in p["events"]}


def test_first_change_only_patches_the_models_drawn_at_load(server, browser_context):
    """The first change after the page loads sends what a later identical change sends: new
    values of the data and texts of existing models, no new models and no stylesheet lists
    (a new stylesheet list makes BokehJS lay out the whole page again)."""
    pg = browser_context.new_page()
    pg.set_default_timeout(TIMEOUT_MS)
    frames: list[object] = []
    pg.on("websocket", lambda ws: ws.on("framereceived", frames.append))
    try:
        pg.goto(server)
        pg.locator('.ng-state[data-valid="true"]').wait_for()
        pg.locator(".ng-phase-status").wait_for(state="attached")
        pg.locator(".ng-phase canvas").first.wait_for()
        pg.wait_for_timeout(1000)  # the load's full-size diagram
        first = _change_patches(pg, frames, "0.8", "motile")
        _change_patches(pg, frames, "0", "static")
        third = _change_patches(pg, frames, "0.8", "motile")
    finally:
        pg.close()
    summary = [e for p in first for e in p["events"] if e.get("attr") == "text"
               and "data-state=&quot;motile&quot;" in str(e.get("new"))]
    assert summary, "the first change sent no new state"
    assert all(not p.get("references") for p in first), "the first change created models"
    kinds = {k for k, _, _ in _patched(first)}
    attrs = {a for _, _, a in _patched(first)}
    assert kinds <= {"ModelChanged", "ColumnDataChanged"}
    assert "stylesheets" not in attrs
    assert _patched(first) == _patched(third)


def test_simulation_starts_and_cancels(browser_context):
    """The free-boundary solver decides most states in about a second, faster than a click
    can follow; this server slows its progress reports so that the run can be cancelled."""
    port = free_port()
    proc, url = _start([sys.executable, str(Path(__file__).with_name("throttled_server.py")),
                        str(port)])
    pg = browser_context.new_page()
    pg.set_default_timeout(TIMEOUT_MS)
    try:
        pg.goto(url)
        pg.locator('.ng-state[data-valid="true"]').wait_for()
        pg.locator(".ng-solver select").select_option("throttled free boundary")
        pg.locator(".ng-start button").click()
        pg.locator('.ng-sim-state[data-phase="running"]').wait_for()
        pg.wait_for_timeout(1000)
        cancel = pg.locator(".ng-cancel button")
        assert cancel.is_enabled() and not pg.locator(".ng-start button").is_enabled()
        cancel.click()
        pg.locator('.ng-sim-state[data-phase="cancelled"]').wait_for()
        assert pg.locator(".ng-start button").is_enabled()
        _shot(pg, "simulation-cancelled")
    finally:
        pg.close()
        _stop(proc)


#: Page script: the time of each Enter key press (capture phase, before the widget sees it).
_KEYDOWN = """document.addEventListener('keydown', (e) => {
  if (e.key === 'Enter') { window.__ngKey = performance.now(); }
}, true);"""

#: Run on the headline before a change: records, in the page, when its text first differs
#: from the text it had (``window.__ngShown``, ms after the key press).
_WATCH_HEADLINE = """(el) => {
  const root = el.getRootNode();
  const before = el.textContent;
  window.__ngShown = undefined;
  const observer = new MutationObserver(() => {
    const now = root.querySelector('.ng-state');
    if (!now || now.textContent === before) { return; }
    observer.disconnect();
    window.__ngShown = performance.now() - window.__ngKey;
  });
  observer.observe(root, {subtree: true, childList: true, attributes: true,
                          characterData: true});
}"""


def _headline(pg) -> str:
    return pg.locator(".ng-state").first.inner_text()


def _change_and_time(pg, css: str, value: str) -> float:
    """Type ``value`` into the control ``css`` and return the milliseconds, timed in the
    page, from the Enter key press to the headline's new text."""
    pg.locator(".ng-state").first.evaluate(_WATCH_HEADLINE)
    _type(pg, css, value)
    pg.wait_for_function("() => window.__ngShown !== undefined")
    return float(pg.evaluate("window.__ngShown"))


def _complete_diagram(pg, token: str | None) -> object:
    """The status of the first complete diagram drawn after the one of ``token``."""
    status = pg.locator('.ng-phase-status[data-complete="true"]' +
                        (f':not([data-token="{token}"])' if token else ""))
    status.wait_for(state="attached")
    return status


def test_the_issue_point_names_its_route_and_the_meta_model_its_difference(browser_context,
                                                                           server):
    """Tip force 15 pN, blebbistatin 1, E tau 5 MPa s: the headline gives the full model's
    velocity and says so; the meta-model, chosen by name, gives its 16.11 um/h with the
    full model's value and the relative difference beside it.  Every change updates the
    headline and completes the diagram (30 x 30) by the route shown.  The times from the
    key press to the new headline are printed (the targets are checked by
    ``benchmarks/bench_explorer_routes.py``, not here)."""
    pg = browser_context.new_page()
    pg.set_default_timeout(TIMEOUT_MS)
    pg.add_init_script(_KEYDOWN)
    times = []
    try:
        pg.goto(server)
        pg.locator('.ng-state[data-valid="true"]').wait_for()
        token = _complete_diagram(pg, None).get_attribute("data-token")
        pg.locator(".ng-load button", has_text="tip force").click()
        pg.locator(".ng-load-Q_applied").wait_for()
        for css, value in ((".ng-force", "15"), (".ng-param-E_tau", "5"),
                           (".ng-dose-blebbistatin", "1")):
            times.append(_change_and_time(pg, css, value))
        pg.locator('.ng-state[data-state="motile"][data-route="full"]').wait_for()
        ev = evaluate(Inputs(load=TIP_FORCE, force_pN=15.0, doses={"blebbistatin": 1.0},
                             physical={**default_physical(), "E_tau": 5e6}))
        full_v = ev.quantities("physical")["velocity"][0]
        assert round(full_v, 2) == 0.80
        assert _headline(pg) == f"state: motile {full_v:.4g} µm/h (full model)"
        status = _complete_diagram(pg, token)
        assert status.get_attribute("data-route") == "full"
        assert status.get_attribute("data-rows") == "30"
        token = status.get_attribute("data-token")
        _shot(pg, "issue-point-full-model")

        pg.locator(".ng-route select").select_option(label="meta-model (approximation)")
        pg.locator('.ng-state[data-route="metamodel"]').wait_for()
        meta = evaluate(Inputs(load=TIP_FORCE, force_pN=15.0, doses={"blebbistatin": 1.0},
                               physical={**default_physical(), "E_tau": 5e6},
                               route="metamodel"))
        meta_v = meta.quantities("physical")["velocity"][0]
        assert round(meta_v, 2) == 16.11
        assert _headline(pg) == f"state: motile {meta_v:.4g} µm/h (meta-model)"
        diff = pg.locator('.ng-route-difference[data-computed="true"]').first
        assert diff.get_attribute("data-quantity") == "velocity"
        assert float(diff.get_attribute("data-difference")) == pytest.approx(
            meta_v / full_v - 1.0, rel=1e-9)
        assert (f"the full model gives motile {full_v:.4g} µm/h here; relative difference of "
                f"the velocity {100 * (meta_v / full_v - 1.0):+.4g} %") in diff.inner_text()
        assert _complete_diagram(pg, token).get_attribute("data-route") == "metamodel"
        _shot(pg, "issue-point-meta-model")
        times.append(_change_and_time(pg, ".ng-force", "16"))  # the meta-model's headline
        pg.locator(".ng-route select").select_option(label="full model (default)")
        pg.locator('.ng-state[data-route="full"]').wait_for()
        assert pg.locator(".ng-route-difference").count() == 0
    finally:
        pg.close()
    print("\nkey press -> new headline, timed in the page (ms): full model "
          + ", ".join(f"{t:.0f}" for t in times[:3]) + f"; meta-model {times[3]:.0f}")


def test_the_page_does_not_scroll_sideways_on_a_1366_x_768_laptop(server, browser_context):
    """At 1366 x 768 the columns wrap instead of running off the right edge: the page is no
    wider than the window, and every control and message stays inside it."""
    pg = browser_context.new_page()
    pg.set_default_timeout(TIMEOUT_MS)
    pg.set_viewport_size({"width": 1366, "height": 768})
    try:
        pg.goto(server)
        pg.locator('.ng-phase-status[data-complete="true"]').wait_for(state="attached")
        pg.locator(".ng-phase canvas").first.wait_for()
        width = pg.evaluate("document.documentElement.scrollWidth")
        inner = pg.evaluate("window.innerWidth")
        assert inner == 1366
        assert width <= inner, f"the page is {width} px wide in a {inner} px window"
        for css in (".ng-y-axis", ".ng-x-axis", ".ng-route", ".ng-sim-status", ".ng-start",
                    ".ng-phase"):
            box = pg.locator(css).first.bounding_box()
            assert box is not None and box["x"] >= 0 and box["x"] + box["width"] <= inner, \
                (css, box)
        _shot(pg, "laptop-1366x768")
    finally:
        pg.close()
