# Free-rocking System 1 of Kalliontzis (2014), Chapter 3, released from 3% ITLD.
# Geometry: section 3.5.1 (14x14x66 in column; 12x50x50 in concrete block whose
# top is 17.5 in below the column top).  Pad: section 3.5.1 (1 in grout, 6 ksi).
# Masses: Table 3-1.  The block weight (2380 lb) is printed in 3.5.1; the
# column weight is INFERRED as 1180 lb from Table 3-1 (System 3, the bare
# column: M = 0.0031 k-s^2/in, I_o = 4.64 k-s^2-in), not the 1220 lb printed
# in 3.5.1, which would give I_o = 4.80 and a 0.2% larger total mass than
# Table 3-1's; see docs/specimens.md.
units: kip-in-s
name: system1_free_3pct
source: "Kalliontzis 2014, Table 3-1 and section 3.5.1 (System 1), ITLD 3%"
body:
  column: {width: 14, height: 66, depth: 14, weight: 1.18}
  blocks:
    - {width: 50, height: 12, depth: 50, weight: 2.38, bottom: 36.5}
pad:
  modulus: 6000        # ksi, 6 ksi nonshrink grout (3.5.1); E_pad taken = 6000 ksi (MODEL.md)
  thickness: 1         # in
  depth: 14            # in, column depth
  springs: 64
  spacing: cosine
  damping_law: hunt-crossley
  damping_ratio: 0.05
  tangential_ratio: 0.4
  friction: 0.6        # thesis FE (Appendix)
initial:
  drift: 0.03
solver:
  rtol: 1.0e-6
  duration: 5.0
  output_rate: 1000
sensors:
  - {name: top, x: 0, y: 66}
