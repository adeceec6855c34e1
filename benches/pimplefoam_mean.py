#!/usr/bin/env python3
"""portdamp's time-averaged answer of a steady inflow against pimpleFoam's time mean on the same
mesh and time step, one core each (issue 33; not part of CI).

`portdamp solve` gives the time mean with its 95 % interval and the time step it took. The same
case goes through `portdamp export-openfoam` and simpleFoam for --start iterations (simpleFoam's
kOmegaSST is within 0.5 % of its answer there on the seed sudden port), then pimpleFoam from that
state for --steps steps of portdamp's time step: backward differencing, --outer PIMPLE outer
correctors (U relaxed 0.9 before the last, as portdamp's), one pressure corrector,
turbOnFinalIterOnly. Its dp_total and F_z per step (the same plane and force formulas as
openfoam_compare.py) are averaged over the steps after --discard, with the half-width of 10 batch
means (Student's t, 9 degrees of freedom).

Usage: python3 benches/pimplefoam_mean.py --case /tmp/sst-seed-sudden.toml [--velocity 0.05]
       [--start 500] [--steps 300] [--discard 100] [--outer 3] [--dt-scale 1] [--work DIR]
Needs: cargo build --release; Debian's openfoam (v1912) with /usr/share/openfoam/etc/bashrc.
"""
import argparse, json, math, os, re, subprocess, time

import foam

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.environ.get("PORTDAMP_BIN", os.path.join(ROOT, "target", "release", "portdamp"))
WEDGE_TO_FULL = 360.0 / 5.0
RHO = 1000.0
T_975_9 = 2.262


def replace(path, pattern, text):
    s = open(path).read()
    s, n = re.subn(pattern, text, s, count=1, flags=re.S)
    assert n == 1, f"{pattern} not in {path}"
    open(path, "w").write(s)


def to_pimple(out, start, dt, steps, outer):
    """The exported simpleFoam case, continued from time `start` as a pimpleFoam run."""
    sysdir = os.path.join(out, "system")
    cd = os.path.join(sysdir, "controlDict")
    replace(cd, r"application\s+simpleFoam;", "application     pimpleFoam;")
    replace(cd, r"startFrom\s+startTime;", "startFrom       latestTime;")
    replace(cd, r"endTime\s+\S+;", f"endTime         {start + steps * dt:.10g};")
    replace(cd, r"deltaT\s+\S+;", f"deltaT          {dt:.10g};")
    replace(cd, r"writeInterval\s+\d+;\npurgeWrite", f"writeInterval   {steps};\npurgeWrite")
    replace(os.path.join(sysdir, "fvSchemes"), r"default\s+steadyState;", "default         backward;")
    fv = os.path.join(sysdir, "fvSolution")
    replace(fv, r"SIMPLE\s*\{.*?\}\s*relaxationFactors\s*\{.*?\}\s*\}",
            "PIMPLE\n{\n    nOuterCorrectors " + str(outer) + ";\n    nCorrectors     1;\n"
            "    nNonOrthogonalCorrectors 0;\n    consistent      yes;\n    momentumPredictor yes;\n"
            "    turbOnFinalIterOnly true;\n    pRefCell        0;\n    pRefValue       0;\n}\n\n"
            "relaxationFactors\n{\n    equations\n    {\n        U               0.9;\n"
            "        UFinal          1;\n        \"(k|omega|epsilon)\" 1;\n"
            "        \"(k|omega|epsilon)Final\" 1;\n    }\n}")


def per_step(out):
    """dp_total (Pa) and F_z (N, full circle) of every pimpleFoam step."""
    rows = []
    for st in foam.steps(out, "pimpleFoam"):
        a = re.search(r"weightedAverage\(inlet\) of total\(p\) = (\S+)", st)
        b = re.search(r"weightedAverage\(outlet\) of total\(p\) = (\S+)", st)
        ki = re.search(r"weightedAverage\(inlet\) of k = (\S+)", st)
        ko = re.search(r"weightedAverage\(outlet\) of k = (\S+)", st)
        f = re.search(r"Sum of forces\s+Total\s+: \((\S+) (\S+) (\S+)\)", st)
        if a and b and ki and ko and f:
            p0i = float(a.group(1)) - 2.0 / 3.0 * float(ki.group(1))
            p0o = float(b.group(1)) - 2.0 / 3.0 * float(ko.group(1))
            rows.append(((p0i - p0o) * RHO, float(f.group(3)) * WEDGE_TO_FULL))
    return rows


def mean_interval(x):
    """Mean and 95 % half-width from 10 batch means."""
    b = len(x) // 10
    means = [sum(x[i * b:(i + 1) * b]) / b for i in range(10)]
    m = sum(means) / 10
    s2 = sum((v - m) ** 2 for v in means) / 9
    return m, T_975_9 * math.sqrt(s2 / 10)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--case", required=True)
    ap.add_argument("--velocity", type=float, default=0.05)
    ap.add_argument("--start", type=int, default=500)
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--discard", type=int, default=100)
    ap.add_argument("--outer", type=int, default=3)
    ap.add_argument("--dt-scale", type=float, default=1.0,
                    help="pimpleFoam's step as a multiple of portdamp's (its dt sensitivity)")
    ap.add_argument("--work", default="/tmp/pimple-mean")
    a = ap.parse_args()
    pd_out = os.path.join(a.work, "portdamp")
    t = time.time()
    subprocess.run([BIN, "solve", a.case, "--velocity", str(a.velocity), "--quiet", "--force", "--out", pd_out],
                   check=True, env={**os.environ, "RAYON_NUM_THREADS": "1"}, stderr=subprocess.DEVNULL)
    pd_wall = time.time() - t
    s = json.load(open(os.path.join(pd_out, "summary.json")))
    ta = s["time_average"]
    if ta is None:
        raise SystemExit(f"portdamp answered {s['convergence']} without the time loop: nothing to compare")
    of_out = os.path.join(a.work, "openfoam")
    subprocess.run([BIN, "export-openfoam", a.case, "--velocity", str(a.velocity), "--out", of_out,
                    "--iterations", str(a.start)], check=True, stdout=subprocess.DEVNULL)
    simple_wall = foam.run(of_out, "simpleFoam")
    to_pimple(of_out, a.start, a.dt_scale * ta["dt_s"], a.steps, a.outer)
    pimple_wall = foam.run(of_out, "pimpleFoam")
    rows = per_step(of_out)[a.discard:]
    dp, dp_hw = mean_interval([r[0] for r in rows])
    fz, fz_hw = mean_interval([r[1] for r in rows])
    pd_dp, pd_fz = ta["dp_total_interval"], ta["force_z_interval"]
    print(f"portdamp: {s['iterations']} iterations ({ta['time_steps']} steps of {ta['dt_s']:.4e} s), "
          f"{pd_wall:.2f} s; simpleFoam {a.start} iterations {simple_wall:.1f} s, "
          f"pimpleFoam {len(rows) + a.discard} steps x {a.outer} outer {pimple_wall:.1f} s")
    print("| quantity | portdamp mean +- 95 % | pimpleFoam mean +- 95 % | diff |")
    print("|---|---|---|---|")
    for name, p, o, hw in [("dp_total [Pa]", pd_dp, dp, dp_hw), ("F_z [N]", pd_fz, fz, fz_hw)]:
        print(f"| {name} | {p['mean']:.2f} +- {p['half_width_95']:.2f} | {o:.2f} +- {hw:.2f} "
              f"| {100 * (p['mean'] / o - 1):+.3f} % |")


if __name__ == "__main__":
    main()
