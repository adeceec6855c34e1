#!/usr/bin/env python3
"""Deterministic cost of a SIMPLE iteration per cell, by mesh size (issue 5, not part of CI).

Wall times on a shared VM vary by 10-40 % between identical runs, which hides the few per cent a
memory-traffic change is worth. Cachegrind counts instead of timing: it runs the seed sudden port
of `cargo bench --bench solver_scaling` (k-epsilon, 0.05 m/s, one core) for 5 and for 15 outer
iterations at each mesh and differences the two, so set-up cancels and what is left is ten
iterations. Printed per cell and outer iteration:

- instructions executed (the algorithm's work: flat or falling if it is O(n) per iteration);
- 64-byte lines missing a 48 KiB L1 data cache (12-way, this machine's);
- lines missing a 2 MiB last level (16-way), which stands for this machine's L2: the traffic that
  has to come from L3 or memory, the part of an iteration's cost that grows with the mesh.

Then the functions with the most beyond-L2 traffic at the largest mesh, every size side by side.
Run: `python3 benches/cache_model.py [--radial 28 56 80 120] [--top 25]` (about 10 minutes for the
four meshes; two cachegrind runs at a time). Needs valgrind (cachegrind, cg_diff, cg_annotate).
"""

import argparse
import collections
import json
import os
import re
import subprocess
import tempfile
from concurrent.futures import ThreadPoolExecutor

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CACHES = ["--cache-sim=yes", "--I1=32768,8,64", "--D1=49152,12,64", "--LL=2097152,16,64"]
SHORT, LONG = 5, 15


def bench_binary():
    """Builds the solver_scaling bench and returns its executable."""
    out = subprocess.run(
        ["cargo", "bench", "--bench", "solver_scaling", "--no-run", "--message-format=json"],
        cwd=REPO, capture_output=True, text=True, check=True).stdout
    for line in out.splitlines():
        msg = json.loads(line)
        if msg.get("reason") == "compiler-artifact" and msg.get("executable") \
                and msg["target"]["name"] == "solver_scaling":
            return msg["executable"]
    raise SystemExit("cargo built no solver_scaling executable")


def run(exe, radial, iterations, workdir):
    """One cachegrind run; returns (cells, path of its output)."""
    path = os.path.join(workdir, f"cg-{radial}-{iterations}.out")
    res = subprocess.run(
        ["valgrind", "--tool=cachegrind", *CACHES, f"--cachegrind-out-file={path}", exe,
         "--radial", str(radial), "--iterations", str(iterations)],
        capture_output=True, text=True, env={**os.environ, "RAYON_NUM_THREADS": "1"})
    if res.returncode != 0 or not res.stdout.split():
        raise SystemExit(f"cachegrind run --radial {radial} failed:\n{res.stderr[-2000:]}")
    fields = res.stdout.split()
    if int(fields[1]) != iterations:
        raise SystemExit(f"--radial {radial}: {fields[1]} iterations, asked for {iterations}")
    return int(fields[0]), path


def per_function(diff_path):
    """{function: [Ir, D1 misses, LL misses]} over the differenced run, and the totals."""
    out = subprocess.run(
        ["cg_annotate", "--auto=no", "--threshold=0", "--show-percs=no",
         "--show=Ir,D1mr,D1mw,DLmr,DLmw", diff_path],
        capture_output=True, text=True, check=True).stdout
    funcs = collections.defaultdict(lambda: [0, 0, 0])
    totals = None
    for line in out.splitlines():
        # Counts of a differenced run can be negative (a function that ran less).
        m = re.match(r"\s*((?:-?[0-9,]+\s+){5})(.+)$", line)
        if not m:
            continue
        ir, d1r, d1w, llr, llw = (int(x.replace(",", "")) for x in m.group(1).split())
        name = m.group(2).strip()
        if name == "PROGRAM TOTALS":
            totals = [ir, d1r + d1w, llr + llw]
            continue
        # "file:function"; the same function appears once per source file it inlines.
        func = name.split(":", 1)[1] if ":" in name else name
        for k, v in enumerate([ir, d1r + d1w, llr + llw]):
            funcs[func][k] += v
    if totals is None:
        raise SystemExit(f"cg_annotate printed no PROGRAM TOTALS for {diff_path}")
    return funcs, totals


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--radial", type=int, nargs="+", default=[28, 56, 80, 120])
    ap.add_argument("--top", type=int, default=25)
    args = ap.parse_args()
    exe = bench_binary()
    with tempfile.TemporaryDirectory() as work:
        jobs = [(r, it) for r in args.radial for it in (SHORT, LONG)]
        with ThreadPoolExecutor(max_workers=2) as pool:
            done = dict(zip(jobs, pool.map(lambda j: run(exe, j[0], j[1], work), jobs)))
        sizes = []
        for r in args.radial:
            (cells, short), (cells_long, long) = done[(r, SHORT)], done[(r, LONG)]
            if cells != cells_long:
                raise SystemExit(f"--radial {r}: {cells} and {cells_long} cells")
            diff = os.path.join(work, f"diff-{r}.out")
            with open(diff, "w") as f:
                subprocess.run(["cg_diff", short, long], stdout=f, check=True)
            funcs, totals = per_function(diff)
            scale = 1.0 / (cells * (LONG - SHORT))
            sizes.append((r, cells, {k: [x * scale for x in v] for k, v in funcs.items()},
                          [x * scale for x in totals]))
    sizes.sort(key=lambda s: s[1])
    print("Per cell and outer iteration (cachegrind, the difference of 15 and 5 iterations):")
    print(f"{'radial':>6} {'cells':>8} {'instructions':>13} {'L1d-miss lines':>15} "
          f"{'beyond-L2 lines':>16} {'beyond-L2 kB':>13}")
    for r, cells, _, t in sizes:
        print(f"{r:>6} {cells:>8} {t[0]:>13.0f} {t[1]:>15.1f} {t[2]:>16.1f} {t[2]*64/1000:>13.2f}")
    largest = sizes[-1][2]
    print(f"\nBeyond-L2 lines per cell and iteration by function (top {args.top} at the largest "
          "mesh; columns: radial " + " ".join(str(s[0]) for s in sizes) + "):")
    for func in sorted(largest, key=lambda k: -largest[k][2])[:args.top]:
        row = " ".join(f"{s[2].get(func, [0, 0, 0])[2]:7.1f}" for s in sizes)
        print(f"{row}  {func[:90]}")


if __name__ == "__main__":
    main()
