# The toe's and the foundation's compliance (pad.compliance, docs/compliance.md):
# the column's toe and the 24x24x24 in foundation (thesis 4.5.1) as elastic
# half-planes in series with the pad, concrete E = 3825 ksi (thesis A.6.1, the
# laboratory value its FE used for the column and the foundation); Poisson 0.2
# ASSUMED (not printed; scripts/fe.py uses the same); the foundation's reference
# depth its 24 in (the toe's: the column's 14 in width).  Otherwise as
# cases/system1_free_3pct.yaml:
# Free-rocking System 1: the 12x50x50 in block's top 17.5 in below the column top (bottom at 36.5 in).
# Kalliontzis (2014), Chapter 3: geometry and weights section 3.5.1, properties
# Table 3-1 (M, I_o, R, alpha, Xcg = 39.35 in, COR), released from 3% initial top
# lateral drift (ITLD, section 3.5.2).
# Column weight INFERRED as 1.18 kip (not the 1220 lb printed in 3.5.1): Table
# 3-1's System 3 (the bare column) has M = 0.0031 k-s^2/in and I_o = 4.64 k-s^2-in,
# which a 14x14x66 in prism has at 1180 lb (1220 lb gives I_o = 4.80); with it
# all seven Table 3-1 columns of all three systems are reproduced (tests/test_specimens.c).
# Pad: 1 in nonshrink grout, E = 6000 ksi (MODEL.md section 1), depth 14 in.
# Body damping: Rayleigh ALPHA = 0.5 1/s, the value the thesis FE used at this
# drift (section 3.6).  Pad damping: Hunt-Crossley, 5% of the pad's vertical mode
# (winkrock's default law; not from the thesis).
# The grout pads of Systems 2 and 3 were found inclined (Fig 3-11: beta = 1%); this
# case declares a level pad, as built: see the *_inclined cases for beta = 0.01.
units: kip-in-s
name: system1_free_3pct_compliant
source: "Kalliontzis 2014, Table 3-1 and sections 3.5.1-3.5.2, 3.6 (System 1, ITLD 3%); compliance: thesis A.6.1 (concrete 3825 ksi), 4.5.1 (24 in foundation)"
body:
  column: {width: 14, height: 66, depth: 14, weight: 1.18}
  blocks:
    - {width: 50, height: 12, depth: 50, weight: 2.38, bottom: 36.5}
  rayleigh_alpha: 0.5
pad:
  modulus: 6000
  thickness: 1
  depth: 14
  springs: 64
  spacing: power         # edges b(1-(1-|t|)^3): clustered at the corners (bench: converges faster than cosine)
  damping_law: hunt-crossley
  damping_ratio: 0.05
  tangential_ratio: 0.4
  friction: 0.6          # thesis FE, Appendix
  compliance: {modulus: 3825, poisson: 0.2, foundation_depth: 24}
initial:
  drift: 0.03
solver:
  rtol: 1.0e-6
  duration: 5.0
  output_rate: 1000
rigid:
  # MFRM continuous dissipation fitted by the thesis for this test: c = 20 k-in-s and r = 80% (section 3.7.3, Fig 3-33)
  mfrm_c: 20
  mfrm_r: 0.8
sensors:
  - {name: top, x: 0, y: 66}
  # bottom-edge LEDs of the second instrumentation (Fig 3-5/3-6: four along the
  # bottom edge); positions INFERRED (not printed): 4 in apart, 1 in above the base
  - {name: led1, x: -6, y: 1, bottom: true}
  - {name: led2, x: -2, y: 1, bottom: true}
  - {name: led3, x: 2, y: 1, bottom: true}
  - {name: led4, x: 6, y: 1, bottom: true}
