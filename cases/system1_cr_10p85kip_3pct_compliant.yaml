# The toe's and the foundation's compliance (pad.compliance, docs/compliance.md):
# the column's toe and the 24x24x24 in foundation (thesis 4.5.1) as elastic
# half-planes in series with the pad, concrete E = 3825 ksi (thesis A.6.1, the
# laboratory value its FE used for the column and the foundation); Poisson 0.2
# ASSUMED (not printed; scripts/fe.py uses the same); the foundation's reference
# depth its 24 in (the toe's: the column's 14 in width).  Otherwise as
# cases/system1_cr_10p85kip_3pct.yaml:
# Controlled rocking: System 1 (the 12x50x50 in block with its top 17.5 in below the column top) with an unbonded
# post-tensioned strand at F_PT = 10.85 kip, released from 3% initial top drift.
# Kalliontzis 2014, Table 4-1 (F_PT levels), 4.5.2 (ITLD), Table 4-3, System 1, F_PT 10.85 kip, ITLD 3%
# Column and block as in the free-rocking cases (section 3.5.1 and Table 3-1 /
# Table 4-3; column weight 1.18 kip inferred, see docs/specimens.md). Table 4-3
# prints M = 0.0093 k-s^2/in where Table 3-1 prints 0.0092 for the same unit; and
# 4.5.1 gives the column as 14x14x60 in while Tables 3-1/4-3 (I_o, R, Xcg) need 66 in.
# Body damping: Rayleigh ALPHA = 0.5 1/s (Table 4-2). Pad: 1 in grout, 6000 ksi.
# Strand (Grade 270 seven-wire, unbonded) - INFERRED, not printed for Chapter 4:
#   area 0.217 in^2: the Appendix strand carries F_PT = 6.8 kips at 31.3 ksi (A.5);
#   modulus 29000 ksi: the Appendix FE (A.5);
#   stiffness k = EA/L_u = 35 kip/in: the example of section 4.2.2 (Fig 4-4, 4-5),
#   whose R = 40 in and alpha = 10.1 deg are System 1's -> L_u = 0.217*29000/35 = 180 in;
#   anchored at the column top centre and 114 in below the pad surface, straight
#   under it (the free length as the anchor distance at rest, 66 + 114 = 180 in).
#   The 24 in foundation (4.5.1) alone would give L_u = 91 in: the strand ran on
#   below it (the FE's hollow section under the foundation, A.6).
units: kip-in-s
name: system1_cr_10p85kip_3pct_compliant
source: "Kalliontzis 2014, Table 4-1 (F_PT levels), 4.5.2 (ITLD), Table 4-3, System 1, F_PT 10.85 kip, ITLD 3%; compliance: thesis A.6.1 (concrete 3825 ksi), 4.5.1 (24 in foundation)"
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
  spacing: power
  damping_law: hunt-crossley
  damping_ratio: 0.05
  tangential_ratio: 0.4
  friction: 0.6
  compliance: {modulus: 3825, poisson: 0.2, foundation_depth: 24}
tendons:
  - {body_x: 0, body_y: 66, found_x: 0, found_y: -114, area: 0.217, modulus: 29000, prestress: 10.85}
initial:
  drift: 0.0300
solver:
  rtol: 1.0e-6
  duration: 5.0
  output_rate: 1000
sensors:
  - {name: top, x: 0, y: 66}
  - {name: led1, x: -6, y: 1, bottom: true}
  - {name: led2, x: -2, y: 1, bottom: true}
  - {name: led3, x: 2, y: 1, bottom: true}
  - {name: led4, x: 6, y: 1, bottom: true}
