#!/usr/bin/env python3
"""Cell-by-cell comparison of a portdamp solution with OpenFOAM's on the same exported mesh, and
OpenFOAM started from portdamp's state (issue 33; not part of CI).

`export-openfoam` writes the cells in portdamp's order, so cell i of `fields.vtu` is cell i of the
polyMesh. `compare` prints where k (or another field) differs most and radial profiles at the
given axial stations; `seed` writes portdamp's U, p (kinematic), k, omega and nut into an exported
case's `0/` so that simpleFoam starts from portdamp's state: if simpleFoam keeps it, it is a steady
state of OpenFOAM's discretisation too; if it leaves it, the cells it changes first are where the
two discretisations of the same model differ.

Usage: python3 benches/openfoam_fields.py compare PD_DIR OF_TIME_DIR [--z 0.19 0.197] [--top 15]
       python3 benches/openfoam_fields.py seed PD_DIR OF_CASE [--rho 1000]
PD_DIR holds portdamp's fields.vtu; OF_TIME_DIR is a time directory of the exported case.
Written with the standard library only: the VTU is portdamp's own (base64 raw, UInt32 headers).
"""
import argparse, base64, os, re, struct

FORMATS = {"Float64": "d", "Float32": "f", "Int64": "q", "Int32": "i", "UInt32": "I", "UInt8": "B", "Int8": "b"}


def decode(kind, text):
    raw = base64.b64decode(text.strip())
    n = struct.unpack("<I", raw[:4])[0]
    fmt = FORMATS[kind]
    return struct.unpack("<%d%s" % (n // struct.calcsize(fmt), fmt), raw[4:4 + n])


def read_vtu(path):
    """Cell arrays by name (flat tuples) and cell centres (r, z) as the mean of each cell's points."""
    s = open(path).read()
    arrays = {}
    for m in re.finditer(r'<DataArray type="(\w+)" Name="(\w+)"(?: NumberOfComponents="\d+")? '
                         r'format="binary">\s*([^<]*)</DataArray>', s):
        arrays[m.group(2)] = decode(m.group(1), m.group(3))
    m = re.search(r'<Points>\s*<DataArray type="(\w+)"[^>]*format="binary">\s*([^<]*)</DataArray>', s)
    pts = decode(m.group(1), m.group(2))
    con, off = arrays.pop("connectivity"), arrays.pop("offsets")
    centres, start = [], 0
    for end in off:
        ids = con[start:end]
        start = end
        # portdamp writes (r, 0, z).
        centres.append((sum(pts[3 * i] for i in ids) / len(ids), sum(pts[3 * i + 2] for i in ids) / len(ids)))
    return arrays, centres


def read_foam(path):
    """The internal field of an OpenFOAM ascii field file: floats, or (x, y, z) tuples."""
    s = open(path).read()
    m = re.search(r"internalField\s+nonuniform\s+List<(\w+)>\s*(\d+)\s*\(", s)
    n, body = int(m.group(2)), s[m.end():]
    if m.group(1) == "scalar":
        return [float(v) for v in body.split(None, n)[:n]]
    return [tuple(map(float, v.split())) for v in re.findall(r"\(([^()]*)\)", body)[:n]]


def compare(args):
    pd, centres = read_vtu(os.path.join(args.pd, "fields.vtu"))
    of = {name: read_foam(os.path.join(args.of, name)) for name in ("U", "k", "omega")}
    n = len(centres)
    assert len(of["k"]) == n, "not the same mesh"
    k, w, u = pd["k"], pd["omega"], pd["U"]
    row = "r %.5f z %.5f  k %.3e / %.3e  omega %.3e / %.3e  u_z %.4f / %.4f  u_r %.4f / %.4f"

    def show(i):
        print(row % (centres[i][0], centres[i][1], k[i], of["k"][i], w[i], of["omega"][i],
                     u[3 * i + 2], of["U"][i][2], u[3 * i], of["U"][i][0]))
    print(f"{n} cells; each pair is portdamp / OpenFOAM. Largest |k difference|:")
    for i in sorted(range(n), key=lambda i: -abs(k[i] - of["k"][i]))[:args.top]:
        show(i)
    for z in args.z:
        cells = sorted((i for i in range(n) if abs(centres[i][1] - z) < args.dz), key=lambda i: centres[i][0])
        print(f"--- profile at z = {z} m (+- {args.dz} m), {len(cells)} cells")
        for i in cells[::max(1, len(cells) // 20)]:
            show(i)


def seed(args):
    pd, _ = read_vtu(os.path.join(args.pd, "fields.vtu"))
    n = len(pd["k"])
    u = pd["U"]
    fields = {"U": [(u[3 * i], u[3 * i + 1], u[3 * i + 2]) for i in range(n)],
              "p": [v / args.rho for v in pd["p"]], "k": pd["k"], "omega": pd["omega"], "nut": pd["nu_t"]}
    for name, values in fields.items():
        path = os.path.join(args.case, "0", name)
        if not os.path.exists(path):
            continue
        if isinstance(values[0], tuple):
            body = "nonuniform List<vector>\n%d\n(\n%s\n)\n" % (n, "\n".join("(%.10e %.10e %.10e)" % v for v in values))
        else:
            body = "nonuniform List<scalar>\n%d\n(\n%s\n)\n" % (n, "\n".join("%.10e" % v for v in values))
        s = open(path).read()
        s, count = re.subn(r"internalField\s+uniform[^;]*;", lambda _: "internalField   " + body + ";", s, count=1)
        assert count == 1, f"no uniform internalField in {path}"
        open(path, "w").write(s)
        print(f"wrote {path}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)
    c = sub.add_parser("compare")
    c.add_argument("pd")
    c.add_argument("of")
    c.add_argument("--z", type=float, nargs="*", default=[])
    c.add_argument("--dz", type=float, default=4e-4)
    c.add_argument("--top", type=int, default=15)
    s = sub.add_parser("seed")
    s.add_argument("pd")
    s.add_argument("case")
    s.add_argument("--rho", type=float, default=1000.0)
    args = ap.parse_args()
    compare(args) if args.command == "compare" else seed(args)


if __name__ == "__main__":
    main()
