#!/usr/bin/env python3
"""The sharp-edged contraction of `portdamp validate` in portdamp and in OpenFOAM v1912 simpleFoam
on the same mesh with the same model (not part of CI): is a loss coefficient away from Rennels the
model's or portdamp's?

`examples/fitting_openfoam` solves the contraction (area ratio SIGMA, small-pipe Reynolds number
RE) and exports it; simpleFoam runs the exported case. Both codes' total-pressure drops between the
end planes are compared; the straight lengths' friction is the same model on the same mesh, so the
difference of the drops, on the small pipe's dynamic pressure, is the difference of the two codes'
K, and simpleFoam's K is portdamp's plus it.

Usage: python3 benches/fitting_openfoam.py [--sigma 0.16] [--re 2e4] [--model k-omega-sst]
       [--radial-cells N --yplus Y] [--work DIR]
Needs: cargo build --release --example fitting_openfoam; Debian's openfoam (v1912).
"""
import argparse, json, os, subprocess

import foam

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXAMPLE = os.path.join(ROOT, "target", "release", "examples", "fitting_openfoam")
RHO = 1000.0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sigma", type=float, default=0.16)
    ap.add_argument("--re", type=float, default=2e4)
    ap.add_argument("--model", default="k-omega-sst")
    ap.add_argument("--radial-cells", type=int)
    ap.add_argument("--yplus", type=float)
    ap.add_argument("--work", default="/tmp/fitting-openfoam")
    a = ap.parse_args()
    cmd = [EXAMPLE, str(a.sigma), str(a.re), a.model, a.work]
    if a.radial_cells:
        cmd += [str(a.radial_cells), str(a.yplus)]
    pd = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    seconds = foam.run(a.work, "simpleFoam")
    p0i, p0o = foam.plane_totals(a.work)
    dp_of = (p0i - p0o) * RHO
    q = 0.5 * RHO * pd["small_velocity_m_s"] ** 2
    k_of = pd["k"] + (dp_of - pd["dp_total_pa"]) / q
    iterations = len(foam.steps(a.work, "simpleFoam"))
    print("| code | dp_total [Pa] | K | K / Rennels - 1 | iterations |")
    print("|---|---|---|---|---|")
    print(f"| portdamp | {pd['dp_total_pa']:.1f} | {pd['k']:.4f} | {100 * (pd['k'] / pd['rennels'] - 1):+.1f} % "
          f"| {pd['iterations']} |")
    print(f"| simpleFoam | {dp_of:.1f} ({100 * (dp_of / pd['dp_total_pa'] - 1):+.2f} %) | {k_of:.4f} | "
          f"{100 * (k_of / pd['rennels'] - 1):+.1f} % | {iterations} ({seconds:.0f} s) |")
    print(f"\n{pd['cells']} cells, Rennels {pd['rennels']:.4f}")


if __name__ == "__main__":
    main()
