"""Recover through Python against the same call in C++, in one run, on the
SOFAST-like 13.5 MP 34-frame phase capture that bench_recover makes (run
`build/bench/bench_recover --benchmark_filter=RecoverPhase` once first):

    PYTHONPATH=build/python python3 bench/bench_python.py

Prints the median of 3 calls of each and their ratio. The C++ side is the
same RecoverCapture, timed by bench_recover's own benchmark in a subprocess
between the Python calls.
"""
import json
import pathlib
import statistics
import subprocess
import tempfile
import time

import numpy as np

import mesoscan

capture = pathlib.Path(tempfile.gettempdir()) / "mesoscan_bench_recover_phase"
bench = pathlib.Path(__file__).resolve().parents[1] / "build/bench/bench_recover"
if not (capture / "manifest.json").exists():
    raise SystemExit(f"{capture} missing: run {bench} first")


def cpp_ms():
    out = subprocess.run(
        [str(bench), "--benchmark_filter=BM_RecoverPhaseCapture",
         "--benchmark_min_time=0", "--benchmark_format=json"],
        check=True, capture_output=True, text=True).stdout
    return json.loads(out)["benchmarks"][0]["real_time"]


python, cpp = [], []
for _ in range(3):
    start = time.perf_counter()
    r = mesoscan.recover(capture)
    n = r.normals  # the view: no copy
    python.append(1000 * (time.perf_counter() - start))
    assert n.base is not None and not n.flags.owndata
    cpp.append(cpp_ms())
p, c = statistics.median(python), statistics.median(cpp)
print(f"python {p:.0f} ms, C++ {c:.0f} ms, ratio {p / c:.3f}")
