#!/usr/bin/env python3
"""portdamp against OpenFOAM simpleFoam on the same mesh, one core each (issue 5; not part of CI).

For each case and velocity: `portdamp solve`, then `portdamp export-openfoam` and `simpleFoam` in the
exported case. Prints dp_total, F_z and c from each, their relative difference, iterations, wall
seconds and the time ratios, as a markdown table.

Time to the answer, the same rule for both codes: the wall time at the first iteration after which
the inlet pressure stays within 0.5 % of its final value (simpleFoam: ExecutionTime from its log and
the areaAverage(inlet) function object; portdamp: history.csv). portdamp's time to its own stop
(all residuals < 1e-6, the integrals' extrapolated remaining change below 1e-3, or settled
integrals) is printed too, as the wall time of the whole `portdamp solve` process (mesh, solve and
the files written), with the ratio of simpleFoam's time to the answer against it.
simpleFoam's p holds 2/3 k; its plane total pressures here subtract the flux-weighted 2/3 k, as
portdamp's do.

Usage: python3 benches/openfoam_compare.py [--iterations 5000] [--velocities 0.01 0.05 0.1]
       [--cases cases/seed-sudden.toml cases/seed-conical.toml] [--work /tmp/of-compare]
       [--repeat 3] [--reuse-openfoam] [--own-velocity]
portdamp's figures are those of the median (by time to the answer) of --repeat identical solves.
Needs: cargo build --release; Debian's openfoam (v1912) with /usr/share/openfoam/etc/bashrc.
"""
import argparse, csv, json, os, re, subprocess, time, tomllib

import foam

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.environ.get("PORTDAMP_BIN", os.path.join(ROOT, "target", "release", "portdamp"))
WEDGE_TO_FULL = 360.0 / 5.0


def settled(values):
    """Index of the first iteration after which `values` stays within 0.5 % of its last value."""
    final, k = values[-1], len(values) - 1
    while k > 0 and abs(values[k - 1] - final) <= 0.005 * abs(final):
        k -= 1
    return k


def portdamp_once(case, v, out):
    t = time.time()
    subprocess.run([BIN, "solve", case, "--velocity", str(v), "--quiet", "--force", "--out", out], check=True,
                   env={**os.environ, "RAYON_NUM_THREADS": "1"})
    wall = time.time() - t
    s = json.load(open(os.path.join(out, "summary.json")))
    rows = list(csv.DictReader(open(os.path.join(out, "history.csv"))))
    k = settled([float(r["inlet_pressure_pa"]) for r in rows])
    s["iterations_to_answer"] = k + 1
    s["seconds_to_answer"] = float(rows[k]["seconds"])
    s["process_seconds"] = wall
    return s, wall


def portdamp(case, v, out, repeat):
    """The run with the median time to the answer of `repeat` identical solves (a shared machine's
    bursts hit a sub-second run far harder than simpleFoam's minute)."""
    runs = sorted((portdamp_once(case, v, out) for _ in range(repeat)),
                  key=lambda r: r[0]["seconds_to_answer"])
    return runs[len(runs) // 2]


def simplefoam(case, v, out, iterations, rho, reuse):
    t = time.time()
    if not (reuse and os.path.exists(os.path.join(out, "log.simpleFoam"))):
        subprocess.run([BIN, "export-openfoam", case, "--velocity", str(v), "--out", out,
                        "--iterations", str(iterations)], check=True, stdout=subprocess.DEVNULL)
        t = time.time()
        foam.run(out, "simpleFoam")
    wall = time.time() - t
    steps = foam.steps(out, "simpleFoam")
    p_in, exec_t, fz = [], [], None
    for st in steps:
        m = re.search(r"areaAverage\(inlet\) of p = (\S+)", st)
        e = re.search(r"ExecutionTime = (\S+) s", st)
        if m and e:
            p_in.append(float(m.group(1)))
            exec_t.append(float(e.group(1)))
        f = re.search(r"Sum of forces\s+Total\s+: \((\S+) (\S+) (\S+)\)", st)
        if f:
            fz = float(f.group(3))
    # simpleFoam's p holds 2/3 k (the momentum equation takes only dev(R)); portdamp's plane
    # pressures subtract it, and so does plane_totals with the mass-weighted k of each plane.
    p0i, p0o = foam.plane_totals(out)
    k = settled(p_in)
    return {"dp_total_pa": (p0i - p0o) * rho, "force_z_n": fz * WEDGE_TO_FULL,
            "iterations_to_answer": k + 1, "seconds_to_answer": exec_t[k],
            "seconds_run": exec_t[-1],
            "iterations_run": len(p_in), "wall_seconds": wall}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--iterations", type=int, default=5000)
    ap.add_argument("--velocities", type=float, nargs="+", default=[0.01, 0.05, 0.1])
    ap.add_argument("--own-velocity", action="store_true",
                    help="solve each case at its own flow.velocity instead of --velocities")
    ap.add_argument("--cases", nargs="+", default=["cases/seed-sudden.toml", "cases/seed-conical.toml"])
    ap.add_argument("--work", default="/tmp/of-compare")
    ap.add_argument("--repeat", type=int, default=3, help="portdamp solves per point (median kept)")
    ap.add_argument("--reuse-openfoam", action="store_true",
                    help="parse an existing log.simpleFoam in the work directory instead of rerunning")
    a = ap.parse_args()
    rows = []
    for case in a.cases:
        own = [tomllib.load(open(os.path.join(ROOT, case), "rb"))["flow"]["velocity"]]
        for v in own if a.own_velocity else a.velocities:
            tag = f"{os.path.basename(case)[:-5]}-{v}"
            s, pd_wall = portdamp(os.path.join(ROOT, case), v, os.path.join(a.work, tag, "portdamp"), a.repeat)
            of = simplefoam(os.path.join(ROOT, case), v, os.path.join(a.work, tag, "openfoam"), a.iterations,
                            1000.0, a.reuse_openfoam)
            rows.append((tag, s, pd_wall, of, v))
    print("| case | dp_total pd [Pa] | dp_total OF [Pa] | diff | F_z pd [N] | F_z OF [N] | diff | c pd [N s/m] "
          "| to answer: its pd / OF | s pd / OF | ratio | pd to own stop: its, process s | ratio |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for tag, s, pd_wall, of, v in rows:
        d1 = s["dp_total_pa"] / of["dp_total_pa"] - 1
        d2 = s["force_z_n"] / of["force_z_n"] - 1
        print(f"| {tag} | {s['dp_total_pa']:.1f} | {of['dp_total_pa']:.1f} | {100*d1:+.2f} % "
              f"| {s['force_z_n']:.2f} | {of['force_z_n']:.2f} | {100*d2:+.2f} % | {s['damping_n_s_m']:.1f} "
              f"| {s['iterations_to_answer']} / {of['iterations_to_answer']} "
              f"| {s['seconds_to_answer']:.2f} / {of['seconds_to_answer']:.2f} "
              f"| {of['seconds_to_answer']/s['seconds_to_answer']:.1f} "
              f"| {s['iterations']}, {pd_wall:.2f} | {of['seconds_to_answer']/pd_wall:.1f} |")

if __name__ == "__main__":
    main()
