"""Fitting Table I parameters to time-lapse length traces, each under its own protocol.

The data, examples/data/synthetic_traces.csv, are SYNTHETIC: three traces (a control, a
blebbistatin wash-in / wash-out and a nocodazole wash-in / wash-out, the protocols of
examples/data/*.toml) computed by this package at chi_cbar = 90 Pa and sigma_mu = 7 Pa
(with E_tau = 5000 Pa s), plus Gaussian noise of 0.05 um; ``--generate`` writes them again.
They are not measurements.  The fit recovers chi_cbar and sigma_mu with their standard
deviations by least squares (:func:`neurogel.uq.calibrate.fit`); without ``--quick`` an
emcee posterior gives the band of the figure.

examples/data/lab_traces.csv holds SYNTHETIC data in the form labs keep them (wide: a
``time_min`` column, one column per neurite, three control and two blebbistatin neurites,
a few empty and NaN cells), fitted by ``neurogel fit-traces examples/data/lab_traces.csv
--protocols examples/data/lab_protocols.toml --fit sigma_mu=3Pa:15Pa``; ``--generate-lab``
writes it again.

Run:  python examples/fit_traces.py [--quick] [--out FOLDER] [--generate] [--generate-lab]
      [--workers N]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from neurogel.axoplasm import SolverOptions
from neurogel.neurite.protocol_file import read_protocol
from neurogel.uq.calibrate import fit, posterior
from neurogel.uq.protocol_map import read_protocol_map
from neurogel.uq.space import ParameterSpace, Range
from neurogel.uq.trace_data import Trace, read_traces
from neurogel.uq.trace_plot import plot_trace_fit
from neurogel.uq.traces import TraceCalibration, protocols_by_trace, trace_curves

DATA = Path(__file__).resolve().parent / "data"
TRACES = ("control", "blebbistatin", "nocodazole")
TRUTH = np.array([90.0, 7.0])          # chi_cbar (Pa), sigma_mu (Pa) of the synthetic data
RUN = {"start": "fresh", "l0": "3 um"}  # every trace starts from a 3 um neurite, rho = 1
NOISE_UM = 0.05
LAB_CELLS = 16                           # finite volumes of the runs of lab_traces.csv
#: Initial length (um) of each synthetic neurite of lab_traces.csv, by condition.
LAB_L0 = {"control": (2.6, 3.0, 3.4), "blebbistatin": (2.8, 3.2)}
#: Cells of lab_traces.csv left empty ("") or NaN: (column, time in min) -> text.
LAB_GAPS = {("control_2", 90): "", ("control_3", 240): "NaN", ("blebbistatin_1", 300): "",
            ("blebbistatin_2", 30): "NaN", ("blebbistatin_2", 450): ""}


def calibration(traces: dict[str, Trace], n_cells: int, workers: int) -> TraceCalibration:
    protocols = {n: read_protocol(DATA / f"fit_{n}.toml").protocol for n in TRACES}
    space = ParameterSpace((Range("chi_cbar", "50 Pa", "150 Pa"),
                            Range("sigma_mu", "3 Pa", "15 Pa")), base=protocols["control"].base)
    options = SolverOptions(n_cells=n_cells, rtol=1e-8, atol=1e-10)
    return TraceCalibration(space, traces, protocols, options, RUN, workers=workers)


def generate() -> None:
    times = np.arange(0.0, 8.01, 0.5)
    blank = {n: Trace(n, times, np.ones_like(times)) for n in TRACES}
    clean = calibration(blank, 64, 1).curves(TRUTH, {n: times for n in TRACES})
    rng = np.random.default_rng(2016)
    lines = ["# SYNTHETIC data, not measurements: neurogel runs of the protocols fit_*.toml at",
             "# chi_cbar = 90 Pa, sigma_mu = 7 Pa (64 cells) plus Gaussian noise of 0.05 um,",
             "# written by examples/fit_traces.py --generate",
             "trace,time_h,length_um,sigma_um"]
    for n in TRACES:
        noisy = np.abs(clean[n] + NOISE_UM * rng.standard_normal(times.size))
        lines += [f"{n},{t:g},{y:.4f},{NOISE_UM:g}" for t, y in zip(times, noisy, strict=True)]
    (DATA / "synthetic_traces.csv").write_text("\n".join(lines) + "\n")
    print(f"wrote {DATA / 'synthetic_traces.csv'}")


def generate_lab() -> None:
    """Write lab_traces.csv: the neurites of LAB_L0 run at TRUTH, each from a fresh neurite
    of its length, sampled every 30 min, plus noise, with the gaps of LAB_GAPS."""
    minutes = np.arange(0.0, 481.0, 30.0)
    protocols = {c: read_protocol(p).protocol
                 for c, p in read_protocol_map(DATA / "lab_protocols.toml").protocols.items()}
    blank = {f"{c}_{k + 1}": Trace(f"{c}_{k + 1}", minutes / 60.0, np.ones_like(minutes),
                                   condition=c)
             for c, l0s in LAB_L0.items() for k in range(len(l0s))}
    runs = {f"{c}_{k + 1}": {"start": "fresh", "l0": f"{l0} um"}
            for c, l0s in LAB_L0.items() for k, l0 in enumerate(l0s)}
    space = ParameterSpace((Range("chi_cbar", "50 Pa", "150 Pa"),
                            Range("sigma_mu", "3 Pa", "15 Pa")), base=protocols["control"].base)
    cal = TraceCalibration(space, blank, protocols_by_trace(blank, protocols),
                           SolverOptions(n_cells=LAB_CELLS, rtol=1e-8, atol=1e-10), runs=runs)
    clean = cal.curves(TRUTH, {n: minutes / 60.0 for n in blank})
    rng = np.random.default_rng(29)
    noisy = {n: np.abs(y + NOISE_UM * rng.standard_normal(y.size)) for n, y in clean.items()}
    lines = ["# SYNTHETIC data, not measurements: neurite lengths (um) computed by neurogel",
             "# under the protocols of lab_protocols.toml at chi_cbar = 90 Pa, sigma_mu = 7 Pa",
             f"# ({LAB_CELLS} cells), each neurite from a fresh neurite of its own initial",
             f"# length, plus Gaussian noise of {NOISE_UM:g} um; a few cells are empty or NaN",
             "# (gaps).  Written by examples/fit_traces.py --generate-lab",
             ",".join(["time_min", *blank])]
    for i, t in enumerate(minutes):
        cells = [LAB_GAPS.get((n, int(t)), f"{noisy[n][i]:.4f}") for n in blank]
        lines.append(",".join([f"{t:g}", *cells]))
    (DATA / "lab_traces.csv").write_text("\n".join(lines) + "\n")
    print(f"wrote {DATA / 'lab_traces.csv'}")


def main(quick: bool, out: Path | None, workers: int) -> None:
    traces = read_traces(DATA / "synthetic_traces.csv")
    if quick:   # every other time, a coarse mesh
        traces = {n: Trace(n, t.time_h[::2], t.length_um[::2], t.sigma_um[::2])
                  for n, t in traces.items()}
    cal = calibration(traces, 24 if quick else 32, workers)
    print(f"{len(traces)} synthetic traces, {cal.observations.size} lengths; fitting "
          f"{', '.join(cal.space.names)}")
    best = fit(cal, x0=np.array([110.0, 9.0]), diff_step=1e-3)
    print(f"least squares: {best.message} ({best.nfev} evaluations, chi2/dof = "
          f"{best.chi2 / best.dof:.2f})")
    for name, unit, true in zip(cal.space.names, best.units, TRUTH, strict=True):
        lo, hi = best.interval(name)
        print(f"  {name} = {best.value(name):.3f} +/- {best.stddev(name):.3f} {unit} "
              f"(95 % [{lo:.3f}, {hi:.3f}]; synthetic truth {true:g}: "
              f"{'inside' if lo < true < hi else 'OUTSIDE'})")
    samples = None
    if not quick:
        post = posterior(cal, best, n_walkers=8, n_steps=40, burn=10, seed=1)
        q = post["quantile"].values
        for j, name in enumerate(cal.space.names):
            print(f"  posterior {name}: median {q[1, j]:.3f}, 95 % [{q[0, j]:.3f}, "
                  f"{q[2, j]:.3f}]")
        samples = post["samples"].values[::10]
    if out is not None:
        ds = trace_curves(cal, best.values, samples, n_times=33 if quick else 81)
        ds.to_netcdf(out / "trace_fit.nc", engine="h5netcdf")
        plot_trace_fit(ds, "synthetic traces and fitted runs").savefig(
            out / "trace_fit.png", dpi=110)
        print(f"wrote {out / 'trace_fit.nc'} and {out / 'trace_fit.png'}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="half the times, 24 cells, "
                        "no posterior")
    parser.add_argument("--out", type=Path, default=None, help="folder for the figure")
    parser.add_argument("--generate", action="store_true", help="rewrite the synthetic data")
    parser.add_argument("--generate-lab", action="store_true",
                        help="rewrite the synthetic lab file (wide, minutes, gaps)")
    parser.add_argument("--workers", type=int, default=1, help="processes for the traces")
    args = parser.parse_args()
    if args.generate:
        generate()
    elif args.generate_lab:
        generate_lab()
    else:
        main(args.quick, args.out, args.workers)
