"""What the OpenFOAM comparisons share: running a solver in an exported case, and its log's steps."""
import os, re, subprocess, time

BASHRC = "/usr/share/openfoam/etc/bashrc"


def run(out, application):
    """Runs `application` in the case `out` (log in log.<application>); returns its wall seconds."""
    t = time.time()
    subprocess.run(["bash", "-c", f". {BASHRC} >/dev/null 2>&1; cd {out} && {application} > log.{application} 2>&1"],
                   check=True)
    return time.time() - t


def steps(out, application):
    """The text of each time step (or iteration) of the solver's log in `out`."""
    return re.split(r"\nTime = ", open(os.path.join(out, f"log.{application}")).read())[1:]


def plane_totals(out, application="simpleFoam"):
    """Kinematic total pressures (p + |U|^2/2 flux-weighted, less the flux-weighted 2/3 k that the
    solver's p holds) of the inlet and outlet planes at the log's last step that prints them."""
    p0i = p0o = None
    for st in steps(out, application):
        a = re.search(r"weightedAverage\(inlet\) of total\(p\) = (\S+)", st)
        b = re.search(r"weightedAverage\(outlet\) of total\(p\) = (\S+)", st)
        if a and b:
            p0i, p0o = float(a.group(1)), float(b.group(1))
            ki = re.search(r"weightedAverage\(inlet\) of k = (\S+)", st)
            ko = re.search(r"weightedAverage\(outlet\) of k = (\S+)", st)
            if ki and ko:
                p0i -= 2.0 / 3.0 * float(ki.group(1))
                p0o -= 2.0 / 3.0 * float(ko.group(1))
    return p0i, p0o
