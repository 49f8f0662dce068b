#!/usr/bin/env python3
"""ctest test_compliance: the toe's and the foundation's compliance
(pad.compliance, docs/compliance.md) against answers made apart from the C code.

1. `winkrock pushover` of the bundled compliant System 1 case (10.85 kip) held to
   scripts/compliance_study.py, a separate implementation (numpy: its own cells,
   2-3x finer, an active-set solve of f = k max(0, pen - C f), small-angle
   geometry, the strand's length from its anchors) at the same rotations: the
   strand force and r_PT, the neutral axis the bottom LEDs read (with the toe's
   field at the LEDs), the contact length.
2. The limit of a stiff toe and foundation (modulus x 1e6): the pushover is the
   bed's own (the case without compliance) to 1e-5 in r_PT.
3. Energy conservation with dissipation off: the free System 1 case, pad and
   body undamped, no friction loss, rtol 1e-8: the run's balance column (work
   of every force against the stored and kinetic energies, the half-planes'
   1/2 Fe.g included) stays below 2e-4 of the released energy.
4. The study's cell-averaged Flamant kernel against numerical quadrature of
   ln(R/|x - s|) over two cells (scipy's dblquad), so that the chain C code ->
   study -> quadrature ends at the formula.
5. A soft foundation (100 ksi) in the pushover: the static solve converges and
   r_PT is the study's (the sinks then dominate the pad; N = 256).
6. The dynamic runs that failed IDA's corrector while the sinks were unknowns
   of the DAE (docs/compliance.md) run, with their energy balance: a 100 ksi
   foundation and the column's axial modes (System 1 free, 3%).
7. The integration does not depend on the output grid (the outputs solve the
   sinks in their own workspace): the same run at 1000 and 997 Hz output takes
   the same steps and residuals, as the bed's does.
"""
import csv
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "scripts"))
try:
    import numpy as np  # noqa: E402
    import yaml  # noqa: E402
    from scipy.integrate import dblquad  # noqa: E402

    import compliance_study as cs  # noqa: E402
    from fe_plot import read  # noqa: E402
except ImportError as e:  # CI installs them (scripts/setup.sh): a missing one is a broken setup
    sys.exit("test_compliance: FAIL: %s (needs numpy, scipy and yaml in /usr/bin/python3)" % e)

CLI = os.environ.get("WR_CLI", os.path.join(ROOT, "build", "winkrock"))
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def pushover(case, out, extra=(), steps=60):
    subprocess.run([CLI, "pushover", case, "--max", "0.03", "--steps", str(steps), "--out", out, *extra],
                   check=True, stdout=subprocess.DEVNULL, cwd=ROOT)
    return read(os.path.join(out, "pushover.csv"))


def variant(src, path, edit):
    """The case file src edited by edit(dict), written to path."""
    with open(src) as f:
        c = yaml.safe_load(f)
    edit(c)
    with open(path, "w") as f:
        yaml.safe_dump(c, f)
    return path


def main():
    tmp = tempfile.mkdtemp(prefix="wr-compliance-")
    name = "system1_cr_10p85kip_3pct_compliant"
    case = os.path.join(ROOT, "cases", name + ".yaml")
    w = pushover(case, os.path.join(tmp, "po"))
    bs = cs.Base(name, True)
    bs.set_rest()
    worst = dict(T=0.0, rpt=0.0, na=0.0, cl=0.0)
    for d in (0.0025, 0.005, 0.01, 0.02, 0.03):
        i = int(np.argmin(np.abs(w["drift"] - d)))
        th = float(w["theta"][i])
        y0, f, T = bs.state(th)
        r = bs.row(th)
        rpt = (bs.tendon(y0, th)[0] - bs.rest["L"]) / (bs.b * th)
        worst["T"] = max(worst["T"], abs(w["tendon_force"][i] - T) / T)
        worst["rpt"] = max(worst["rpt"], abs(w["r_pt"][i] - rpt))
        worst["na"] = max(worst["na"], abs(bs.b + w["na_led"][i] - r["na_from_corner"]))
        worst["cl"] = max(worst["cl"], abs(w["contact_length"][i] - r["contact"]) / r["contact"])
        print("     drift %.4f: r_PT %.4f / %.4f, LED NA %.4f / %.4f in, contact %.4f / %.4f in"
              % (d, w["r_pt"][i], rpt, bs.b + w["na_led"][i], r["na_from_corner"], w["contact_length"][i],
                 r["contact"]))
    # tolerances: the two discretisations (N = 64 power-spaced cells against
    # ~250 graded ones) and the study's small angles; measured 3.6e-4 in r_PT,
    # 0.003 in in the LED neutral axis, 6% in the contact (a cell of the 64 is
    # 0.02-0.3 in wide where the contact ends)
    check(worst["T"] < 2e-4, "strand force within 2e-4 of the independent study (%.2e)" % worst["T"])
    check(worst["rpt"] < 2e-3, "r_PT within 2e-3 of the independent study (%.2e)" % worst["rpt"])
    check(worst["na"] < 0.02, "LED neutral axis within 0.02 in of the independent study (%.3f in)" % worst["na"])
    check(worst["cl"] < 0.12, "contact length within 12%% of the independent study (%.3f)" % worst["cl"])
    # and the effect itself is there: at 0.25% the compliance takes r_PT
    # 0.05 below the bed's (the study: 0.938 -> 0.879, docs/compliance.md)
    bed = pushover(os.path.join(ROOT, "cases", "system1_cr_10p85kip_3pct.yaml"), os.path.join(tmp, "bed"))
    i = int(np.argmin(np.abs(w["drift"] - 0.0025)))
    check(bed["r_pt"][i] - w["r_pt"][i] > 0.04,
          "r_PT at 0.25%%: compliance %.4f below the bed's %.4f by > 0.04" % (w["r_pt"][i], bed["r_pt"][i]))

    # 5. a soft foundation: the static sinks converge, r_PT as the study's
    soft = variant(case, os.path.join(tmp, "soft.yaml"),
                   lambda c: c["pad"]["compliance"].update(foundation_modulus=100.0))
    # (N = 256: the contact, 1-1.7 in long at 0.5%, ends where the power
    # spacing's cells are wide; at N = 64 r_PT is 0.009 off, at 256 0.0014)
    ws = pushover(soft, os.path.join(tmp, "soft"), ("--springs", "256"), steps=6)
    cs.OPT["e_fdn"] = 100.0
    bsoft = cs.Base(name, True)
    bsoft.set_rest()
    cs.OPT["e_fdn"] = None
    worst_soft = 0.0
    for d in (0.005, 0.03):
        i = int(np.argmin(np.abs(ws["drift"] - d)))
        th = float(ws["theta"][i])
        y0, _, _ = bsoft.state(th)
        worst_soft = max(worst_soft, abs(ws["r_pt"][i] - (bsoft.tendon(y0, th)[0] - bsoft.rest["L"]) / (bsoft.b * th)))
    check(worst_soft < 3e-3, "foundation 100 ksi, N = 256: r_PT within 3e-3 of the study (%.1e)" % worst_soft)

    # 2. the stiff limit
    stiff = variant(case, os.path.join(tmp, "stiff.yaml"), lambda c: c["pad"]["compliance"].update(modulus=3825e6))
    s = pushover(stiff, os.path.join(tmp, "stiff"))
    dr = float(np.max(np.abs(s["r_pt"][1:] - bed["r_pt"][1:])))
    check(dr < 1e-5, "modulus x 1e6: r_PT is the bed's to 1e-5 (%.1e)" % dr)

    # 3. energy with dissipation off
    def undamped(c):
        c["pad"].update(damping_ratio=0.0, tangential_damping_ratio=0.0, friction=100.0)
        c["body"]["rayleigh_alpha"] = 0.0
        c["solver"].update(rtol=1e-8, duration=0.5)
    free = variant(os.path.join(ROOT, "cases", "system1_free_3pct_compliant.yaml"), os.path.join(tmp, "free.yaml"),
                   undamped)
    p = subprocess.run([CLI, "run", free, "--quiet", "--out", os.path.join(tmp, "run")], cwd=ROOT)
    check(p.returncode == 0, "undamped compliant run: exit 0 (%d)" % p.returncode)
    with open(os.path.join(tmp, "run", "winkler_series.csv")) as f:
        rows = list(csv.reader(f))
    hdr = [h.split(" [")[0] for h in rows[0]]
    bal = np.array([float(r[hdr.index("balance_error")]) for r in rows[1:]])
    e0 = float(rows[1][hdr.index("E_total")])  # the released energy: the total at t = 0 over the rest
    rel = float(np.max(np.abs(bal))) / e0
    check(rel < 2e-4, "undamped: energy balance within 2e-4 of the released energy (%.1e)" % rel)
    # 6. the runs that failed with the sinks as unknowns
    free_case = os.path.join(ROOT, "cases", "system1_free_3pct_compliant.yaml")

    def soft_f(c):
        c["pad"]["compliance"]["foundation_modulus"] = 100.0

    def axial(c):
        c["body"]["rayleigh_alpha"] = 0.0
        c["flexible"] = {"modulus": 3825, "modes": 0, "axial_modes": 1, "axial_damping": 0.02}

    # durations past the failures seen (the first impact at 0.2255 s; the axial
    # modes' after the third, at 1.043 s)
    for label, edit, dur in (("a 100 ksi foundation", soft_f, 0.5), ("the axial modes", axial, 1.2)):
        def edit_d(c, edit=edit, dur=dur):
            edit(c)
            c["solver"]["duration"] = dur
        path = variant(free_case, os.path.join(tmp, "dyn.yaml"), edit_d)
        out = os.path.join(tmp, "dyn")
        p = subprocess.run([CLI, "run", path, "--quiet", "--out", out], cwd=ROOT)
        with open(os.path.join(out, "winkler_series.csv")) as f:
            rows = list(csv.reader(f))
        t_end = float(rows[-1][0])
        # exit 0: it ran to the end with its energy balance within the case's tolerance
        check(p.returncode == 0 and abs(t_end - dur) < 1e-9,
              "%s: runs to %.1f s with its energy balance (exit %d, t = %.4f s)" % (label, dur, p.returncode, t_end))

    # 7. the output grid
    counts = []
    for rate in (1000.0, 997.0):
        def edit_r(c, rate=rate):
            c["solver"].update(duration=1.0, output_rate=rate)
        path = variant(free_case, os.path.join(tmp, "grid.yaml"), edit_r)
        out = os.path.join(tmp, "grid")
        subprocess.run([CLI, "run", path, "--quiet", "--out", out], cwd=ROOT, check=True)
        with open(os.path.join(out, "winkler_solver.csv")) as f:
            last = list(csv.reader(f))[-1]
        counts.append((int(float(last[1])), int(float(last[2]))))
    check(counts[0] == counts[1], "output at 1000 and 997 Hz: the same steps and residuals (%s, %s)" % tuple(counts))

    # 4. the kernel against quadrature (cells [0, 0.3] and [0.3, 1.0], [0.3, 1.0] and [2, 2.5]; R = 10)
    e = np.array([0.0, 0.3, 1.0, 2.0, 2.5])
    C = cs.flamant(e, 1.0, 0.0, 10.0, 1.0)
    worst_k = 0.0
    for i, j in ((0, 0), (0, 1), (1, 1), (1, 3)):
        a, b, c0, d = e[i], e[i + 1], e[j], e[j + 1]
        v, _ = dblquad(lambda s_, x: np.log(10.0 / abs(x - s_)) if x != s_ else 0.0, a, b, lambda x: c0,
                       lambda x: d, epsabs=1e-11)
        worst_k = max(worst_k, abs(C[i, j] - 2 / np.pi * v / ((b - a) * (d - c0))) / abs(C[i, j]))
    check(worst_k < 1e-7, "Flamant cell kernel = quadrature of ln(R/|x - s|) to 1e-7 (%.1e)" % worst_k)
    if failures:
        print("test_compliance: %d failure(s)" % len(failures))
        sys.exit(1)
    print("test_compliance: all passed")


if __name__ == "__main__":
    main()
