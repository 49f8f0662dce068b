#!/usr/bin/python3
"""The bed's flexible column against winkrock's, at the same EI (issue 10).

    /usr/bin/python3 tests/bed/flexcheck.py [--winkrock ./build/winkrock] [--duration 4]

System 2 (cases/system2_free_3pct.yaml) released from 3%, both simulators
with the bed's own pad (64 springs, Kelvin-Voigt zeta 0.8): first with a
rigid column (the two should agree to the solvers' error), then with the
bed's flexible column (fixed-base first mode 12 Hz, 2% in mode 1,
stiffness-proportional above: sim.py) against winkrock's at the bed's EI
(flexible.ei_factor from the bed's EI over the gross section at 3825 ksi)
with one mode, three modes at 2% each and three stiffness-proportional
(flexible.damping_law: stiffness). Prints the RMS of the theta difference
over the run and the peak-to-peak of the top's bending (winkrock's
top_flex; the bed's top less its rigid-body part) over the first impact's
ringing (0.31-0.5 s). ~40 s of CPU.
"""
import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import sim  # noqa: E402

ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
CASE = os.path.join(ROOT, "cases", "system2_free_3pct.yaml")


def bed_run(duration, **kw):
    m = sim.Model(CASE, springs=64, zeta=0.8, **kw)
    r = m.run(duration)
    return m, r["t"], r["z"][:, 2], m.top_disp(r["z"])


def wr_run(winkrock, flex, duration, tmp):
    text = open(CASE).read()
    text = text.replace("damping_law: hunt-crossley", "damping_law: kelvin-voigt")
    text = text.replace("damping_ratio: 0.05", "damping_ratio: 0.8")
    if flex:
        text = text.replace("\ninitial:", "\nflexible: {%s}\ninitial:" % flex)
    case = os.path.join(tmp, "case.yaml")
    with open(case, "w") as f:
        f.write(text)
    out = os.path.join(tmp, "out")
    subprocess.run([winkrock, "run", case, "--springs", "64", "--duration", str(duration), "--out", out,
                    "--quiet"], check=True, cwd=ROOT)
    p = os.path.join(out, "winkler_series.csv")
    head = open(p).readline().strip().split(",")
    d = np.genfromtxt(p, delimiter=",", skip_header=1)
    col = lambda n: d[:, head.index(n)] if n in head else np.zeros(len(d))  # noqa: E731
    return d[:, 0], col("theta [rad]"), col("top_flex [in]")


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--winkrock", default=os.path.join(ROOT, "build", "winkrock"))
    ap.add_argument("--duration", type=float, default=4.0)
    a = ap.parse_args(argv)
    T = a.duration
    tt = np.linspace(0, T, int(T * 1000) + 1)
    _, tr, thr, topr = bed_run(T)
    mf, tf, thf, topf = bed_run(T, flex_hz=12.0, flex_zeta=0.02)
    ei = mf.flex_info["EI"] / (3825.0 * 14.0 * 14.0 ** 3 / 12.0)
    # the bed's bending at the top: its top less the rigid column's top at the same theta
    rig = np.interp(tf, tr, topr) - 66.0 * (np.interp(tf, tr, thr) - thf)
    win = (tf > 0.31) & (tf < 0.5)
    bend = topf - rig
    print("bed: EI factor %.4f (fixed-base first mode 12 Hz); top bending p-p over 0.31-0.5 s %.4f in"
          % (ei, bend[win].max() - bend[win].min()))
    with tempfile.TemporaryDirectory() as tmp:
        t, th, _ = wr_run(a.winkrock, None, T, tmp)
        e = np.interp(tt, t, th) - np.interp(tt, tr, thr)
        print("rigid column: theta RMS difference %.2e rad" % np.sqrt(np.mean(e ** 2)))
        for label, flex in (("1 mode, 2%", "modulus: 3825, modes: 1, ei_factor: %.6f, damping: 0.02" % ei),
                            ("3 modes, 2% each", "modulus: 3825, modes: 3, ei_factor: %.6f, damping: 0.02" % ei),
                            ("3 modes, stiffness-proportional",
                             "modulus: 3825, modes: 3, ei_factor: %.6f, damping: 0.02, damping_law: stiffness" % ei)):
            t, th, tfl = wr_run(a.winkrock, flex, T, tmp)
            e = np.interp(tt, t, th) - np.interp(tt, tf, thf)
            w = (t > 0.31) & (t < 0.5)
            print("%-34s theta RMS difference %.2e rad; top bending p-p %.4f in"
                  % (label + ":", np.sqrt(np.mean(e ** 2)), tfl[w].max() - tfl[w].min()))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
