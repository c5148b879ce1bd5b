"""Benchmark of uncertainty propagation, sensitivity and calibration: one command, ratios
against baselines measured in the same run.

    python benchmarks/bench_uq.py            # 2000 samples, Sobol' N = 512
    python benchmarks/bench_uq.py --quick    # 400 samples, N = 128

It reports

* whole-neurite outputs of a Table I sample through the vectorised map of
  :mod:`neurogel.uq.groups` against the baseline of one pint map per point
  (:func:`neurogel.uq.model.evaluate_point`), and their largest difference;
* the same sample run through the sweep engine and store (:func:`neurogel.uq.execute.evaluate`,
  one vectorised call per block; store in memory and on disk) against the
  baseline of the former chunked runner (the same vectorised calls, datasets concatenated in
  memory, no store), one process each, as ratios; the best of three runs of each;
* Sobol' indices over the five Table I ranges: wall time for ``N (d + 2)`` evaluations;
* least-squares fit and MCMC posterior of two parameters on synthetic towing data: wall time
  and model evaluations per second.

The load average before and after is printed: the machine may be shared.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import platform
import tempfile
import time
from pathlib import Path

import numpy as np
import xarray as xr

from neurogel.results import STATE_NAMES, provenance
from neurogel.uq.calibrate import CalibrationProblem, fit, posterior
from neurogel.uq.execute import evaluate
from neurogel.uq.forward import predict
from neurogel.uq.model import OUTPUTS, evaluate_point, evaluate_sample
from neurogel.uq.observations import Observations
from neurogel.uq.sensitivity import sobol_indices
from neurogel.uq.space import ParameterSpace

#: The route of these measurements: the meta-model, asked for by name (their baselines are
#: its closed forms; the full model, the default, is timed by bench_uq_route.py).
ROUTE = "metamodel"


def _timed(func, *args, **kwargs):  # type: ignore[no-untyped-def]
    t0 = time.perf_counter()
    out = func(*args, **kwargs)
    return time.perf_counter() - t0, out


def bench_map(space: ParameterSpace, n: int) -> None:
    X = space.sample(n, seed=1)
    n_base = max(n // 10, 20)
    evaluate_sample(space, X, ROUTE)  # the modules of every branch loaded before timing
    t_base, rows = _timed(lambda: [evaluate_point(space.point(x), ROUTE) for x in X[:n_base]])
    t_fast, out = _timed(evaluate_sample, space, X, ROUTE)
    diff = max(np.nanmax(np.abs(out[k][:n_base] - np.array([r[k] for r in rows]))
                         / np.maximum(np.abs(out[k][:n_base]), 1e-300)) for k in OUTPUTS)
    per_base, per_fast = t_base / n_base, t_fast / n
    print(f"outputs per point: pint map {per_base * 1e3:.3f} ms, vectorised map "
          f"{per_fast * 1e3:.3f} ms; speed-up {per_base / per_fast:.1f}x "
          f"(largest relative difference {diff:.1e})")


def chunked_baseline(space: ParameterSpace, X: np.ndarray, chunk_size: int = 256
                     ) -> xr.Dataset:
    """The former chunked runner without a store, in this process (the baseline): the
    sample's fingerprint, one vectorised evaluation and one dataset per chunk, concatenated."""
    digest = hashlib.sha256(json.dumps(space.to_dict(), sort_keys=True).encode())
    digest.update(np.ascontiguousarray(X, dtype=np.float64).tobytes())
    parts = []
    for start in range(0, X.shape[0], chunk_size):
        Xc = X[start:start + chunk_size]
        out = evaluate_sample(space, Xc, ROUTE)
        data = {r.name: ("sample", Xc[:, j], {"units": r.unit, "role": "input",
                                              "distribution": r.distribution})
                for j, r in enumerate(space.ranges)}
        data.update({k: ("sample", v.astype(np.int8) if k == "state" else v,
                         dict(OUTPUTS[k], flag_values=list(range(len(STATE_NAMES))))
                         if k == "state" else OUTPUTS[k]) for k, v in out.items()})
        parts.append(xr.Dataset(data, coords={"sample": np.arange(start, start + len(Xc))}))
    ds = xr.concat(parts, dim="sample")
    ds.attrs.update(provenance(route=ROUTE, fingerprint=digest.hexdigest()))
    return ds


def _best(repeats: int, func, *args, **kwargs):  # type: ignore[no-untyped-def]
    runs = [_timed(func, *args, **kwargs) for _ in range(repeats)]
    return min(t for t, _ in runs), runs[-1][1]


def bench_executors(space: ParameterSpace, n: int) -> None:
    X = space.sample(n, seed=2)
    t_base, a = _best(3, chunked_baseline, space, X)
    t_sweep, b = _best(3, evaluate, space, X, ROUTE, workers=1)
    with tempfile.TemporaryDirectory() as tmp:
        stores = iter(Path(tmp) / f"s{k}.zarr" for k in range(3))
        t_store, _ = _best(3, lambda: evaluate(space, X, ROUTE, workers=1, store=next(stores)))
    same = all(np.array_equal(a[k].values, b[k].values, equal_nan=True) for k in OUTPUTS)
    print(f"{n} samples, 1 process, best of 3: former chunked runner (baseline, no store) "
          f"{t_base:.3f} s; sweep engine, store in memory {t_sweep:.3f} s "
          f"(ratio {t_sweep / t_base:.2f}), given store {t_store:.3f} s "
          f"(ratio {t_store / t_base:.2f}); outputs identical: {same}")


def bench_sobol(space: ParameterSpace, N: int) -> None:
    t, ds = _timed(sobol_indices, space, N, seed=1, route=ROUTE, workers=1)
    print(f"Sobol' N = {N} ({ds.attrs['n_evaluations']} runs, sweep engine, 1 process): "
          f"{t:.2f} s")


def bench_calibration(steps: int) -> None:
    space = ParameterSpace.from_specs(["chi_cbar=10Pa:100Pa", "sigma_mu=-30Pa:30Pa"])
    rows = [("velocity", f, 0.0, 1.0) for f in np.linspace(20.0, 60.0, 6)]
    rows += [("length", f, 0.0, 1.0) for f in np.linspace(-2.0, 2.0, 5)]
    template = Observations.from_rows(rows)
    exact = predict(space, np.array([60.0, -3.0]), template, ROUTE)
    sigma = np.where(np.array(template.observable) == "velocity", 0.5, 0.05 * exact)
    noisy = exact + sigma * np.random.default_rng(0).standard_normal(template.size)
    problem = CalibrationProblem(space, Observations(template.observable, template.force_pN,
                                                     noisy, sigma, True), ROUTE)
    t_fit, best = _timed(fit, problem)
    print(f"least squares (2 parameters, 11 observations): {t_fit:.2f} s, {best.nfev} "
          f"evaluations after the scan")
    t_post, post = _timed(posterior, problem, best, n_steps=steps, burn=steps // 4, seed=0)
    n_eval = int(post.attrs["n_walkers"]) * steps
    print(f"MCMC {post.attrs['n_walkers']} walkers x {steps} steps: {t_post:.2f} s, "
          f"{n_eval / t_post:.0f} posterior evaluations/s; posterior std / Jacobian std = "
          f"{np.round(post['std'].values / best.std, 3).tolist()}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="reduced sizes")
    args = ap.parse_args()
    n, N, steps = (400, 128, 200) if args.quick else (2000, 512, 1000)
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores; "
          f"load average before: {os.getloadavg()}")
    space = ParameterSpace.table_i()
    bench_map(space, n)
    bench_executors(space, n)
    bench_sobol(space, N)
    bench_calibration(steps)
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
