"""Overhead of a Python `epicyclic.run` over the Rust call it wraps.

Run side by side with the Rust baseline (criterion's `default_lsc_exact_periodic` times
`PeriodicRun::new(&spec)` on the same `paper` model):

    cargo bench -p epicyclic --bench periodic -- default_lsc_exact_periodic
    python crates/epicyclic-py/bench/run_overhead.py

Prints the median of `repeat` timings of `number` calls each (ms per call) for: the whole Python
call (`epicyclic.run(model)`), the native call alone (model TOML parse + the Rust run + summary
JSON + numpy arrays) and the parts around the Rust run (TOML parse of the model text, the wrapper
work: json.loads of the summary and the result classes).
"""

import json
import statistics
import timeit

import epicyclic
from epicyclic import _native
from epicyclic._results import RunResult

model = epicyclic.Model.preset("paper")
text = model.to_toml()
raw = _native.run(text, "paper")


def median_ms(stmt, number=200, repeat=7):
    times = timeit.repeat(stmt, number=number, repeat=repeat)
    return 1e3 * statistics.median(times) / number


rows = {
    "epicyclic.run(model)": median_ms(lambda: epicyclic.run(model)),
    "_native.run(text) (Rust run + conversion)": median_ms(lambda: _native.run(text, "paper")),
    "_native.parse_toml(text) (model text → spec)": median_ms(lambda: _native.parse_toml(text)),
    "RunResult._from (json.loads + classes)": median_ms(lambda: RunResult._from(raw)),
}
for name, ms in rows.items():
    print(f"{ms:8.4f} ms  {name}")
print(json.dumps({k: round(v, 5) for k, v in rows.items()}))
