#!/usr/bin/python3
"""Generate the bed's synthetic "measured" records and their truth files.

    /usr/bin/python3 tests/bed/make_records.py [--only NAME,...] [--jobs 2] [--out DIR] [--blind]

from the repo root. Writes DIR/NAME.csv and DIR/NAME.truth.json (DIR default
tests/bed/records). Reproducible: every random draw (rest length, release
instant within a sample, noise, offsets, the scatter record's losses) comes
from a generator seeded by MASTER_SEED and the record's name, so a subset
regenerates the same files.

--blind makes the blind set (DIR default tests/bed/records-blind, not
committed): the same kinds of record with the hidden values, signs and the
bed's pad damping level drawn from BLIND_SEED (the table BLIND below), its
noise and offsets from BLIND_SEED + 1. A blind set is blind once: its first
score is the one that counts (docs/measured.md); after it, draw a new
BLIND_SEED for the next.

Each record looks like the thesis's tests: 120 Hz, a rest stretch of 0.2-0.5 s
at the drift (held by the jack), the release between two samples (the reader
does not know when), 6 s after the release, Gaussian sensor noise and an
offset. Channels: `theta [rad]` (rotation) or `top [in]` (horizontal
displacement of the top centre from the upright rest pose: foundation x,
negative for theta > 0), optionally the bottom LEDs `NAME_dy [in]` of the
declared case's sensors with `bottom: true` (vertical displacement from the
upright rest pose) and `tendon_force [kip]`.

The bed's own choices in every record (an experimenter does not know them,
and winkrock's declared model differs in them on purpose): 64 Gauss-Legendre
point springs, a Kelvin-Voigt pad dashpot at zeta = 0.8 of the pad's vertical
mode (the bundled cases declare Hunt-Crossley 0.05), tanh-regularised Coulomb
friction at the declared mu. Everything else is the declared specimen, except
the one hidden effect of the record.
"""
import argparse
import json
import math
import os
import sys
import time
import zlib

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import sim  # noqa: E402

ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
MASTER_SEED = 20140610
RATE = 120.0
AFTER = 6.0
BED = dict(springs=64, zeta=0.8)          # the bed's pad in every record
NOISE = {"theta": 2e-5, "top": 1e-3, "led": 1e-3, "tendon": 0.01}   # rad, in, in, kip

S1 = "cases/system1_free_3pct.yaml"
S1CR = "cases/system1_cr_5p5kip_3pct.yaml"
S2 = "cases/system2_free_3pct.yaml"
S1_NOALPHA = "tests/bed/cases/system1_free_3pct_noalpha.yaml"
EA_NOMINAL = 0.217 * 29000.0      # cases/system1_cr_5p5kip_3pct.yaml: area x modulus [kip]

# name: (specimen case, declared case, sim options, main channel, LEDs, tendon channel,
#        effect, parameter, value, extra truth, notes)
RECORDS = [
    ("s1_free_control", S1, S1, {}, "theta", True, False, "none", None, None, {},
     "Control: System 1 free rocking at 3% exactly as declared (alpha 0.5, mu 0.6, "
     "E 6000 ksi) except the bed's pad dashpot law/level and spring layout."),
    ("s1_cr_control", S1CR, S1CR, {}, "theta", True, True, "none", None, None, {},
     "Control: System 1 controlled rocking, F_PT 5.5 kip, 3%, exactly as declared except the "
     "bed's pad dashpot law/level and spring layout."),
    ("s1_free_inclination", S1, S1, dict(inclination=0.008), "theta", False, False,
     "base inclination", "pad.inclination", 0.008, {},
     "beta = +0.008 rad: gravity g = (-g sin beta, -g cos beta) leans toward -x, the tipping "
     "angle about the -x corner (theta > 0, the release side) is alpha - beta (Eq 3-8)."),
    ("s1_free_cg_offset", S1, S1, dict(cg_x=0.4), "theta", False, False,
     "centre-of-mass offset", "body.cg_x", 0.4, {},
     "CG moved +0.4 in along body x (toward the +x side), I_cg unchanged: the tipping angle about "
     "the -x corner grows to atan((b + 0.4)/h)."),
    ("s1_free_right_soft", S1, S1, dict(right_factor=0.4), "theta", True, False,
     "right pad stiffness", "pad.right_factor", 0.4, {},
     "Pad stiffness x0.4 for s > 0 (the +x half, the corner the column rocks on when theta < 0). "
     "On this stiff grout pad the effect is small (docs/measured.md: known limit)."),
    ("s2_free_flexible", S2, S2, dict(flex_hz=12.0, flex_zeta=0.02), "top", False, False,
     "flexible column mode", "flexible.frequency_hz", 12.0, {},
     "System 2 with a bending column: lumped-mass cantilever (Simpson lumping, block lumped at its "
     "centroid, its rotary inertia not turned by the slope), EI set so that the fixed-base first "
     "mode is 12.0 Hz; modal damping 2% in mode 1, stiffness-proportional above. Top-displacement "
     "channel (it carries the bending)."),
    ("s2_free_attached_block", S2, S2, dict(attached_hz=14.0, attached_zeta=0.03), "theta", False, False,
     "attached mass on a flexible connection", "attached.frequency", 14.0, {"attached.damping": 0.03},
     "System 2: the 2.38 kip block sways horizontally (body x) relative to the rigid column on a "
     "spring-dashpot, 14.0 Hz on a fixed column (k = m_block (2 pi f)^2), 3% damping."),
    ("s1_free_rayleigh", S1, S1_NOALPHA, dict(alpha=1.2), "theta", False, False,
     "continuous viscous dissipation", "body.rayleigh_alpha", 1.2, {},
     "Mass-proportional damping alpha = 1.2 1/s on the whole body (every particle loses "
     "alpha m v). Declared case: the bundled one with rayleigh_alpha 0 (none declared), "
     "tests/bed/cases/system1_free_3pct_noalpha.yaml."),
    ("s1_free_mfrm", S1, S1, dict(falling_c=20.0), "theta", False, False,
     "dissipation while falling (MFRM)", "body.falling_damping", 20.0, {},
     "Rotational dashpot M = -c theta' while falling (theta theta' < 0) only, c = 20 kip in s "
     "(the thesis's MFRM fit for this test, 3.7.3), no recovery (r' = 0); on top of the declared "
     "alpha 0.5."),
    ("s1_free_friction", S1, S1, dict(mu=0.14), "theta", False, False,
     "friction / sliding", "pad.friction", 0.14, {},
     "Friction coefficient 0.14 (declared 0.6): the base slides at the impacts (slip_in, the "
     "range of the base centre's x, ~0.13 in; 0.005 in without sliding). In the bed the impacts "
     "of the control demand at most |F_t/F_n| = 0.152, so mu = 0.2 would not slide at all, and "
     "at mu = 0.13 the column slides instead of rocking and stops within two cycles."),
    ("s1_free_sensor_drift", S1, S1, {}, "theta", False, False,
     "sensor drift", "sensor.drift", 4e-5, {},
     "The rotation sensor drifts linearly at +4e-5 rad/s from the first sample (offset given at "
     "the release instant; offset at the file's t = 0 in offset_t0)."),
    ("s1_cr_tendon_ea", S1CR, S1CR, dict(tendon_ea=0.7 * EA_NOMINAL), "theta", True, True,
     "tendon stiffness EA", "tendons.ea", 0.7 * EA_NOMINAL, {},
     "Strand EA 30% below nominal (0.7 x 0.217 in^2 x 29000 ksi), same anchors and F_PT."),
    ("s1_cr_prestress", S1CR, S1CR, dict(tendon_prestress=0.75 * 5.5), "theta", True, True,
     "tendon prestress", "tendons.prestress", 0.75 * 5.5, {},
     "F_PT 25% below nominal (4.125 kip for 5.5)."),
    ("s1_cr_inclination", S1CR, S1CR, dict(inclination=0.008), "theta", True, True,
     "base inclination", "pad.inclination", 0.008, {},
     "Controlled rocking on an inclined pad, beta = +0.008 rad (gravity toward -x, Eq 3-8 sign)."),
    ("s1_free_soft_pad", S1, S1, dict(modulus=300.0), "theta", True, False,
     "none", "pad.modulus", 300.0, {},
     "Pad modulus 300 ksi (declared 6000 / 20): not a catalogued effect, the declared fit's "
     "pad.modulus should absorb it; nothing should be added (effect none)."),
    ("s1_free_scatter", S1, S1, dict(scatter=0.10), "theta", False, False,
     "unexplained", None, None, {},
     "Each impact (theta zero crossing after a half cycle above 1e-4 rad) loses a random extra "
     "fraction lam ~ U(0, 0.2) of its rocking kinetic energy (theta' x sqrt(1 - lam)): the COR "
     "scatters from impact to impact; no catalogue entry fits it."),
]


# The blind set (--blind, tests/bed/records-blind/): the same sixteen kinds of
# record with every hidden value, sign and the bed's own pad damping level drawn
# from BLIND_SEED in the ranges below, so that nobody chose them, and
# diagnose's development never saw them (issue 10: "and on records the bed's
# author has not seen").  Ranges: where the bed's effect is of the size the
# main set's is (a signed lean or offset of either sign, a soft side either
# side), and physical for the specimen (friction that slides at the impacts
# but still rocks: 0.137-0.15, see s1_free_friction's note).
# 20261224: scored once at 33f9c1b (docs/measured.md, twelfth session); spent
# 20261225: scored once over the 17th-19th sessions (named 8 of 12); spent
BLIND_SEED = 20261226
BLIND_ZETA = (0.4, 1.5)   # the bed's Kelvin-Voigt level in each blind record
BLIND = {
    # name: (option, lo, hi, signed, truth parameter, scale of the truth value)
    "s1_free_inclination": ("inclination", 0.004, 0.012, True, "pad.inclination", 1.0),
    "s1_free_cg_offset": ("cg_x", 0.2, 0.6, True, "body.cg_x", 1.0),
    "s1_free_right_soft": ("side_factor", 0.3, 0.6, False, None, 1.0),
    "s2_free_flexible": ("flex_hz", 9.0, 16.0, False, "flexible.frequency_hz", 1.0),
    "s2_free_attached_block": ("attached_hz", 10.0, 20.0, False, "attached.frequency", 1.0),
    "s1_free_rayleigh": ("alpha", 0.7, 2.0, False, "body.rayleigh_alpha", 1.0),
    "s1_free_mfrm": ("falling_c", 10.0, 30.0, False, "body.falling_damping", 1.0),
    "s1_free_friction": ("mu", 0.137, 0.15, False, "pad.friction", 1.0),
    "s1_free_sensor_drift": ("sensor_drift", 2e-5, 6e-5, True, "sensor.drift", 1.0),
    "s1_cr_tendon_ea": ("tendon_ea", 0.6, 0.8, False, "tendons.ea", EA_NOMINAL),
    "s1_cr_prestress": ("tendon_prestress", 0.65, 0.85, False, "tendons.prestress", 5.5),
    "s1_cr_inclination": ("inclination", 0.004, 0.012, True, "pad.inclination", 1.0),
    "s1_free_soft_pad": ("modulus", 200.0, 600.0, False, "pad.modulus", 1.0),
    "s1_free_scatter": ("scatter", 0.06, 0.14, False, None, 1.0),
}


def blind_spec(spec, attempt=0):
    """One record of RECORDS with its hidden values drawn from BLIND_SEED
    (see BLIND); attempt k > 0 draws again (a record that fails blind_check)."""
    (name, case, declared, opts, channel, leds, tendon, effect, param, value, extra, notes) = spec
    rng = np.random.default_rng([BLIND_SEED, zlib.crc32(name.encode()), attempt])
    o = dict(opts)
    o["zeta"] = float(rng.uniform(*BLIND_ZETA))
    extra = dict(extra)
    drawn = "the bed's pad Kelvin-Voigt zeta %.3f" % o["zeta"]
    if name in BLIND:
        key, lo, hi, signed, tparam, scale = BLIND[name]
        v = float(rng.uniform(lo, hi))
        if signed:
            v *= float(rng.choice([-1.0, 1.0]))
        if key == "side_factor":
            side = "right" if rng.uniform() < 0.5 else "left"
            o.pop("right_factor", None)
            o[side + "_factor"] = v
            effect, param, value = side + " pad stiffness", "pad.%s_factor" % side, v
        elif key == "sensor_drift":
            value = v   # make() adds it to the sensor
        elif key == "scatter":
            o["scatter"] = v
            extra["scatter mean loss"] = v
        else:
            o[key] = v * scale
            if tparam is not None:
                value = v * scale
        drawn += ", %s = %.6g (drawn from [%g, %g]%s)" % (key, v, lo, hi, ", either sign" if signed else "")
        if key == "attached_hz":
            o["attached_zeta"] = float(rng.uniform(0.02, 0.05))
            extra["attached.damping"] = o["attached_zeta"]
            drawn += ", its damping %.4f" % o["attached_zeta"]
    notes = "BLIND SET (values drawn from seed %d, attempt %d, not chosen): %s; the hidden effect: %s." % (
        BLIND_SEED, attempt, drawn, effect)
    return (name, case, declared, o, channel, leds, tendon, effect, param, value, extra, notes)


def blind_check(name, outdir):
    """Why a blind record is not the kind of record it stands for ('' when it
    is): every record still rocks (10 or more zero crossings of theta), and
    the friction record slides at its impacts (the base centre's x range
    above 0.05 in; the control's is ~0.005, the main set's friction record's
    0.18): at another pad damping level the impacts demand another friction,
    and a draw that does not slide hides its effect."""
    with open(os.path.join(outdir, name + ".truth.json")) as f:
        b = json.load(f)["bed"]
    if b["theta_zero_crossings"] < 10:
        return "stops rocking"
    if name == "s1_free_friction" and b["slip_in"] <= 0.05:
        return "does not slide"
    return ""


def make_blind(spec, outdir, seed, tries=6):
    for k in range(tries):
        res = make(blind_spec(spec, k), outdir, seed)
        why = blind_check(spec[0], outdir)
        if not why:
            return res
        print("%s: draw %d %s: drawn again" % (spec[0], k, why), flush=True)
    for ext in (".csv", ".truth.json"):  # no record left that is not the kind it stands for
        p = os.path.join(outdir, spec[0] + ext)
        if os.path.exists(p):
            os.remove(p)
    raise RuntimeError("%s: no draw in %d makes the record it stands for" % (spec[0], tries))


def rng_for(name, seed=MASTER_SEED):
    return np.random.default_rng([seed, zlib.crc32(name.encode())])


def offset_draw(rng, lo, hi):
    return float(rng.choice([-1.0, 1.0]) * rng.uniform(lo, hi))


def make(spec, outdir, seed=MASTER_SEED):
    (name, case, declared, opts, channel, leds, tendon, effect, param, value, extra, notes) = spec
    rng = rng_for(name, seed)
    t_rest = float(rng.uniform(0.2, 0.5))
    t_rel = (math.floor(t_rest * RATE) + float(rng.uniform(0.05, 0.95))) / RATE
    nsamp = int(math.floor((t_rel + AFTER) * RATE)) + 1
    tf = np.arange(nsamp) / RATE
    after = tf >= t_rel
    o = dict(BED)
    o.update(opts)
    o.setdefault("scatter_seed", int(rng.integers(1 << 30)))
    m = sim.Model(os.path.join(ROOT, case), **o)
    z0 = m.initial_state()
    c0 = time.process_time()
    r = m.run(AFTER, t_eval=tf[after] - t_rel, z0=z0)
    cpu = time.process_time() - c0
    Z = np.empty((nsamp, len(z0)))
    Z[~after] = z0
    Z[after] = r["z"]

    cols, heads = [tf], ["t [s]"]
    truth_noise = {}
    if channel == "theta":
        sig = NOISE["theta"]
        off = offset_draw(rng, 1e-4, 5e-4)
        drift = value if effect == "sensor drift" else 0.0
        y = Z[:, 2] + off + drift * tf + rng.normal(0, sig, nsamp)
        cols.append(y)
        heads.append("theta [rad]")
        offset_rel = off + drift * t_rel
        truth_noise = dict(noise=sig, offset=offset_rel, offset_t0=off, unit="rad")
    else:
        sig = NOISE["top"]
        off = offset_draw(rng, 0.005, 0.03)
        y = m.top_disp(Z) + off + rng.normal(0, sig, nsamp)
        cols.append(y)
        heads.append("top [in]")
        truth_noise = dict(noise=sig, offset=off, unit="in")
    led_info = []
    if leds:
        cs = sim.read_case(os.path.join(ROOT, declared))
        for s in cs.get("sensors", []) or []:
            if s.get("bottom"):
                loff = offset_draw(rng, 0.0, 1e-3)
                cols.append(m.point_dy(Z, s["x"], s["y"]) + loff + rng.normal(0, NOISE["led"], nsamp))
                heads.append("%s_dy [in]" % s["name"])
                led_info.append(dict(name=s["name"], x=s["x"], y=s["y"], offset=loff))
    if tendon:
        Tf = m.tendon_force(Z)
        cols.append(Tf + rng.normal(0, NOISE["tendon"], nsamp))
        heads.append("tendon_force [kip]")
    data = np.column_stack(cols)
    path = os.path.join(outdir, name + ".csv")
    with open(path, "w") as f:
        f.write(",".join(heads) + "\n")
        for row in data:
            f.write("%.6f," % row[0] + ",".join("%.7g" % v for v in row[1:]) + "\n")

    th = r["z"][:, 2]
    X = r["z"][:, 0]
    zc = np.where(np.diff(np.sign(th)) != 0)[0]
    truth = {
        "record": name + ".csv",
        "case": declared,
        "effect": effect,
        "parameter": param,
        "value": value,
        "noise": truth_noise["noise"],
        "offset": truth_noise["offset"],
        "channel": heads[1],
        "notes": notes,
    }
    if extra:
        truth["extra"] = extra
    if "offset_t0" in truth_noise:
        truth["offset_t0"] = truth_noise["offset_t0"]
    truth["release_time"] = t_rel
    truth["theta0"] = m.drift
    truth["other_noise"] = {"led_dy [in]": NOISE["led"] if leds else None,
                            "tendon_force [kip]": NOISE["tendon"] if tendon else None}
    if led_info:
        truth["leds"] = led_info
    opts_json = {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in o.items()}
    bed = dict(specimen_case=case, options=opts_json, law="kelvin-voigt (gated, never pulling)",
               springs="Gauss-Legendre", mu=m.mu, alpha=m.alpha, beta=m.beta, pad_kw=m.kw,
               omega_v=m.omega_v, d_st=m.d_st)
    if m.flex_info:
        bed["flex"] = m.flex_info
        col = m.case["body"]["column"]
        ei_gross = 3825.0 * col["depth"] * col["width"] ** 3 / 12.0   # App. A.5 modulus, gross section
        truth.setdefault("extra", {})["flexible.ei_factor (bed EI / 3825 ksi gross)"] = \
            m.flex_info["EI"] / ei_gross
    if m.tendons:
        bed["tendons"] = [dict(EA=t["EA"], FPT=t["FPT"], k=t["k"], L0=t["L0"]) for t in m.tendons]
    bed["theta_zero_crossings"] = int(len(zc))
    bed["max_abs_theta_last_second"] = float(np.max(abs(th[r["t"] > AFTER - 1])))
    bed["slip_in"] = float(X.max() - X.min())
    bed["final_X_in"] = float(X[-1])
    if r["losses"]:
        bed["impact_losses"] = [dict(t=round(l["t"], 5), lam=round(l["lam"], 4)) for l in r["losses"]]
    bed["cpu_s"] = round(cpu, 2)
    bed["steps"] = r["nsteps"]
    truth["bed"] = bed
    with open(os.path.join(outdir, name + ".truth.json"), "w") as f:
        json.dump(truth, f, indent=1, default=float)
        f.write("\n")
    return name, cpu, len(data)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--only", help="comma-separated record names")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--out", default=None, help="default tests/bed/records (--blind: tests/bed/records-blind)")
    ap.add_argument("--list", action="store_true", help="the records (with --blind: their kinds, not their values)")
    ap.add_argument("--blind", action="store_true",
                    help="the blind set: values drawn from BLIND_SEED (not committed: made again from the seed)")
    a = ap.parse_args(argv)
    specs = RECORDS
    seed = BLIND_SEED + 1 if a.blind else MASTER_SEED
    if a.out is None:
        a.out = os.path.join(HERE, "records-blind" if a.blind else "records")
    if a.blind and os.path.realpath(a.out) == os.path.realpath(os.path.join(HERE, "records")):
        print("--blind would overwrite the main set's records", file=sys.stderr)
        return 2
    if a.list:
        for s in specs:
            if a.blind:
                print("%-24s %s" % (s[0], s[7] if s[0] != "s1_free_right_soft" else "left or right pad stiffness"))
            else:
                print("%-24s %-36s %s = %s  (declared %s)" % (s[0], s[7], s[8], s[9], s[2]))
        return 0
    if a.only:
        want = a.only.split(",")
        specs = [s for s in specs if s[0] in want]
        missing = set(want) - {s[0] for s in specs}
        if missing:
            print("unknown records: " + ", ".join(sorted(missing)), file=sys.stderr)
            return 2
    os.makedirs(a.out, exist_ok=True)
    t0 = time.time()
    if a.jobs > 1 and len(specs) > 1:
        from multiprocessing import Pool
        with Pool(a.jobs) as p:
            res = p.starmap(make_blind if a.blind else make, [(s, a.out, seed) for s in specs])
    else:
        res = [(make_blind if a.blind else make)(s, a.out, seed) for s in specs]
    for name, cpu, n in res:
        print("%-24s %5d samples  %6.1f s CPU" % (name, n, cpu))
    print("%d records in %.1f s wall (%.1f s CPU)" % (len(res), time.time() - t0, sum(r[1] for r in res)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
