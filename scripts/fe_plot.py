#!/usr/bin/env python3
"""docs/img/base_system1_free.png from the committed pushover CSVs in docs/fe/
(the FE's, made by scripts/fe.py, and winkrock's pushover): contact length
and peak contact stress against drift, the Winkler bed beside the FE at each
refinement (issue 12).

    /usr/bin/python3 scripts/fe_plot.py [--out docs/img/base_system1_free.png]
"""
import argparse
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
FE = os.path.join(HERE, "..", "docs", "fe")


def read(path):
    with open(path) as f:
        head = f.readline().strip().split(",")
    data = np.atleast_2d(np.loadtxt(path, delimiter=",", skiprows=1))
    return {h.split(" [")[0]: data[:, i] for i, h in enumerate(head)}


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(HERE, "..", "docs", "img", "base_system1_free.png"))
    a = ap.parse_args(argv)
    w = read(os.path.join(FE, "system1_free_winkler_pushover.csv"))
    runs = [("r1", "FE, corner cells 0.004 in"), ("r2", "FE, 0.002 in"), ("r4", "FE, 0.001 in"),
            ("r2_c0.0001", "FE, 0.0001 in")]
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    keep = w["drift"] > 1e-4
    theta = w["theta"][keep]
    a_w = w["contact_length"][keep]
    ax[0].plot(100 * w["drift"][keep], a_w, "k-", lw=2, label="Winkler bed (winkrock pushover)")
    ax[1].plot(100 * w["drift"][keep], 6000.0 * a_w * theta, "k-", lw=2, label="Winkler: E/t x corner penetration")
    for tag, label in runs:
        p = os.path.join(FE, "system1_free_pushover_fe_%s.csv" % tag)
        if not os.path.exists(p):
            continue
        d = read(p)
        ax[0].plot(100 * d["drift"], d["contact_length"], "o--", label=label)
        ax[1].plot(100 * d["drift"], d["peak_contact_stress"], "o--", label=label)
    ax[1].axhline(6.0, color="r", lw=1, ls=":", label="grout strength 6 ksi (thesis 3.5.1)")
    ax[0].set_xlabel("drift [%]")
    ax[0].set_ylabel("contact length [in]")
    ax[0].set_yscale("log")
    ax[1].set_xlabel("drift [%]")
    ax[1].set_ylabel("peak contact stress [ksi]")
    for x in ax:
        x.grid(True, alpha=0.3)
        x.legend(fontsize=7)
    fig.suptitle("System 1, free: the base under the corner, Winkler bed vs plane-strain FE (CalculiX)", fontsize=10)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print("wrote", a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
