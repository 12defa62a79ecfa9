"""Recover through Python against the same call in C++, on the SOFAST-like
13.5 MP 34-frame phase capture that bench_recover makes (run
`build/bench/bench_recover --benchmark_filter=RecoverPhase` once first):

    PYTHONPATH=build/python python3 bench/bench_python.py [ROUNDS]

Each round times, in this order, in one process: `mesoscan.recover(capture)`
with its `normals` view (what a Python user calls), and RecoverCapture timed
inside C++ (`_recover_cpp_ms`, no Python between the clock reads). Prints
the median and the minimum of each and their ratios; with --subprocess also
bench_recover's own BM_RecoverPhaseCapture in a separate process.
"""
import json
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import mesoscan

capture = pathlib.Path(tempfile.gettempdir()) / "mesoscan_bench_recover_phase"
bench = pathlib.Path(__file__).resolve().parents[1] / "build/bench/bench_recover"
if not (capture / "manifest.json").exists():
    raise SystemExit(f"{capture} missing: run {bench} first")
args = [a for a in sys.argv[1:] if not a.startswith("--")]
rounds = int(args[0]) if args else 5


def cpp_subprocess_ms():
    out = subprocess.run(
        [str(bench), "--benchmark_filter=BM_RecoverPhaseCapture",
         "--benchmark_min_time=0", "--benchmark_format=json"],
        check=True, capture_output=True, text=True).stdout
    return json.loads(out)["benchmarks"][0]["real_time"]


options = mesoscan.RecoverOptions()
mesoscan.recover(capture)  # warm the page cache and the thread pool
python, cpp, separate = [], [], []
for _ in range(rounds):
    start = time.perf_counter()
    r = mesoscan.recover(capture)
    n = r.normals  # the view: no copy
    python.append(1000 * (time.perf_counter() - start))
    assert n.base is not None and not n.flags.owndata
    del r, n
    cpp.append(mesoscan._mesoscan._recover_cpp_ms(capture, options))
    if "--subprocess" in sys.argv:
        separate.append(cpp_subprocess_ms())
for name, f in (("median", statistics.median), ("min", min)):
    p, c = f(python), f(cpp)
    line = f"{name}: python {p:.0f} ms, C++ {c:.0f} ms, ratio {p / c:.3f}"
    if separate:
        line += f"; C++ in its own process {f(separate):.0f} ms"
    print(line)
