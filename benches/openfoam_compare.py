#!/usr/bin/env python3
"""portdamp against OpenFOAM simpleFoam on the same mesh, one core each (issue 5; not part of CI).

For each case and velocity: `portdamp solve`, then `portdamp export-openfoam` and `simpleFoam` in the
exported case. Prints dp_total, F_z and c from each, their relative difference, iterations, wall
seconds and the time ratio. simpleFoam's time to the answer is its ExecutionTime at the first
iteration after which the inlet pressure stays within 0.5 % of its final value.

Usage: python3 benches/openfoam_compare.py [--iterations 5000] [--velocities 0.01 0.05 0.1]
       [--cases cases/seed-sudden.toml cases/seed-conical.toml] [--work /tmp/of-compare]
Needs: cargo build --release; Debian's openfoam (v1912) with /usr/share/openfoam/etc/bashrc.
"""
import argparse, json, os, re, subprocess, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.environ.get("PORTDAMP_BIN", os.path.join(ROOT, "target", "release", "portdamp"))
BASHRC = "/usr/share/openfoam/etc/bashrc"
WEDGE_TO_FULL = 360.0 / 5.0


def portdamp(case, v, out):
    t = time.time()
    subprocess.run([BIN, "solve", case, "--velocity", str(v), "--quiet", "--out", out], check=True,
                   env={**os.environ, "RAYON_NUM_THREADS": "1"})
    s = json.load(open(os.path.join(out, "summary.json")))
    return s, time.time() - t


def simplefoam(case, v, out, iterations, rho):
    subprocess.run([BIN, "export-openfoam", case, "--velocity", str(v), "--out", out,
                    "--iterations", str(iterations)], check=True, stdout=subprocess.DEVNULL)
    t = time.time()
    subprocess.run(["bash", "-c", f". {BASHRC} >/dev/null 2>&1; cd {out} && simpleFoam > log.simpleFoam 2>&1"],
                   check=True)
    wall = time.time() - t
    text = open(os.path.join(out, "log.simpleFoam")).read()
    steps = re.split(r"\nTime = ", text)[1:]
    p_in, exec_t, p0i, p0o, fz = [], [], None, None, None
    for st in steps:
        m = re.search(r"areaAverage\(inlet\) of p = (\S+)", st)
        e = re.search(r"ExecutionTime = (\S+) s", st)
        if m and e:
            p_in.append(float(m.group(1)))
            exec_t.append(float(e.group(1)))
        a = re.search(r"weightedAverage\(inlet\) of total\(p\) = (\S+)", st)
        b = re.search(r"weightedAverage\(outlet\) of total\(p\) = (\S+)", st)
        f = re.search(r"Sum of forces\s+Total\s+: \((\S+) (\S+) (\S+)\)", st)
        # simpleFoam's p holds 2/3 k (the momentum equation takes only dev(R)); portdamp's plane
        # pressures subtract it, so the same is done here with the mass-weighted k of each plane.
        ki = re.search(r"weightedAverage\(inlet\) of k = (\S+)", st)
        ko = re.search(r"weightedAverage\(outlet\) of k = (\S+)", st)
        if a and b and f:
            p0i, p0o, fz = float(a.group(1)), float(b.group(1)), float(f.group(3))
            if ki and ko:
                p0i -= 2.0 / 3.0 * float(ki.group(1))
                p0o -= 2.0 / 3.0 * float(ko.group(1))
    final = p_in[-1]
    settled = len(p_in) - 1
    while settled > 0 and abs(p_in[settled - 1] - final) <= 0.005 * abs(final):
        settled -= 1
    return {"dp_total_pa": (p0i - p0o) * rho, "force_z_n": fz * WEDGE_TO_FULL,
            "iterations_to_answer": settled + 1, "seconds_to_answer": exec_t[settled],
            "iterations_run": len(p_in), "wall_seconds": wall}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--iterations", type=int, default=5000)
    ap.add_argument("--velocities", type=float, nargs="+", default=[0.01, 0.05, 0.1])
    ap.add_argument("--cases", nargs="+", default=["cases/seed-sudden.toml", "cases/seed-conical.toml"])
    ap.add_argument("--work", default="/tmp/of-compare")
    a = ap.parse_args()
    rows = []
    for case in a.cases:
        for v in a.velocities:
            tag = f"{os.path.basename(case)[:-5]}-{v}"
            s, pd_wall = portdamp(os.path.join(ROOT, case), v, os.path.join(a.work, tag, "portdamp"))
            of = simplefoam(os.path.join(ROOT, case), v, os.path.join(a.work, tag, "openfoam"), a.iterations, 1000.0)
            rows.append((tag, s, pd_wall, of, v))
    print(f"{'case':<22}{'dp_total pd':>12}{'dp_total OF':>12}{'diff':>8}{'F_z pd':>10}{'F_z OF':>10}{'diff':>8}"
          f"{'c pd':>10}{'c OF':>10}{'it pd':>7}{'it OF':>7}{'s pd':>7}{'s OF':>8}{'ratio':>7}")
    for tag, s, pd_wall, of, v in rows:
        d1 = s["dp_total_pa"] / of["dp_total_pa"] - 1
        d2 = s["force_z_n"] / of["force_z_n"] - 1
        print(f"{tag:<22}{s['dp_total_pa']:>12.1f}{of['dp_total_pa']:>12.1f}{100*d1:>+7.2f}%{s['force_z_n']:>10.2f}"
              f"{of['force_z_n']:>10.2f}{100*d2:>+7.2f}%{s['damping_n_s_m']:>10.1f}{of['force_z_n']/v:>10.1f}"
              f"{s['iterations']:>7}{of['iterations_to_answer']:>7}{s['wall_seconds']:>7.2f}{of['seconds_to_answer']:>8.1f}"
              f"{of['seconds_to_answer']/s['wall_seconds']:>7.1f}")


if __name__ == "__main__":
    main()
