"""Overhead of a Python `epicyclic.run` over the Rust call it wraps.

    python crates/epicyclic-py/bench/run_overhead.py

The baseline runs side by side, in the same calls: every result carries `wall_time_s`, the time
of the library's `PeriodicRun::with_options` alone, measured around it in Rust (criterion's
`cargo bench -p epicyclic --bench periodic -- default_lsc_exact_periodic` times the same call).
Prints medians over 2000 calls (ms per call) of: the whole Python call (`epicyclic.run`), the
Rust run inside it, their difference (the overhead: model text parse, summary JSON, numpy arrays,
json.loads, result classes), and the parts measured alone.
"""

import json
import statistics
import time

import epicyclic
from epicyclic import _native
from epicyclic._results import RunResult

model = epicyclic.Model.preset("paper")
text = model.to_toml()
raw = _native.run(text, "paper")


def median_ms(stmt, calls=2000):
    """Median wall time of one call [ms] (medians resist the load spikes of a shared machine)."""
    times = []
    for _ in range(calls):
        t0 = time.perf_counter()
        stmt()
        times.append(time.perf_counter() - t0)
    return 1e3 * statistics.median(times)


CALLS = 2000
total, rust = [], []
for _ in range(CALLS):
    t0 = time.perf_counter()
    r = epicyclic.run(model)
    total.append(time.perf_counter() - t0)
    rust.append(r.wall_time_s)
overhead = [t - r for t, r in zip(total, rust)]
rows = {
    "epicyclic.run(model)": 1e3 * statistics.median(total),
    "  of which the Rust run (PeriodicRun::with_options)": 1e3 * statistics.median(rust),
    "  overhead (per call, median of the differences)": 1e3 * statistics.median(overhead),
    "_native.run(text) (Rust run + conversion)": median_ms(lambda: _native.run(text, "paper")),
    "_native.parse_toml(text) (model text → spec)": median_ms(lambda: _native.parse_toml(text)),
    "RunResult._from (json.loads + classes)": median_ms(lambda: RunResult._from(raw)),
}
for name, ms in rows.items():
    print(f"{ms:8.4f} ms  {name}")
print(f"overhead / Rust run = {statistics.median(overhead) / statistics.median(rust):.3f}")
print(json.dumps({k.strip(): round(v, 5) for k, v in rows.items()}))
