"""Fitting Table I parameters to time-lapse length traces, each under its own protocol.

The data, examples/data/synthetic_traces.csv, are SYNTHETIC: three traces (a control, a
blebbistatin wash-in / wash-out and a nocodazole wash-in / wash-out, the protocols of
examples/data/*.toml) computed by this package at chi_cbar = 90 Pa and sigma_mu = 7 Pa
(with E_tau = 5000 Pa s), plus Gaussian noise of 0.05 um; ``--generate`` writes them again.
They are not measurements.  The fit recovers chi_cbar and sigma_mu with their standard
deviations by least squares (:func:`neurogel.uq.calibrate.fit`); without ``--quick`` an
emcee posterior gives the band of the figure.

Run:  python examples/fit_traces.py [--quick] [--out FOLDER] [--generate] [--workers N]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from neurogel.axoplasm import SolverOptions
from neurogel.neurite.protocol_file import read_protocol
from neurogel.uq.calibrate import fit, posterior
from neurogel.uq.space import ParameterSpace, Range
from neurogel.uq.trace_plot import plot_trace_fit
from neurogel.uq.traces import Trace, TraceCalibration, read_traces, trace_curves

DATA = Path(__file__).resolve().parent / "data"
TRACES = ("control", "blebbistatin", "nocodazole")
TRUTH = np.array([90.0, 7.0])          # chi_cbar (Pa), sigma_mu (Pa) of the synthetic data
RUN = {"start": "fresh", "l0": "3 um"}  # every trace starts from a 3 um neurite, rho = 1
NOISE_UM = 0.05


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
    parser.add_argument("--workers", type=int, default=1, help="processes for the traces")
    args = parser.parse_args()
    if args.generate:
        generate()
    else:
        main(args.quick, args.out, args.workers)
