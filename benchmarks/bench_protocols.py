"""Benchmark of protocol runs and of fits to traces: one command, ratios against baselines
measured in the same run.

    python benchmarks/bench_protocols.py            # 200 cells, 7 repeats, fit on 32 cells
    python benchmarks/bench_protocols.py --quick    # 3 repeats, fit on 16 cells

It reports (medians of repeated calls, after one warm-up call that compiles)

* a 24 h protocol with 5 events (blebbistatin on and off, nocodazole on and off, a
  contractility change) at Table I values and 200 cells, against the baseline of one plain
  24 h run of the same neurite by :func:`neurogel.axoplasm.simulate` (no events);
* the same protocol with its changes as 1 h ramps (16 sub-steps each);
* a least-squares fit of 2 parameters to 2 synthetic traces (control and blebbistatin,
  7 lengths each): wall time, evaluations, time per evaluation, serially and with 2 worker
  processes.

The load averages (1, 5, 15 min) before and after are printed: the machine may be shared.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from collections.abc import Callable

import numpy as np

from neurogel.axoplasm import SolverOptions, simulate
from neurogel.neurite.dynamics import neurite_problem
from neurogel.neurite.protocol_run import run_protocol
from neurogel.neurite.protocols import Event, Protocol
from neurogel.parameters import Dimensionless
from neurogel.physical import PhysicalParameters
from neurogel.uq.calibrate import fit
from neurogel.uq.space import ParameterSpace, Range
from neurogel.uq.traces import Trace, TraceCalibration


def _median(func: Callable[[], object], repeat: int) -> tuple[float, object]:
    out = func()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = func()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def _events(over: str | None) -> list[Event]:
    return [Event.drug("blebbistatin", 1.0, at="2 h", over=over),
            Event.drug("blebbistatin", 0.0, at="5 h", over=over),
            Event.drug("nocodazole", 0.5, at="8 h", over=over),
            Event.drug("nocodazole", 0.0, at="12 h", over=over),
            Event.parameter("chi_cbar", "60 Pa", at="16 h", over=over)]


def protocols(repeat: int) -> None:
    base = PhysicalParameters()
    options = SolverOptions(n_cells=200)
    steps = Protocol("24 h", _events(None), base=base)
    ramps = Protocol("24 h", _events("1 h"), base=base)
    scales = base.scales
    hours = scales.time.to("h").magnitude
    first = steps.segments()[0]
    l0 = run_protocol(steps, options, n_saves=2).runs[0].problem.l0

    def plain() -> object:
        prob = neurite_problem(first.params, l0, 24.0 / hours)
        return simulate(prob, SolverOptions(n_cells=200, decide=False), n_saves=49)

    t_plain, res_plain = _median(plain, repeat)
    t_steps, res_steps = _median(lambda: run_protocol(steps, options, save_every="0.5 h"),
                                 repeat)
    t_ramps, res_ramps = _median(lambda: run_protocol(ramps, options, save_every="0.5 h"),
                                 repeat)
    print(f"plain 24 h run, 200 cells: {t_plain * 1e3:.1f} ms, "
          f"{res_plain.stats['steps']} steps")
    print(f"24 h protocol, 5 steps: {t_steps * 1e3:.1f} ms ({t_steps / t_plain:.2f}x plain), "
          f"{len(steps.segments())} segments, {res_steps.steps} steps")
    print(f"24 h protocol, 5 ramps of 1 h (16 sub-steps): {t_ramps * 1e3:.1f} ms "
          f"({t_ramps / t_plain:.2f}x plain), {len(ramps.segments())} segments, "
          f"{res_ramps.steps} steps")


def fits(n_cells: int) -> None:
    base = PhysicalParameters.from_dimensionless(Dimensionless(eps=0.2, Qmu=0.03, Qc=0.3))
    prots = {"control": Protocol("6 h", base=base),
             "blebbistatin": Protocol("6 h", [Event.drug("blebbistatin", 1.0, at="1 h")],
                                      base=base)}
    space = ParameterSpace((Range("chi_cbar", "40 Pa", "150 Pa"),
                            Range("sigma_mu", "3 Pa", "15 Pa")), base=base)
    options = SolverOptions(n_cells=n_cells, rtol=1e-8, atol=1e-10)
    run = {"start": "fresh", "l0": "2 um"}
    times = np.linspace(0.0, 6.0, 7)
    blank = {n: Trace(n, times, np.ones_like(times), np.full(7, 0.02)) for n in prots}
    truth = np.array([90.0, 9.0])
    clean = TraceCalibration(space, blank, prots, options, run).curves(
        truth, {n: times for n in prots})
    rng = np.random.default_rng(0)
    traces = {n: Trace(n, times, np.abs(clean[n] + 0.02 * rng.standard_normal(7)),
                       np.full(7, 0.02)) for n in prots}
    for workers in (1, 2):
        cal = TraceCalibration(space, traces, prots, options, run, workers=workers)
        t0 = time.perf_counter()
        res = fit(cal, x0=np.array([70.0, 11.0]), diff_step=1e-3)
        wall = time.perf_counter() - t0
        print(f"fit of 2 parameters to 2 traces ({n_cells} cells), {workers} worker(s): "
              f"{wall:.2f} s, {res.nfev} evaluations ({wall / res.nfev * 1e3:.0f} ms each, "
              f"2 protocol runs per evaluation); chi_cbar {res.value('chi_cbar'):.2f} +/- "
              f"{res.stddev('chi_cbar'):.2f} Pa (truth 90)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="3 repeats, fit on 16 cells")
    quick = parser.parse_args().quick
    print(f"load average before: {os.getloadavg()}")
    protocols(3 if quick else 7)
    fits(16 if quick else 32)
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
