# Controlled rocking: System 2 (the block at the column top, flush with it) with an unbonded
# post-tensioned strand at F_PT = 6.8 kip, released from 3% initial top drift.
# Kalliontzis 2014, Appendix A.5 (System 2, F_PT 6.8 kip at 31.3 ksi), ITLD 3%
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
# Appendix specimen: the jack pulled at mid-height of the block (A.5); here the
# static start is held at the column top (the released state is what matters).
units: kip-in-s
name: appendix_system2_cr_6p8kip_3pct
source: "Kalliontzis 2014, Appendix A.5 (System 2, F_PT 6.8 kip at 31.3 ksi), ITLD 3%"
body:
  column: {width: 14, height: 66, depth: 14, weight: 1.18}
  blocks:
    - {width: 50, height: 12, depth: 50, weight: 2.38, bottom: 54.0}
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
tendons:
  - {body_x: 0, body_y: 66, found_x: 0, found_y: -114, area: 0.217, modulus: 29000, prestress: 6.8}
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
