#!/usr/bin/env python3
"""winkrock figures from winkrock's own CSV/JSON outputs (matplotlib, Agg).

    wrplot FIGURE INPUT... [--out PATH] [--pdf] [--dpi D] [--title T]
    wrplot batch JOBFILE        (one figure's arguments per line)

Run it through the launcher `plots/wrplot`, which picks a Python 3 that has
matplotlib and numpy.  Columns are read by header name (`name [unit]`,
docs/outputs.md), never by position; the axis labels take their units from
the headers.  Exit status: 0 ok, 1 usage, 2 bad input (the message names the
file and the missing column or key).
"""
import argparse
import csv
import json
import os
import re
import sys

import matplotlib
import numpy as np

matplotlib.use("Agg")
plt = None  # matplotlib.pyplot, imported by new_figure(): bad input fails fast


def pyplot():
    global plt
    if plt is None:
        import matplotlib.pyplot
        plt = matplotlib.pyplot
    return plt

EXIT_USAGE = 1
EXIT_INPUT = 2


class InputError(Exception):
    """A file, column or key that a figure needs is missing or unreadable."""


# ---- reading --------------------------------------------------------------

HEADER_RE = re.compile(r"^\s*(.*?)\s*\[(.*)\]\s*$")


class Table:
    """A CSV written by winkrock: header `name [unit]`, numeric rows."""

    def __init__(self, path):
        self.path = path
        try:
            with open(path, newline="") as f:
                header = next(csv.reader(f), None)
        except OSError as e:
            raise InputError(f"{path}: cannot read: {e.strerror}")
        if not header:
            raise InputError(f"{path}: empty file (no header)")
        self.names, self.units = [], []
        for h in header:
            m = HEADER_RE.match(h)
            self.names.append(m.group(1) if m else h.strip())
            self.units.append(m.group(2) if m else "")
        try:
            data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        except ValueError as e:
            raise InputError(f"{path}: not a numeric table: {e}")
        if data.size == 0:
            data = np.zeros((0, len(header)))
        if data.shape[1] != len(header):
            raise InputError(f"{path}: {data.shape[1]} values per row for {len(header)} columns")
        self.data = data

    @property
    def stem(self):
        return os.path.splitext(os.path.basename(self.path))[0]

    def __len__(self):
        return self.data.shape[0]

    def has(self, name):
        return name in self.names

    def _index(self, name, unit=None):
        if name not in self.names:
            want = f"{name} [{unit}]" if unit is not None else name
            raise InputError(f"{self.path}: missing column '{want}'")
        i = self.names.index(name)
        if unit is not None and self.units[i] != unit:
            raise InputError(f"{self.path}: column '{name}' is in [{self.units[i]}], expected [{unit}]")
        return i

    def col(self, name, unit=None):
        """The column called NAME (its unit checked when given)."""
        return self.data[:, self._index(name, unit)]

    def unit(self, name):
        return self.units[self._index(name)]

    def require(self, *names):
        for n in names:
            if isinstance(n, tuple):
                self._index(*n)
            else:
                self._index(n)
        return self


def read_json(path, keys):
    try:
        with open(path) as f:
            doc = json.load(f)
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror}")
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: not JSON: {e}")
    for k in keys:
        if k not in doc:
            raise InputError(f"{path}: missing key '{k}'")
    return doc


# ---- models, labels, styles -------------------------------------------------

# file stem -> legend label and line style; the order is the legend's
MODELS = [
    ("winkler", "Winkler model", dict(color="k", lw=1.4, ls="-")),
    ("winkler-rigid", "Winkler model, rigid column", dict(color="0.45", lw=1.2, ls="-")),
    ("srm", "SRM (Housner, Eq 2-6)", dict(color="tab:red", lw=1.1, ls="--")),
    ("srm-linear", "SRM linearised", dict(color="tab:orange", lw=1.0, ls=":")),
    ("mfrm", "MFRM (Eq 3-24..3-30)", dict(color="tab:blue", lw=1.1, ls="-.")),
    ("srm-cr", "SRM-CR (Eq A-2)", dict(color="tab:red", lw=1.1, ls="--")),
    ("srm-cr-linear", "SRM-CR linearised", dict(color="tab:orange", lw=1.0, ls=":")),
    ("srm-cr-rpt", "SRM-CR with r_PT (Eq 4-16)", dict(color="tab:blue", lw=1.1, ls="-.")),
    ("srm-cr-scor", "SRM-CR, simplified COR", dict(color="tab:green", lw=1.1, ls=(0, (5, 1, 1, 1)))),
]
MODEL_LABEL = {m[0]: m[1] for m in MODELS}
MODEL_STYLE = {m[0]: m[2] for m in MODELS}
MARKERS = {"winkler": "o", "winkler-rigid": "o", "srm": "s", "srm-linear": "v", "mfrm": "^",
           "srm-cr": "s", "srm-cr-linear": "v", "srm-cr-rpt": "^", "srm-cr-scor": "D"}
MEASURED_STYLE = dict(color="0.55", lw=2.6, ls="-", alpha=0.75)

# column name -> symbol for axis labels
SYMBOLS = {
    "t": "time $t$", "theta": r"angular displacement $\theta$",
    "theta_dot": r"angular velocity $\dot\theta$",
    "contact_length": "contact length (neutral-axis depth)",
    "na_edge": "neutral-axis edge", "na_led": "neutral axis (LEDs)", "cop": "centre of pressure",
    "rot_centre": "rotation centre", "base_moment": "base moment", "jack_force": "jack force",
    "quarter_period": "quarter period $T/4$", "theta_peak": r"amplitude $|\theta_{peak}|$",
    "cor": "COR", "dK": r"energy loss $\Delta K$",
    "theta_dot_approach": r"approach velocity $|\dot\theta_{approach}|$",
    "f_pt": "initial post-tensioning $F_{PT}$", "r_pt": "$r_{PT}$", "r_pt_winkler": "$r_{PT}$",
}


def fmt_unit(u):
    if u in ("1", ""):
        return "–"
    return u.replace("*", "·").replace("^2", "²")


def label(table, name, text=None):
    """Axis label: the symbol and the unit from the file's header."""
    return f"{text or SYMBOLS.get(name, name)} [{fmt_unit(table.unit(name))}]"


def case_title(path):
    p = os.path.abspath(path)
    return os.path.basename(p if os.path.isdir(p) else os.path.dirname(p))


def model_of(table):
    return re.sub(r"_series$|_impacts$|_half_cycles$", "", table.stem)


def model_tables(inputs, kind, models=None):
    """Every model's `MODEL_<kind>.csv` in the given folders (or the files
    given directly), in the legend order; MODELS (comma list) keeps those only.
    Returns [(model, label, Table)]."""
    out = []
    keep = [m.strip() for m in models.split(",")] if models and models != "all" else None
    for inp in inputs:
        if os.path.isdir(inp):
            found = [m for m, _, _ in MODELS if os.path.isfile(os.path.join(inp, f"{m}_{kind}.csv"))
                     and (keep is None or m in keep)]
            if not found:
                raise InputError(f"{inp}: no MODEL_{kind}.csv (winkrock run/compare output) in this folder"
                                 + (f" for --models {models}" if keep else ""))
            for m in found:
                out.append((m, os.path.join(inp, f"{m}_{kind}.csv")))
        else:
            out.append((re.sub(rf"_{kind}$", "", os.path.splitext(os.path.basename(inp))[0]), inp))
    res = []
    for m, path in out:
        t = Table(path)
        lab = MODEL_LABEL.get(m, m)
        if m == "winkler" and t.has("q1"):
            lab = "Winkler model, flexible column"
        if len(inputs) > 1:
            lab += f" ({case_title(path)})"
        res.append((m, lab, t))
    return res


def winkler_table(inp, *need):
    path = os.path.join(inp, "winkler_series.csv") if os.path.isdir(inp) else inp
    if not os.path.isfile(path):
        raise InputError(f"{path}: no such file (a Winkler series, `winkrock run` or `compare` output)")
    return Table(path).require(*need)


# ---- figure plumbing --------------------------------------------------------

STYLE = {
    "font.family": "serif", "font.serif": ["DejaVu Serif"], "mathtext.fontset": "dejavuserif",
    "font.size": 9, "axes.titlesize": 10, "axes.labelsize": 9, "legend.fontsize": 8,
    "xtick.direction": "in", "ytick.direction": "in", "xtick.top": True, "ytick.right": True,
    "axes.grid": True, "grid.color": "0.85", "grid.linewidth": 0.6, "legend.framealpha": 0.9,
    "savefig.facecolor": "white", "figure.facecolor": "white",
}

# figure sizes in inches (the tests check the PNGs' pixel sizes: inches x dpi)
SIZE_WIDE = (6.4, 3.6)
SIZE_GRID = (7.2, 5.6)
SIZE_ENERGY = (8.0, 5.6)
SIZE_PHASE = (5.2, 4.4)


def new_figure(size, nrows=1, ncols=1, **kw):
    pyplot().rcParams.update(STYLE)
    fig, ax = plt.subplots(nrows, ncols, figsize=size, layout="constrained", squeeze=False, **kw)
    return fig, ax


def png_path(args, default_dir, name):
    """where save() writes the figure NAME: --out as a .png, or a folder, or DEFAULT_DIR"""
    out = args.out
    if out and out.lower().endswith(".png"):
        return out
    return os.path.join(out or default_dir, name + ".png")


def save(fig, args, default_dir, name):
    png = png_path(args, default_dir, name)
    os.makedirs(os.path.dirname(os.path.abspath(png)), exist_ok=True)
    fig.savefig(png, dpi=args.dpi)
    written = [png]
    if args.pdf:
        pdf = os.path.splitext(png)[0] + ".pdf"
        fig.savefig(pdf)
        written.append(pdf)
    plt.close(fig)
    for w in written:
        print(f"wrote {w}")
    return png


def out_dir_of(inp):
    return inp if os.path.isdir(inp) else os.path.dirname(os.path.abspath(inp))


def finite_span(*arrays):
    v = np.concatenate([np.asarray(a, float).ravel() for a in arrays])
    v = v[np.isfinite(v)]
    return (v.min(), v.max()) if v.size else (0.0, 1.0)


def half_width(t):
    """Half base width b: the neutral-axis edge and the centre of pressure lie
    in [-b, b], and the contact length in full contact is 2b."""
    v = [np.abs(t.col(n)) for n in ("na_edge", "cop") if t.has(n)] + [0.5 * t.col("contact_length")]
    lo, hi = finite_span(*v)
    return hi if hi > 0 else 1.0


def title(ax_or_fig, args, default):
    text = args.title if args.title else default
    if hasattr(ax_or_fig, "suptitle"):
        ax_or_fig.suptitle(text)
    else:
        ax_or_fig.set_title(text)


def tmax_mask(t, args):
    return t <= args.tmax if args.tmax else np.ones_like(t, bool)


def read_measured(path):
    return Table(path).require(("t", "s"), ("theta", "rad"))


# ---- figures ----------------------------------------------------------------

def fig_history(args):
    """Angular displacement time history: Winkler vs the SRM family (and a
    measured record) (thesis Fig 3-9, 3-14, 3-15, 4-17, 4-18)."""
    runs = model_tables(args.inputs, "series", args.models)
    fig, ax = new_figure(SIZE_WIDE)
    ax = ax[0, 0]
    if args.measured:
        m = read_measured(args.measured)
        k = tmax_mask(m.col("t"), args)
        ax.plot(m.col("t")[k], m.col("theta")[k], label=args.measured_label, **MEASURED_STYLE)
    for model, lab, t in runs:
        t.require(("t", "s"), ("theta", "rad"))
        k = tmax_mask(t.col("t"), args)
        ax.plot(t.col("t")[k], t.col("theta")[k], label=lab, **MODEL_STYLE.get(model, {}))
    t0 = runs[0][2]
    ax.axhline(0, color="0.3", lw=0.6)
    ax.set_xlabel(label(t0, "t"))
    ax.set_ylabel(label(t0, "theta"))
    ax.set_xlim(left=0)
    ax.legend(loc="upper right", ncol=2 if len(runs) > 3 else 1)
    title(ax, args, f"Angular displacement — {case_title(args.inputs[0])}")
    return save(fig, args, out_dir_of(args.inputs[0]), "history")


def fig_phase(args):
    """Phase diagram: angular velocity vs angular displacement (Fig 3-18..3-20, 4-19)."""
    # all models on one diagram do not read: by default the Winkler model(s)
    # and the family's rigid model (--models all for every one)
    runs = model_tables(args.inputs, "series", args.models or "winkler,winkler-rigid,srm,srm-cr")
    fig, ax = new_figure(SIZE_PHASE)
    ax = ax[0, 0]
    if args.measured:
        m = read_measured(args.measured)
        if m.has("theta_dot"):
            ax.plot(m.col("theta"), m.col("theta_dot"), label=args.measured_label, **MEASURED_STYLE)
    for model, lab, t in runs:
        t.require(("t", "s"), ("theta", "rad"), ("theta_dot", "rad/s"))
        k = tmax_mask(t.col("t"), args)
        st = dict(MODEL_STYLE.get(model, {}))
        st["lw"] = 0.9 * st.get("lw", 1.0)
        ax.plot(t.col("theta")[k], t.col("theta_dot")[k], label=lab, **st)
    t0 = runs[0][2]
    ax.axhline(0, color="0.3", lw=0.6)
    ax.axvline(0, color="0.3", lw=0.6)
    ax.set_xlabel(label(t0, "theta"))
    ax.set_ylabel(label(t0, "theta_dot"))
    ax.legend(loc="upper right")
    title(ax, args, f"Phase diagram — {case_title(args.inputs[0])}")
    return save(fig, args, out_dir_of(args.inputs[0]), "phase")


def fig_neutral_axis(args):
    """Neutral-axis depth and rotation centre vs time and vs theta (Fig 3-37, 4-11)."""
    inp = args.inputs[0]
    t = winkler_table(inp, ("t", "s"), ("theta", "rad"), "contact_length", "na_edge", "rot_centre")
    push = Table(args.pushover).require(("theta", "rad"), "contact_length", "na_edge", "rot_centre") \
        if args.pushover else None
    b = half_width(t)
    tt, th = t.col("t"), t.col("theta")
    k = tmax_mask(tt, args)
    fig, ax = new_figure(SIZE_GRID, 2, 2)
    pos = [("na_edge", "neutral-axis edge", dict(color="k", lw=1.1)),
           ("na_led", "neutral axis from the bottom LEDs", dict(color="tab:blue", lw=0.9, ls="--")),
           ("rot_centre", "rotation centre", dict(color="tab:red", lw=0.8, ls="-", alpha=0.8))]
    for j, (x, xl) in enumerate([(tt, label(t, "t")), (th, label(t, "theta"))]):
        a = ax[0, j]
        a.plot(x[k], t.col("contact_length")[k], color="k", lw=1.1, label="Winkler model, dynamic")
        if push is not None and j == 1:
            a.plot(push.col("theta"), push.col("contact_length"), color="tab:green", lw=1.6, ls="--",
                   label="pushover (static)")
        # log scale: the depth spans the pad's full 2b at impact down to a few
        # hundredths of b while rocking on a corner
        a.set_yscale("log")
        cl = t.col("contact_length")[k]
        cl = cl[np.isfinite(cl) & (cl > 0)]
        a.set_ylim(0.5 * cl.min() if cl.size else 1e-3 * b, 3.0 * b)
        a.axhline(2 * b, color="0.4", lw=0.7, ls=":", label="full base, 2b")
        a.set_ylabel(label(t, "contact_length"))
        a.set_xlabel(xl)
        a.legend(loc="upper right", fontsize=7)
        a = ax[1, j]
        for name, lab, st in pos:
            if t.has(name):
                a.plot(x[k], t.col(name)[k], label=lab, **st)
        if push is not None and j == 1:
            a.plot(push.col("theta"), push.col("na_edge"), color="tab:green", lw=1.6, ls="--",
                   label="pushover neutral-axis edge")
        for s in (-b, b):
            a.axhline(s, color="0.4", lw=0.7, ls=":", label="base corners, $\\pm b$" if s > 0 else None)
        a.set_ylim(-1.6 * b, 1.6 * b)
        a.set_ylabel(f"position along the base $s$ [{fmt_unit(t.unit('na_edge'))}]")
        a.set_xlabel(xl)
        a.legend(loc="upper right", fontsize=7)
    ax[0, 0].set_title("vs time")
    ax[0, 1].set_title(r"vs $\theta$")
    title(fig, args, f"Neutral axis and rotation centre — {case_title(inp)}")
    return save(fig, args, out_dir_of(inp), "neutral_axis")


def tendon_ids(t, prefix="tendon"):
    ids = sorted({int(m.group(1)) for n in t.names for m in [re.match(rf"{prefix}(\d+)_force$", n)] if m})
    if not ids:
        raise InputError(f"{t.path}: missing column 'tendon1_force' (a case with tendons)")
    return ids


def rigid_b(elong, rpt, theta):
    """b from r_PT = elongation / (b |theta|) (docs/outputs.md)."""
    with np.errstate(invalid="ignore", divide="ignore"):
        b = elong / (rpt * np.abs(theta))
    b = b[np.isfinite(b) & (b > 0)]
    return float(np.median(b)) if b.size else None


def fig_tendon(args):
    """Tendon force and elongation vs theta (Fig 4-13), dynamic run and/or pushover."""
    curves = []  # (label, theta, force, elong, rpt, style, table)
    if args.inputs:
        t = winkler_table(args.inputs[0], ("t", "s"), ("theta", "rad"))
        k = tmax_mask(t.col("t"), args)
        ids = tendon_ids(t)
        for j in ids:
            t.require(f"tendon{j}_force", f"tendon{j}_elong")
            lab = "Winkler model, dynamic" + (f" (tendon {j})" if len(ids) > 1 else "")
            curves.append((lab, t.col("theta")[k], t.col(f"tendon{j}_force")[k],
                           t.col(f"tendon{j}_elong")[k],
                           t.col(f"tendon{j}_rpt")[k] if t.has(f"tendon{j}_rpt") else None,
                           dict(color="k", lw=0.9), t))
    if args.pushover:
        p = Table(args.pushover).require(("theta", "rad"), "tendon_force", "tendon_elong", ("r_pt", "1"))
        curves.append(("pushover (static)", p.col("theta"), p.col("tendon_force"), p.col("tendon_elong"),
                       p.col("r_pt"), dict(color="tab:green", lw=1.8, ls="--"), p))
    if not curves:
        raise InputError("tendon: give a Winkler series (folder or CSV) and/or --pushover pushover.csv")
    fig, ax = new_figure(SIZE_WIDE, 1, 2)
    t0 = curves[0][6]
    fname = [n for n in t0.names if n.endswith("_force")][0]
    ename = [n for n in t0.names if n.endswith("_elong")][0]
    b = None
    for lab, th, f, e, r, st, _ in curves:
        ax[0, 0].plot(th, f, label=lab, **st)
        ax[0, 1].plot(th, e, label=lab, **st)
        if r is not None and b is None:
            b = rigid_b(e, r, th)
    if b:
        lo, hi = finite_span(*[c[1] for c in curves])
        x = np.linspace(lo, hi, 200)
        ax[0, 1].plot(x, b * np.abs(x), color="tab:red", lw=0.9, ls=":",
                      label=r"rigid corner $b|\theta|$ (Eq 4-10)")
    ax[0, 0].set_ylabel(f"tendon force $F$ [{fmt_unit(t0.unit(fname))}]")
    ax[0, 1].set_ylabel(f"tendon elongation [{fmt_unit(t0.unit(ename))}]")
    for a in ax[0]:
        a.set_xlabel(label(t0, "theta"))
        a.legend(loc="upper center", fontsize=7)
    title(fig, args, f"Post-tensioning tendon — {case_title(args.inputs[0] if args.inputs else args.pushover)}")
    return save(fig, args, out_dir_of(args.inputs[0] if args.inputs else args.pushover), "tendon")


def fig_rpt(args):
    """r_PT vs F_PT (Fig 4-16) from `winkrock predict` tables, one curve per drift."""
    fig, ax = new_figure(SIZE_WIDE)
    ax = ax[0, 0]
    labels = args.labels.split(",") if args.labels else []
    colors = ["k", "tab:blue", "tab:red", "tab:green", "tab:purple", "tab:orange"]
    markers = ["o", "s", "^", "D", "v", "P"]
    ci = 0
    t0 = None
    for i, inp in enumerate(args.inputs):
        path = os.path.join(inp, "predict.csv") if os.path.isdir(inp) else inp
        t = Table(path).require("f_pt", ("drift", "1"), ("r_pt_winkler", "1"))
        t0 = t0 or t
        name = labels[i] if i < len(labels) else (case_title(path) if len(args.inputs) > 1 else "")
        drift = t.col("drift")
        for j, d in enumerate(np.unique(np.round(drift, 6))):
            sel = np.isclose(drift, d)
            o = np.argsort(t.col("f_pt")[sel])
            f = t.col("f_pt")[sel][o]
            c, mk = colors[ci % len(colors)], markers[j % len(markers)]
            lab = f"{name + ', ' if name else ''}drift {100 * d:g}%"
            ax.plot(f, t.col("r_pt_winkler")[sel][o], color=c, marker=mk, lw=1.1, label=f"{lab}: Winkler")
            if t.has("r_pt_rigid_geometry"):
                ax.plot(f, t.col("r_pt_rigid_geometry")[sel][o], color=c, marker=mk, mfc="none",
                        lw=0.8, ls="--", label=f"{lab}: rigid column, same strand")
            ci += 1
    ax.set_xlabel(label(t0, "f_pt"))
    ax.set_ylabel(r"$r_{PT}$ = elongation / ($b\,\theta$) [–]")
    ax.legend(fontsize=7, ncol=2, loc="best")
    title(ax, args, r"$r_{PT}$ vs $F_{PT}$ (Eq 4-16, cf. Fig 4-16)")
    return save(fig, args, out_dir_of(args.inputs[0]), "rpt_fpt")


def fig_quarter_period(args):
    """Quarter period vs amplitude (Fig 3-11, 4-14)."""
    runs = model_tables(args.inputs, "half_cycles", args.models)
    fig, ax = new_figure(SIZE_WIDE)
    ax = ax[0, 0]
    for model, lab, t in runs:
        t.require(("theta_peak", "rad"), ("quarter_period", "s"))
        st = MODEL_STYLE.get(model, {})
        ax.plot(np.abs(t.col("theta_peak")), t.col("quarter_period"), marker=MARKERS.get(model, "o"),
                ms=4, color=st.get("color"), ls=st.get("ls", "-"), lw=0.9, label=lab)
    t0 = runs[0][2]
    ax.set_xlabel(label(t0, "theta_peak"))
    ax.set_ylabel(label(t0, "quarter_period"))
    ax.set_xlim(left=0)
    ax.legend(loc="best")
    title(ax, args, f"Quarter period vs amplitude — {case_title(args.inputs[0])}")
    return save(fig, args, out_dir_of(args.inputs[0]), "quarter_period")


def fig_impacts(args):
    """COR and energy loss dK vs approach velocity (Fig 3-26, 4-21)."""
    runs = model_tables(args.inputs, "impacts", args.models)
    fig, ax = new_figure(SIZE_WIDE, 1, 2)
    for model, lab, t in runs:
        t.require(("theta_dot_approach", "rad/s"), ("cor", "1"), "dK")
        v = np.abs(t.col("theta_dot_approach"))
        st = MODEL_STYLE.get(model, {})
        kw = dict(marker=MARKERS.get(model, "o"), ms=4, color=st.get("color"), ls="none", label=lab)
        ax[0, 0].plot(v, t.col("cor"), **kw)
        ax[0, 1].plot(v, t.col("dK"), **kw)
    t0 = runs[0][2]
    ax[0, 0].set_ylabel(label(t0, "cor", r"COR $= (\dot\theta_{depart}/\dot\theta_{approach})^2$"))
    ax[0, 1].set_ylabel(label(t0, "dK"))
    for a in ax[0]:
        a.set_xlabel(label(t0, "theta_dot_approach"))
        a.set_xlim(left=0)
    ax[0, 1].legend(loc="best", fontsize=7)
    title(fig, args, f"Impacts (Eq 3-4, 3-15) — {case_title(args.inputs[0])}")
    return save(fig, args, out_dir_of(args.inputs[0]), "impacts")


ENERGY_TERMS = [("E_kinetic", "kinetic"), ("E_gravity", "gravity potential"),
                ("E_spring_n", "pad springs, normal"), ("E_spring_t", "pad springs, tangential"),
                ("E_tendon", "tendon strain"), ("E_modal", "column bending (modal)"),
                ("E_attached", "attached mass's connection")]
DISSIPATION = [("D_pad", "pad dashpots", "tab:blue"), ("D_friction", "friction and tangential dashpots", "tab:orange"),
               ("D_body", "body (Rayleigh)", "tab:green"), ("D_yield", "tendon yielding", "tab:red"),
               ("D_modal", "modal damping", "tab:purple"),
               ("D_attached", "attached mass's connection", "tab:brown"),
               ("D_falling", "falling damping (MFRM form)", "tab:gray")]


def fig_energy(args):
    """Energy content and dissipation channels vs time (Fig 3-21..3-24, A-8)."""
    inp = args.inputs[0]
    t = winkler_table(inp, ("t", "s"), "E_kinetic", "E_gravity", "E_spring_n", "E_total", "D_pad")
    tt = t.col("t")
    k = tmax_mask(tt, args)
    scale = np.nanmax(np.abs(t.col("E_total"))) or 1.0

    def live(name):
        return t.has(name) and np.nanmax(np.abs(t.col(name)[k])) > 1e-6 * scale

    fig, ax = new_figure(SIZE_ENERGY, 2, 1, sharex=True)
    a = ax[0, 0]
    cols = ["tab:blue", "tab:red", "tab:green", "tab:olive", "tab:purple", "tab:brown", "tab:cyan"]
    for (name, lab), c in zip(ENERGY_TERMS, cols):
        if live(name):
            a.plot(tt[k], t.col(name)[k], color=c, lw=0.9, label=lab)
    a.plot(tt[k], t.col("E_total")[k], color="k", lw=1.5, label="total, Winkler model")
    srm = None
    for m in ("srm", "srm-cr"):
        p = os.path.join(out_dir_of(inp), f"{m}_series.csv")
        if os.path.isdir(inp) and os.path.isfile(p):
            srm = (m, Table(p).require(("t", "s"), "energy"))
            break
    if srm:
        ks = tmax_mask(srm[1].col("t"), args)
        a.step(srm[1].col("t")[ks], srm[1].col("energy")[ks], where="post", color="tab:red", lw=1.1,
               ls="--", label=f"total, {MODEL_LABEL[srm[0]]} (K + U)")
    a.set_ylabel(label(t, "E_total", "energy relative to rest"))
    a.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7)
    a.set_title("energy content")
    a = ax[1, 0]
    chans = [(n, lab, c) for n, lab, c in DISSIPATION if live(n)]
    if chans:
        a.stackplot(tt[k], *[t.col(n)[k] for n, _, _ in chans], labels=[lab for _, lab, _ in chans],
                    colors=[c for _, _, c in chans], alpha=0.75)
    dsum = sum(t.col(n) for n, _, _ in DISSIPATION if t.has(n))
    a.plot(tt[k], (t.col("E_total") + dsum)[k], color="k", lw=1.2, ls="--",
           label="total + dissipated (= released energy)")
    a.set_ylabel(label(t, "D_pad", "energy dissipated so far"))
    a.set_xlabel(label(t, "t"))
    a.set_xlim(tt[k][0] if k.any() else 0, tt[k][-1] if k.any() else 1)
    a.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7)
    a.set_title("dissipation channels (stacked)")
    title(fig, args, f"Energy — {case_title(inp)}")
    return save(fig, args, out_dir_of(inp), "energy")


def fig_pushover(args):
    """Static pushover: base moment, contact length, neutral axis, r_PT vs theta (Fig 4-11, 4-13)."""
    path = os.path.join(args.inputs[0], "pushover.csv") if os.path.isdir(args.inputs[0]) else args.inputs[0]
    p = Table(path).require(("theta", "rad"), "base_moment", "contact_length", "na_edge", "cop")
    th = p.col("theta")
    fig, ax = new_figure(SIZE_GRID, 2, 2)
    ax[0, 0].plot(th, p.col("base_moment"), color="k", lw=1.2)
    ax[0, 0].set_ylabel(label(p, "base_moment"))
    ax[0, 1].plot(th, p.col("contact_length"), color="k", lw=1.2)
    ax[0, 1].set_ylabel(label(p, "contact_length"))
    ax[1, 0].plot(th, p.col("na_edge"), color="k", lw=1.2, label="neutral-axis edge")
    ax[1, 0].plot(th, p.col("cop"), color="tab:red", lw=1.0, ls="--", label="centre of pressure")
    if p.has("rot_centre"):
        ax[1, 0].plot(th, p.col("rot_centre"), color="tab:blue", lw=1.0, ls="-.", label="rotation centre")
    ax[1, 0].set_ylabel(f"position along the base $s$ [{fmt_unit(p.unit('na_edge'))}]")
    ax[1, 0].legend(loc="best", fontsize=7)
    tendon = p.has("r_pt") and np.isfinite(p.col("r_pt")).any()
    if tendon:
        ax[1, 1].plot(th, p.col("r_pt"), color="k", lw=1.2)
        ax[1, 1].set_ylabel(r"$r_{PT}$ = elongation / ($b\,\theta$) [–]")
    else:
        p.require("jack_force")
        ax[1, 1].plot(th, p.col("jack_force"), color="k", lw=1.2)
        ax[1, 1].set_ylabel(label(p, "jack_force", "jack force (top)"))
    for a in ax.ravel():
        a.set_xlabel(label(p, "theta"))
    title(fig, args, f"Pushover (static, jack at the top) — {case_title(path)}")
    return save(fig, args, out_dir_of(path), "pushover")


def spectrum_cells(inp):
    """(model, freq_ratio, accel_ratio, max_theta_over_alpha, overturned, after_impact) per model, from
    `winkrock spectrum`'s spectrum_MODEL.csv files or a pulse-grid sweep's runs.csv"""
    sweep = os.path.join(inp, "runs.csv") if os.path.isdir(inp) else inp
    files = []
    if os.path.isdir(inp):
        for m in ("srm", "srm-linear", "winkler"):
            f = os.path.join(inp, f"spectrum_{m}.csv")
            if os.path.exists(f):
                files.append((m, f))
    elif not os.path.basename(inp) == "runs.csv":
        files.append((os.path.basename(inp)[len("spectrum_"):-4] if os.path.basename(inp).startswith("spectrum_")
                      else "model", inp))
    out = []
    for m, f in files:
        t = Table(f).require("freq_ratio", "accel_ratio", "max_theta_over_alpha", "overturned",
                             "overturned_after_impact")
        out.append((m, t.col("freq_ratio"), t.col("accel_ratio"), t.col("max_theta_over_alpha"), t.col("overturned"),
                    t.col("overturned_after_impact")))
    if not files and os.path.isfile(sweep):
        r = Runs(sweep)
        model, st = r.text("model"), r.text("status")
        fr, ar = r.col("pulse.freq_ratio"), r.col("pulse.accel_ratio")
        pk, ov, oi = r.col("max_theta_over_alpha"), r.col("overturned"), r.col("overturned_after_impact")
        done = np.isin(st, ["WR_OK", "WR_OVERTURNED"])
        order = {"srm": 0, "srm-linear": 1, "winkler": 2}
        for m in sorted(set(model[done]), key=lambda x: order.get(x, 9)):
            k = done & (model == m)
            out.append((m, fr[k], ar[k], pk[k], ov[k], oi[k]))
    if not out:
        raise InputError(f"{inp}: no spectrum_MODEL.csv and no pulse-grid runs.csv in this folder")
    return out


def fig_spectrum(args):
    """Overturning spectrum under a pulse: the cells of `winkrock spectrum`, or of a sweep
    that varies pulse.freq_ratio and pulse.accel_ratio (Zhang & Makris 2001, thesis Fig 1-4)."""
    inp = args.inputs[0]
    cells = spectrum_cells(inp)
    fig, axs = new_figure(SIZE_WIDE)
    ax = axs[0, 0]
    style = {"srm": ("tab:gray", "SRM"), "srm-linear": ("tab:gray", "linear SRM"), "winkler": ("k", "Winkler")}
    for k, (m, fr, ar, pk, ov, oi) in enumerate(cells):
        col, lab = style.get(m, ("tab:blue", m))
        safe = ov == 0
        if k == 0:
            sc = ax.scatter(fr[safe], ar[safe], c=np.minimum(pk[safe], 1.5), cmap="viridis",
                            vmin=0, vmax=1.5, s=18, marker="s", label=f"{lab}: safe (colour: max |theta|/alpha)")
            fig.colorbar(sc, ax=ax, label=r"max $|\theta|/\alpha$ (safe cells)")
            ax.scatter(fr[(ov == 1) & (oi == 0)], ar[(ov == 1) & (oi == 0)], marker="x", color=col, s=16,
                       label=f"{lab}: overturned, no impact")
            ax.scatter(fr[oi == 1], ar[oi == 1], marker="+", color="tab:red", s=22, label=f"{lab}: overturned after an impact")
        # the boundary: per frequency the least acceleration that overturns
        fs = np.unique(fr)
        bnd = [ar[(fr == f0) & (ov == 1)].min() if ((fr == f0) & (ov == 1)).any() else np.nan for f0 in fs]
        ax.plot(fs, bnd, color=col, lw=1.4, ls="-" if m == "winkler" else "--",
                label=f"{lab}: least overturning a_p")
    ax.set_xscale("log")
    ax.set_xlabel(r"pulse frequency ratio $\omega_p / p$")
    ax.set_ylabel(r"pulse acceleration $a_p / (g \tan\alpha)$")
    ax.legend(loc="upper left", fontsize=6)
    title(fig, args, f"Overturning spectrum — {os.path.basename(os.path.normpath(inp))}")
    return save(fig, args, inp if os.path.isdir(inp) else os.path.dirname(inp) or ".", "spectrum")


def value_text(step):
    u = str(step["unit"])
    return f"{float(step['value']):.4g}" + ("" if u in ("", "1") else f" {fmt_unit(u)}")


DIAG_KEYS = ["data", "case", "steps", "error_before", "error_after"]
STEP_KEYS = ["effect", "evidence", "error_before", "error_after", "value", "unit", "kept"]


def fig_diagnose(args):
    """The diagnose report: data, fitted declared model, residual, and the model
    with the found effect (diagnose.json + diagnose_series.csv)."""
    inp = args.inputs[0]
    jpath = os.path.join(inp, "diagnose.json") if os.path.isdir(inp) else inp
    folder = os.path.dirname(os.path.abspath(jpath))
    doc = read_json(jpath, DIAG_KEYS)
    for i, s in enumerate(doc["steps"]):
        for key in STEP_KEYS:
            if key not in s:
                raise InputError(f"{jpath}: missing key 'steps[{i}].{key}'")
    t = Table(os.path.join(folder, "diagnose_series.csv")).require(
        ("t", "s"), ("theta_data", "rad"), ("theta_declared", "rad"), ("theta_final", "rad"),
        ("residual_declared", "rad"), ("residual_final", "rad"))
    found = [s for s in doc["steps"] if s["kept"]]
    final_lab = "with " + ", ".join(f"{s['effect']} = {value_text(s)}" for s in found) \
        if found else "final (no effect kept)"
    pyplot().rcParams.update(STYLE)
    fig = plt.figure(figsize=SIZE_GRID, layout="constrained")
    gs = fig.add_gridspec(2, 2, width_ratios=[2.0, 1.15], height_ratios=[1.6, 1])
    a0 = fig.add_subplot(gs[0, 0])
    a1 = fig.add_subplot(gs[1, 0], sharex=a0)
    a2 = fig.add_subplot(gs[:, 1])
    tt = t.col("t")
    a0.plot(tt, t.col("theta_data"), label=f"data: {os.path.basename(str(doc['data']))}", **MEASURED_STYLE)
    a0.plot(tt, t.col("theta_declared"), color="tab:red", lw=1.0, ls="--", label="declared model, fitted")
    a0.plot(tt, t.col("theta_final"), color="k", lw=1.1, label=final_lab)
    a0.set_ylabel(label(t, "theta_data", r"$\theta$"))
    a0.legend(loc="best", fontsize=7)
    a0.set_title("data and models")
    a1.plot(tt, t.col("residual_declared"), color="tab:red", lw=0.9, ls="--", label="declared model")
    a1.plot(tt, t.col("residual_final"), color="k", lw=0.9, label="with the found effect")
    a1.axhline(0, color="0.3", lw=0.6)
    a1.set_ylabel(label(t, "residual_declared", "residual (data − model)"))
    a1.set_xlabel(label(t, "t"))
    a1.legend(loc="upper right", fontsize=7)
    steps = doc["steps"]
    y = np.arange(len(steps))[::-1]
    eb = np.array([float(s["error_before"]) for s in steps])
    ea = np.array([float(s["error_after"]) for s in steps])
    a2.barh(y + 0.18, eb, height=0.34, color="0.75", label="before")
    a2.barh(y - 0.18, ea, height=0.34, color=["k" if s["kept"] else "tab:red" for s in steps],
            label="after (black: kept, red: rejected)")
    a2.set_yticks(y, [f"{s['effect']}\n{value_text(s)}" for s in steps], fontsize=7)
    a2.set_xlabel("fit error (diagnose.json)")
    a2.grid(axis="y", visible=False)
    a2.legend(loc="lower right", fontsize=7)
    a2.set_title("steps, in order")
    title(fig, args, f"Diagnose — {doc['case']} vs {os.path.basename(str(doc['data']))}\n"
                     f"fit error {float(doc['error_before']):.3g} → {float(doc['error_after']):.3g}")
    return save(fig, args, folder, "diagnose")


# ---- sweeps: IDA curves and fragility (issue 15; docs/sweep.md) --------------

class Runs:
    """A sweep's runs.csv: text columns (id, model, record, status, message) and
    numeric ones (`name [unit]`), read by header name."""

    TEXT = ("id", "model", "record", "status", "message")

    def __init__(self, path):
        if os.path.isdir(path):
            path = os.path.join(path, "runs.csv")
        self.path = path
        try:
            with open(path, newline="") as f:
                rows = list(csv.reader(f))
        except OSError as e:
            raise InputError(f"{path}: cannot read: {e.strerror}")
        if not rows:
            raise InputError(f"{path}: empty file (no header)")
        self.names, self.units = [], []
        for h in rows[0]:
            m = HEADER_RE.match(h)
            self.names.append(m.group(1) if m else h.strip())
            self.units.append(m.group(2) if m else "")
        for n in ("model", "record", "status"):
            if n not in self.names:
                raise InputError(f"{path}: missing column '{n}' (not a winkrock sweep table)")
        self.rows = [r for r in rows[1:] if len(r) == len(rows[0])]
        if len(self.rows) != len(rows) - 1:
            raise InputError(f"{path}: {len(rows) - 1 - len(self.rows)} rows with another number of fields")

    def text(self, name):
        return np.array([r[self._index(name)] for r in self.rows], dtype=object)

    def col(self, name):
        i = self._index(name)
        try:
            return np.array([float(r[i]) for r in self.rows])
        except ValueError:
            raise InputError(f"{self.path}: column '{name}' is not numeric")

    def unit(self, name):
        return self.units[self._index(name)]

    def _index(self, name):
        if name not in self.names:
            raise InputError(f"{self.path}: missing column '{name}' (in the spec's metrics: list?)")
        return self.names.index(name)


def fragility_mle(im, y):
    """Lognormal fragility P(y = 1 | im) = Phi(ln(im / median) / beta) fitted by
    maximum likelihood to Bernoulli outcomes y (one per run; Baker 2015,
    Earthquake Spectra 31(1)).  Returns (median, beta); (nan, nan) when every
    outcome is alike, when the outcomes are separated (every exceedance at a
    higher im than every non-exceedance: the likelihood grows without bound as
    beta -> 0, so no estimate exists; `separation` gives the gap), or when an im
    is not positive."""
    from scipy.optimize import minimize
    from scipy.special import log_ndtr
    im, y = np.asarray(im, float), np.asarray(y, float)
    if im.size == 0 or not np.all(im > 0) or y.min() == y.max() or separation(im, y) is not None:
        return float("nan"), float("nan")
    x = np.log(im)

    def nll(p):
        z = (x - p[0]) / np.exp(p[1])
        return -(np.sum(y * log_ndtr(z)) + np.sum((1 - y) * log_ndtr(-z)))

    # start: the im where the outcomes switch, the spread of the log im
    mu0 = 0.5 * (x[y == 1].min() + x[y == 0].max()) if (y == 1).any() else x.mean()
    best = None
    for lb0 in (np.log(0.2), np.log(0.6), np.log(1.5)):
        r = minimize(nll, [mu0, lb0], method="L-BFGS-B", bounds=[(x.min() - 5, x.max() + 5), (np.log(1e-3), np.log(20))])
        if best is None or r.fun < best.fun:
            best = r
    return float(np.exp(best.x[0])), float(np.exp(best.x[1]))


def separation(im, y):
    """(highest im without, lowest im with an exceedance) when the outcomes are
    completely separated by the im, else None"""
    im, y = np.asarray(im, float), np.asarray(y, float)
    if im.size == 0 or y.min() == y.max():
        return None
    lo, hi = im[y == 0].max(), im[y == 1].min()
    return (float(lo), float(hi)) if lo < hi else None


def vary_columns(runs):
    """the sweep's varied parameters: the columns between pga and status"""
    i, j = runs.names.index("pga") if "pga" in runs.names else 4, runs.names.index("status")
    return runs.names[i + 1:j]


def vary_groups(runs, sel, max_groups=6):
    """[(label, mask)] of the runs in sel by their varied values: one group per
    point of a grid (up to max_groups), else one pooled group (a Latin
    hypercube's samples, or a long grid: the spread of vary is then part of the
    fragility)"""
    cols = vary_columns(runs)
    if not cols:
        return [("", sel)]
    vals = np.column_stack([runs.col(c) for c in cols])
    keys = sorted({tuple(v) for v in vals[sel]})
    if len(keys) > max_groups:
        return [(f" (pooled over {len(keys)} points of {', '.join(cols)})", sel)]
    out = []
    for k in keys:
        m = sel & np.all(vals == np.array(k), axis=1)
        out.append((" (" + ", ".join(f"{c} = {v:g}" for c, v in zip(cols, k)) + ")", m))
    return out


def sweep_outcomes(runs, args):
    """(model, record, im, exceeded) of the runs that finished; the failed ones counted."""
    model, rec, st = runs.text("model"), runs.text("record"), runs.text("status")
    im_name = "pga" if args.im == "pga" else "scale"
    im = runs.col(im_name)
    over = runs.col("overturned")
    if args.limit is not None:
        exceeded = (over == 1) | (runs.col("max_theta_over_alpha") > args.limit)
    else:
        exceeded = over == 1
    ok = np.isin(st, ["WR_OK", "WR_OVERTURNED"]) & np.isfinite(im) & (im > 0)
    return model, rec, im, exceeded, ok, im_name


def fig_ida(args):
    """IDA curves of a sweep: per record, max |theta|/alpha against the intensity (runs.csv)."""
    runs = Runs(args.inputs[0])
    model, rec, im, _, ok, im_name = sweep_outcomes(runs, args)
    peak, over = runs.col("max_theta_over_alpha"), runs.col("overturned")
    models = [m for m in dict.fromkeys(model[ok])]
    if not models:
        raise InputError(f"{runs.path}: no finished runs")
    fig, ax = new_figure(SIZE_WIDE, 1, len(models), sharey=True)
    top = 1.6
    for k, m in enumerate(models):
        a = ax[0, k]
        cols = vary_columns(runs)
        vals = np.column_stack([runs.col(c) for c in cols]) if cols else np.zeros((len(rec), 0))
        curves = sorted({(r,) + tuple(v) for r, v in zip(rec[ok & (model == m)], vals[ok & (model == m)])})
        for key in curves:
            sel = ok & (model == m) & (rec == key[0]) & np.all(vals == np.array(key[1:], float), axis=1)
            o = np.argsort(im[sel])
            x, yy, ov = im[sel][o], np.where(over[sel][o] == 1, top, np.minimum(peak[sel][o], top)), over[sel][o]
            # a curve ends where the body first overturns
            first = np.argmax(ov == 1) if (ov == 1).any() else len(x)
            a.plot(x[:first + 1], yy[:first + 1], color="0.35", lw=0.6, alpha=0.7)
            if (ov == 1).any():
                a.plot(x[ov == 1][:1], [top], "x", color="tab:red", ms=3)
        a.axhline(1.0, color="k", lw=0.6, ls=":")
        a.set_title(f"{m}: {len(set(rec[ok & (model == m)]))} records", fontsize=8)
        a.set_xlabel(f"{im_name} [{fmt_unit(runs.unit(im_name))}]")
        a.set_ylim(0, top * 1.05)
    ax[0, 0].set_ylabel(r"max $|\theta|/\alpha$ (x: overturned, drawn at the top)")
    title(fig, args, f"IDA curves — {os.path.basename(os.path.dirname(os.path.abspath(runs.path)))}")
    return save(fig, args, out_dir_of(runs.path), "ida")


def fig_fragility(args):
    """Fragility of a sweep: the fraction of runs that overturn (or pass --limit)
    against the intensity, with a lognormal fitted by maximum likelihood and a
    bootstrap band over the records (runs.csv; writes fragility.csv)."""
    runs = Runs(args.inputs[0])
    model, rec, im, exc, ok, im_name = sweep_outcomes(runs, args)
    models = [m for m in dict.fromkeys(model[ok])]
    if not models:
        raise InputError(f"{runs.path}: no finished runs")
    what = "overturned" if args.limit is None else f"overturned or max |theta|/alpha > {args.limit:g}"
    rng = np.random.default_rng(1)
    fig, ax = new_figure(SIZE_WIDE)
    a = ax[0, 0]
    colours = ["k", "tab:red", "tab:blue", "tab:green", "tab:purple"]
    xs = np.geomspace(im[ok].min(), im[ok].max(), 200)
    lines = [f"model,{im_name}_median [{runs.unit(im_name)}],beta [1],median_5pct [{runs.unit(im_name)}],median_95pct [{runs.unit(im_name)}],"
             f"runs [1],records [1],exceeded [1],failed_runs [1],note"]
    groups = [(m, lab, g) for m in models for lab, g in vary_groups(runs, ok & (model == m))]
    for k, (m, vlab, sel) in enumerate(groups):
        x, y, rr = im[sel], exc[sel].astype(float), rec[sel]
        name = m + vlab
        med, beta = fragility_mle(x, y)
        col = colours[k % len(colours)]
        # the empirical fraction in bins of equal counts of the intensity
        nb = max(3, min(10, len(x) // 20))
        edges = np.quantile(x, np.linspace(0, 1, nb + 1))
        idx = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, nb - 1)
        bx = [np.exp(np.mean(np.log(x[idx == b]))) for b in range(nb) if (idx == b).any()]
        by = [y[idx == b].mean() for b in range(nb) if (idx == b).any()]
        a.plot(bx, by, "o", color=col, ms=3.5, mfc="none", label=f"{name}: fraction of runs ({len(x)})")
        lo_m = hi_m = float("nan")
        dropped, note = 0, ""
        gap = separation(x, y)
        if gap is not None:
            note = f"separated: every exceedance above every non-exceedance ({gap[0]:.4g} .. {gap[1]:.4g}); no lognormal fit"
            a.axvspan(gap[0], gap[1], color=col, alpha=0.15, lw=0, label=f"{name}: separated, no fit")
        elif y.min() == y.max():
            note = "every run alike: no fit"
        if np.isfinite(med):
            from scipy.special import ndtr
            a.plot(xs, ndtr(np.log(xs / med) / beta), color=col, lw=1.3,
                   label=f"{name}: lognormal, median {med:.3g}, beta {beta:.2f}")
            # bootstrap over the records (each record's runs together)
            names = np.array(sorted(set(rr)))
            curves, meds = [], []
            for _ in range(200):
                pick = rng.choice(names, size=len(names), replace=True)
                ii = np.concatenate([np.flatnonzero(rr == n) for n in pick])
                mb, bb = fragility_mle(x[ii], y[ii])
                if np.isfinite(mb):
                    curves.append(ndtr(np.log(xs / mb) / bb))
                    meds.append(mb)
                else:
                    dropped += 1
            if curves:
                c = np.array(curves)
                a.fill_between(xs, np.percentile(c, 5, axis=0), np.percentile(c, 95, axis=0), color=col, alpha=0.15,
                               lw=0, label=f"{name}: 90% band (bootstrap over records)")
                lo_m, hi_m = np.percentile(meds, 5), np.percentile(meds, 95)
            if dropped:
                note = f"{dropped} of 200 bootstrap resamples had no fit (all alike or separated): the band is narrower"
        print(f"fragility: {name}: {int(y.sum())} of {len(x)} runs {what}; lognormal median {med:.4g} "
              f"{runs.unit(im_name)} (90% {lo_m:.4g} .. {hi_m:.4g}), beta {beta:.3f}" + (f"; {note}" if note else ""))
        nfail = int(np.sum((model == m) & ~ok))
        lines.append(f"{name.replace(',', ';')},{med:.6g},{beta:.6g},{lo_m:.6g},{hi_m:.6g},{len(x)},{len(set(rr))},"
                     f"{int(y.sum())},{nfail},{note.replace(',', ';')}")
    a.set_xscale("log")
    a.set_ylim(-0.02, 1.02)
    a.set_xlabel(f"{im_name} [{fmt_unit(runs.unit(im_name))}]")
    a.set_ylabel(f"P({what})")
    a.legend(loc="upper left", fontsize=6)
    table = os.path.splitext(png_path(args, out_dir_of(runs.path), "fragility"))[0] + ".csv"
    os.makedirs(os.path.dirname(os.path.abspath(table)), exist_ok=True)
    with open(table, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {table}")
    title(fig, args, f"Fragility — {os.path.basename(os.path.dirname(os.path.abspath(runs.path)))}")
    return save(fig, args, out_dir_of(runs.path), "fragility")


# ---- `all`: every figure that a folder's files allow ----------------------------

def fig_all(args):
    """Every figure that each output folder's files allow (what `winkrock ... --plot` runs)."""
    made = []
    for inp in args.inputs:
        if not os.path.isdir(inp):
            raise InputError(f"{inp}: 'all' takes output folders")
        sub = argparse.Namespace(**vars(args))
        sub.inputs = [inp]
        sub.out = args.out if args.out else inp
        has = lambda f: os.path.isfile(os.path.join(inp, f))  # noqa: E731
        series = [m for m, _, _ in MODELS if has(f"{m}_series.csv")]
        todo = []
        if series:
            todo += [fig_history, fig_phase]
        if any(has(f"{m}_half_cycles.csv") for m, _, _ in MODELS):
            todo.append(fig_quarter_period)
        if any(has(f"{m}_impacts.csv") for m, _, _ in MODELS):
            todo.append(fig_impacts)
        if has("winkler_series.csv"):
            todo += [fig_energy, fig_neutral_axis]
            w = Table(os.path.join(inp, "winkler_series.csv"))
            if w.has("tendon1_force"):
                todo.append(fig_tendon)
        if has("pushover.csv"):
            todo.append(fig_pushover)
        if has("predict.csv"):
            todo.append(fig_rpt)
        if has("diagnose.json"):
            todo.append(fig_diagnose)
        if has("runs.csv"):
            todo += [fig_ida, fig_fragility]
        if not todo:
            raise InputError(f"{inp}: no winkrock outputs to plot in this folder")
        for f in todo:
            made.append(f(sub))
    return made


FIGURES = {
    "history": fig_history, "phase": fig_phase, "neutral-axis": fig_neutral_axis,
    "tendon": fig_tendon, "rpt": fig_rpt, "quarter-period": fig_quarter_period,
    "impacts": fig_impacts, "energy": fig_energy, "pushover": fig_pushover,
    "diagnose": fig_diagnose, "spectrum": fig_spectrum, "ida": fig_ida, "fragility": fig_fragility,
    "all": fig_all,
}

INPUTS_HELP = {
    "history": "run/compare output folders or MODEL_series.csv files",
    "phase": "run/compare output folders or MODEL_series.csv files",
    "neutral-axis": "a run/compare output folder or winkler_series.csv",
    "tendon": "a run/compare output folder or winkler_series.csv of a tendon case (optional with --pushover)",
    "rpt": "`winkrock predict` folders or predict.csv files",
    "quarter-period": "run/compare output folders or MODEL_half_cycles.csv files",
    "impacts": "run/compare output folders or MODEL_impacts.csv files",
    "energy": "a run/compare output folder or winkler_series.csv",
    "pushover": "a pushover output folder or pushover.csv",
    "diagnose": "a diagnose folder (diagnose.json, diagnose_series.csv) or its diagnose.json",
    "spectrum": "a `winkrock spectrum` folder or a spectrum_MODEL.csv, or a pulse-grid sweep's folder or runs.csv",
    "ida": "a `winkrock sweep` folder or its runs.csv",
    "fragility": "a `winkrock sweep` folder or its runs.csv",
    "all": "output folders: every figure their files allow",
}


class Parser(argparse.ArgumentParser):
    """argparse exits 2 on a usage error; wrplot keeps 2 for bad input files."""

    def error(self, message):
        self.print_usage(sys.stderr)
        print(f"wrplot: {message}", file=sys.stderr)
        sys.exit(EXIT_USAGE)


def parser():
    p = Parser(prog="wrplot", description="winkrock figures from its CSV/JSON outputs (PNG; PDF with --pdf)",
               epilog="wrplot batch JOBFILE: one figure's arguments per line, in one process. "
                      "Exit status: 0 ok, 1 usage, 2 bad input (names the file and column).")
    sub = p.add_subparsers(dest="figure", metavar="FIGURE", required=True)
    for name, fn in FIGURES.items():
        doc = " ".join((fn.__doc__ or "").split("\n\n")[0].split())
        s = sub.add_parser(name, help=doc, description=doc)
        s.add_argument("inputs", nargs="*" if name == "tendon" else "+", help=INPUTS_HELP[name])
        s.add_argument("--out", help="PNG file, or folder (default: the input's folder)")
        s.add_argument("--pdf", action="store_true", help="also write a PDF beside the PNG")
        s.add_argument("--dpi", type=float, default=150, help="PNG resolution (default 150)")
        s.add_argument("--title", help="figure title")
        s.add_argument("--tmax", type=float, help="plot up to this time [s]")
        s.add_argument("--measured", help="measured record: CSV with 't [s]', 'theta [rad]' "
                                          "(and 'theta_dot [rad/s]' for the phase diagram)")
        s.add_argument("--measured-label", default="measured")
        s.add_argument("--pushover", help="pushover.csv to overlay (neutral-axis, tendon)")
        s.add_argument("--labels", help="comma-separated legend names, one per input (rpt)")
        s.add_argument("--im", choices=["pga", "scale"], default="pga",
                       help="intensity of a sweep's runs: pga [g] (default) or the scale factor (ida, fragility)")
        s.add_argument("--limit", type=float, help="fragility of max |theta|/alpha > LIMIT (or overturning) "
                                                   "instead of overturning alone (ida, fragility)")
        s.add_argument("--models", help="comma-separated models (file stems: winkler, srm, mfrm, srm-cr, "
                                        "srm-cr-rpt, ...) or 'all' (history, phase, quarter-period, impacts)")
    return p


def batch(path):
    """`wrplot batch JOBS`: one figure per line (wrplot's arguments, shell
    quoting; # comments), in one process: the gallery's way to skip a Python
    start-up per figure.  Every line runs; the exit status is the worst."""
    import shlex
    try:
        with open(path) as f:
            lines = f.read().splitlines()
    except OSError as e:
        print(f"wrplot: error: {path}: cannot read: {e.strerror}", file=sys.stderr)
        return EXIT_INPUT
    worst = 0
    for n, line in enumerate(lines, 1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        try:
            rc = main(shlex.split(line))
        except SystemExit as e:
            rc = e.code if isinstance(e.code, int) else EXIT_USAGE
        if rc:
            print(f"wrplot: {path}:{n}: failed (status {rc}): {line}", file=sys.stderr)
        worst = max(worst, rc)
    return worst


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["batch"]:
        if len(argv) != 2:
            print("usage: wrplot batch JOBFILE", file=sys.stderr)
            return EXIT_USAGE
        return batch(argv[1])
    args = parser().parse_args(argv)
    if args.dpi <= 0:
        print("wrplot: --dpi must be positive", file=sys.stderr)
        return EXIT_USAGE
    try:
        FIGURES[args.figure](args)
    except InputError as e:
        print(f"wrplot: error: {e}", file=sys.stderr)
        return EXIT_INPUT
    return 0


if __name__ == "__main__":
    sys.exit(main())
