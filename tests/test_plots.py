"""test_plots: every figure of plots/wrplot.py on small winkrock outputs,
headless; run by tests/test_plots.sh with the launcher's interpreter.

Independent answers:
- each PNG exists, is a PNG (signature), has the pixel size of its figure
  (inches x dpi, the sizes fixed in plots/wrplot.py and repeated here), and is
  not blank (an empty canvas of these sizes compresses to under 10 kB);
- a CSV with a missing column (or a JSON with a missing key, or a column in the
  wrong unit) gives exit status 2 and a message naming the file and the column;
- the launcher with no usable Python prints the apt-get hint and exits 3;
- `winkrock compare --plot` writes the figures; with no usable Python it keeps
  the CSVs, says why and exits 7;
- the fragility fit (wrplot's lognormal by maximum likelihood) on 4000
  Bernoulli outcomes drawn from a known lognormal recovers its median and beta
  (within 4 standard errors), and equals a probit regression on ln(im) solved
  here by Newton's method (a separate implementation) to 1e-4.
"""
import os
import shutil
import struct
import subprocess
import sys
import tempfile

import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
WRPLOT = os.path.join(REPO, "plots", "wrplot")
CLI = os.environ.get("WR_CLI", os.path.join(REPO, "build", "winkrock"))
DPI = 100
NO_PYTHON = "apt-get install python3-matplotlib python3-numpy"
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def run(args, env=None, **kw):
    e = dict(os.environ)
    e.update(env or {})
    return subprocess.run(args, capture_output=True, text=True, env=e, cwd=REPO, **kw)


def must(args, **kw):
    r = run(args, **kw)
    if r.returncode != 0:
        print(r.stdout, r.stderr, sep="\n")
        sys.exit(f"test_plots: FAIL: {' '.join(args)} exited {r.returncode}")
    return r


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", head[16:24])


def drop_column(src, dst, name):
    """copy a CSV without the column whose header starts with NAME + ' ['"""
    with open(src) as f:
        rows = [line.rstrip("\n").split(",") for line in f]
    k = [i for i, h in enumerate(rows[0]) if h.startswith(name + " [")][0]
    with open(dst, "w") as f:
        for r in rows:
            f.write(",".join(r[:k] + r[k + 1:]) + "\n")


def main():
    tmp = tempfile.mkdtemp(prefix="wr_test_plots_")
    try:
        body(tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    if failures:
        print(f"test_plots: {len(failures)} failure(s)")
        return 1
    print("test_plots: all passed")
    return 0


def body(tmp):
    free, cr = os.path.join(tmp, "free"), os.path.join(tmp, "cr")
    push, pred = os.path.join(tmp, "push"), os.path.join(tmp, "pred")
    short = ["--duration", "0.8", "--springs", "16"]
    must([CLI, "compare", "cases/system1_free_3pct.yaml", "--out", free] + short)
    must([CLI, "compare", "cases/system1_cr_5p5kip_3pct.yaml", "--out", cr] + short)
    must([CLI, "pushover", "cases/system1_cr_5p5kip_3pct.yaml", "--out", push, "--steps", "20",
          "--springs", "16", "--cyclic", "--quiet"])
    must([CLI, "predict", "cases/system1_cr_0p18kip_3pct.yaml", "cases/system1_cr_9kip_3pct.yaml",
          "--out", pred])
    sweep = os.path.join(tmp, "sweep")
    with open(os.path.join(tmp, "sweep.yaml"), "w") as f:
        f.write(f"case: {REPO}/cases/system1_free_3pct.yaml\nmodels: [srm, srm-linear]\n"
                f"records: [{REPO}/cases/ground/elCentro.AT2, {REPO}/cases/ground/ARL360.at2]\n"
                "scales: 0.5:6:12\nduration: 8\n")
    must([CLI, "sweep", os.path.join(tmp, "sweep.yaml"), "--out", sweep, "--jobs", "2"])
    pulses = os.path.join(tmp, "pulses")
    with open(os.path.join(tmp, "pulses.yaml"), "w") as f:
        f.write(f"case: {REPO}/cases/system1_free_3pct.yaml\nmodels: [srm]\n"
                "vary:\n  pulse.freq_ratio: log:1:10:5\n  pulse.accel_ratio: 0.6:6:5\n")
    must([CLI, "sweep", os.path.join(tmp, "pulses.yaml"), "--out", pulses, "--jobs", "2"])
    spec = os.path.join(tmp, "spec")
    must([CLI, "spectrum", "cases/system1_free_3pct.yaml", "--model", "both", "--freq", "1:10:4",
          "--accel", "0.6:6:4", "--springs", "16", "--out", spec])
    # a "measured" record: the Winkler series resampled at 100 Hz, as t, theta, theta_dot
    measured = os.path.join(tmp, "measured.csv")
    with open(os.path.join(free, "winkler_series.csv")) as f:
        rows = [line.rstrip("\n").split(",") for line in f]
    h = rows[0]
    keep = [h.index("t [s]"), h.index("theta [rad]"), h.index("theta_dot [rad/s]")]
    with open(measured, "w") as f:
        for i, r in enumerate(rows):
            if i == 0 or i % 10 == 1:
                f.write(",".join(r[k] for k in keep) + "\n")

    figs = os.path.join(tmp, "figs")
    sample = os.path.join(REPO, "tests", "data", "diagnose_sample")
    # (output name, wrplot arguments, size in inches)
    jobs = [
        ("history_free", ["history", free, "--measured", measured], (6.4, 3.6)),
        ("history_cr", ["history", cr], (6.4, 3.6)),
        ("phase_free", ["phase", free, "--measured", measured], (5.2, 4.4)),
        ("neutral_axis_cr", ["neutral-axis", cr, "--pushover", os.path.join(push, "pushover.csv")], (7.2, 5.6)),
        ("tendon_cr", ["tendon", cr, "--pushover", os.path.join(push, "pushover.csv")], (6.4, 3.6)),
        ("rpt", ["rpt", pred], (6.4, 3.6)),
        ("quarter_period_free", ["quarter-period", free], (6.4, 3.6)),
        ("impacts_cr", ["impacts", cr], (6.4, 3.6)),
        ("energy_free", ["energy", free], (8.0, 5.6)),
        ("energy_cr", ["energy", cr], (8.0, 5.6)),
        ("pushover", ["pushover", push], (7.2, 5.6)),
        ("diagnose", ["diagnose", sample, "--pdf"], (7.2, 5.6)),
        ("spectrum", ["spectrum", spec], (6.4, 3.6)),
        ("spectrum_sweep", ["spectrum", pulses], (6.4, 3.6)),
        ("ida", ["ida", sweep], (6.4, 3.6)),
        ("fragility", ["fragility", sweep], (6.4, 3.6)),
    ]
    # one figure straight through the launcher, the rest in one batch process
    first = jobs[0]
    r = run([WRPLOT] + first[1] + ["--dpi", str(DPI), "--out", os.path.join(figs, first[0] + ".png")])
    check(r.returncode == 0, f"wrplot {first[1][0]} through the launcher exits 0 ({r.stderr.strip()})")
    jobfile = os.path.join(tmp, "jobs")
    with open(jobfile, "w") as f:
        for name, args, _ in jobs[1:]:
            f.write(" ".join(f"'{a}'" for a in args + ["--dpi", str(DPI), "--out",
                                                       os.path.join(figs, name + ".png")]) + "\n")
    r = run([WRPLOT, "batch", jobfile])
    check(r.returncode == 0, f"wrplot batch of {len(jobs) - 1} figures exits 0 ({r.stderr.strip()})")
    for name, args, (w, hh) in jobs:
        png = os.path.join(figs, name + ".png")
        size = png_size(png) if os.path.isfile(png) else None
        want = (round(w * DPI), round(hh * DPI))
        check(size == want, f"{args[0]}: {name}.png is a PNG of {want[0]}x{want[1]} px (got {size})")
        nbytes = os.path.getsize(png) if os.path.isfile(png) else 0
        check(nbytes > 10000, f"{args[0]}: {name}.png is not blank ({nbytes} bytes > 10 kB)")
    pdf = os.path.join(figs, "diagnose.pdf")
    with open(pdf, "rb") if os.path.isfile(pdf) else open(os.devnull, "rb") as f:
        check(f.read(5) == b"%PDF-", "--pdf writes a PDF beside the PNG")
    r = run([WRPLOT, "all", cr, "--dpi", "60", "--out", os.path.join(tmp, "all")])
    made = sorted(os.listdir(os.path.join(tmp, "all"))) if os.path.isdir(os.path.join(tmp, "all")) else []
    check(r.returncode == 0 and made == sorted(["energy.png", "history.png", "impacts.png", "neutral_axis.png",
                                                "phase.png", "quarter_period.png", "tendon.png"]),
          f"wrplot all on a controlled-rocking compare folder makes its 7 figures ({made})")

    fr = os.path.join(figs, "fragility.csv")
    with open(fr) if os.path.isfile(fr) else open(os.devnull) as f:
        lines = f.read().splitlines()
    check(len(lines) == 3 and lines[1].startswith("srm,") and lines[2].startswith("srm-linear,"),
          f"fragility writes fragility.csv beside its PNG, a row per model ({lines[:3]})")
    fragility_checks()

    # ---- bad input: the message names the file and the column ----------------
    bad = os.path.join(tmp, "bad")
    os.makedirs(bad)
    cases = []
    p = os.path.join(bad, "no_contact", "winkler_series.csv")
    os.makedirs(os.path.dirname(p))
    drop_column(os.path.join(cr, "winkler_series.csv"), p, "contact_length")
    cases.append((["neutral-axis", os.path.dirname(p)], p, "contact_length"))
    p = os.path.join(bad, "no_theta", "srm_series.csv")
    os.makedirs(os.path.dirname(p))
    drop_column(os.path.join(free, "srm_series.csv"), p, "theta")
    cases.append((["history", os.path.dirname(p)], p, "theta [rad]"))
    p = os.path.join(bad, "winkler_half_cycles.csv")
    drop_column(os.path.join(free, "winkler_half_cycles.csv"), p, "quarter_period")
    cases.append((["quarter-period", p], p, "quarter_period [s]"))
    p = os.path.join(bad, "predict.csv")
    drop_column(os.path.join(pred, "predict.csv"), p, "r_pt_winkler")
    cases.append((["rpt", p], p, "r_pt_winkler"))
    p = os.path.join(bad, "no_tendon", "winkler_series.csv")
    os.makedirs(os.path.dirname(p))
    drop_column(os.path.join(cr, "winkler_series.csv"), p, "tendon1_elong")
    cases.append((["tendon", os.path.dirname(p)], p, "tendon1_elong"))
    p = os.path.join(bad, "deg_series.csv")
    with open(os.path.join(free, "srm_series.csv")) as f, open(p, "w") as g:
        g.write(f.read().replace("theta [rad]", "theta [deg]", 1))
    cases.append((["history", p], p, "theta"))
    d = os.path.join(bad, "diag_no_residual")
    shutil.copytree(sample, d)
    drop_column(os.path.join(sample, "diagnose_series.csv"), os.path.join(d, "diagnose_series.csv"),
                "residual_final")
    cases.append((["diagnose", d], os.path.join(d, "diagnose_series.csv"), "residual_final [rad]"))
    d = os.path.join(bad, "diag_no_steps")
    shutil.copytree(sample, d)
    with open(os.path.join(sample, "diagnose.json")) as f:
        import json
        doc = json.load(f)
    del doc["steps"][0]["kept"]
    with open(os.path.join(d, "diagnose.json"), "w") as f:
        json.dump(doc, f)
    cases.append((["diagnose", d], os.path.join(d, "diagnose.json"), "steps[0].kept"))
    for args, path, col in cases:
        r = run([WRPLOT] + args + ["--out", os.path.join(tmp, "badout")])
        check(r.returncode == 2 and path in r.stderr and col in r.stderr,
              f"{args[0]} with {os.path.basename(path)} lacking {col}: status 2, message names both "
              f"(status {r.returncode}: {r.stderr.strip()})")
    r = run([WRPLOT, "no-such-figure", free])
    check(r.returncode == 1, f"an unknown figure is a usage error, status 1 (got {r.returncode})")

    # ---- no usable Python --------------------------------------------------------
    nopy = {"WR_PYTHON": os.path.join(tmp, "no-such-python")}
    r = run([WRPLOT, "history", free], env=nopy)
    check(r.returncode == 3 and NO_PYTHON in r.stderr,
          f"launcher without a usable Python: status 3 and the apt-get hint ({r.stderr.strip()})")

    # ---- the CLI's --plot ----------------------------------------------------------
    out = os.path.join(tmp, "cli")
    r = run([CLI, "compare", "cases/system1_free_3pct.yaml", "--out", out, "--plot", "--quiet"] + short)
    pngs = [f for f in ("history.png", "phase.png", "energy.png", "neutral_axis.png")
            if os.path.isfile(os.path.join(out, f))]
    check(r.returncode == 0 and len(pngs) == 4, f"compare --plot exits 0 and draws the figures ({pngs}, "
                                                f"status {r.returncode}: {r.stderr.strip()})")
    out = os.path.join(tmp, "cli_nopy")
    r = run([CLI, "run", "cases/system1_free_3pct.yaml", "--out", out, "--plot", "--quiet"] + short, env=nopy)
    check(r.returncode == 7 and NO_PYTHON in r.stderr and "written" in r.stderr
          and os.path.isfile(os.path.join(out, "winkler_series.csv")),
          f"run --plot without Python: status 7, says why, keeps the CSVs (status {r.returncode})")


def probit_newton(im, y):
    """P = Phi(a + b ln im) by Newton's method on the log-likelihood (a probit
    regression written apart from wrplot's fit): median exp(-a/b), beta 1/b"""
    from scipy.special import ndtr
    from scipy.stats import norm
    x = np.log(im)
    X = np.column_stack([np.ones_like(x), x])
    w = np.array([0.0, 1.0])
    for _ in range(100):
        z = X @ w
        p = np.clip(ndtr(z), 1e-300, 1 - 1e-16)
        q = np.clip(1 - p, 1e-300, 1.0)
        phi = norm.pdf(z)
        g = X.T @ (phi * (y / p - (1 - y) / q))
        # the expected information (Fisher scoring) for the probit link
        W = phi ** 2 / (p * q)
        H = X.T @ (X * W[:, None])
        step = np.linalg.solve(H, g)
        w = w + step
        if np.max(np.abs(step)) < 1e-12:
            break
    return np.exp(-w[0] / w[1]), 1 / w[1], H


def fragility_checks():
    sys.path.insert(0, os.path.join(REPO, "plots"))
    import wrplot
    rng = np.random.default_rng(12345)
    n, med, beta = 4000, 0.4, 0.35
    im = np.exp(rng.uniform(np.log(0.05), np.log(3.0), n))
    from scipy.special import ndtr
    y = (rng.uniform(size=n) < ndtr(np.log(im / med) / beta)).astype(float)
    m_hat, b_hat = wrplot.fragility_mle(im, y)
    m_ref, b_ref, H = probit_newton(im, y)
    # standard errors of (a, b) from the information, carried to ln(median) and beta
    cov = np.linalg.inv(H)
    a, b = -np.log(m_ref) / b_ref, 1 / b_ref
    J = np.array([[-1 / b, a / b ** 2], [0.0, -1 / b ** 2]])  # d(ln median, beta) / d(a, b)
    se = np.sqrt(np.diag(J @ cov @ J.T))
    print(f"     fragility fit: median {m_hat:.5f} (true {med}, probit {m_ref:.5f}, se of ln {se[0]:.4f}), "
          f"beta {b_hat:.5f} (true {beta}, probit {b_ref:.5f}, se {se[1]:.4f})")
    check(abs(np.log(m_hat / med)) < 4 * se[0] and abs(b_hat - beta) < 4 * se[1],
          "fragility_mle recovers a known lognormal's median and beta from 4000 outcomes (within 4 se)")
    check(abs(m_hat / m_ref - 1) < 1e-4 and abs(b_hat / b_ref - 1) < 1e-4,
          "fragility_mle equals a probit regression on ln(im) by Newton's method (1e-4)")
    check(all(np.isnan(wrplot.fragility_mle(im, np.zeros(n)))),
          "fragility_mle gives no fit (NaN) when no run exceeds")
    sep_im, sep_y = np.array([.1, .2, .3, .4, .5, .6]), np.array([0, 0, 0, 1, 1, 1.0])
    check(all(np.isnan(wrplot.fragility_mle(sep_im, sep_y))) and wrplot.separation(sep_im, sep_y) == (0.3, 0.4),
          "fragility_mle gives no fit (NaN) on separated outcomes (no MLE exists), separation names the gap")


if __name__ == "__main__":
    sys.exit(main())
