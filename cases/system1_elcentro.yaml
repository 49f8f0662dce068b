# System 1 (free rocking) upright under El Centro 1940 N-S at its recorded scale
# (issue 14; docs/ground.md). The specimen is cases/system1_free_3pct.yaml's
# (Kalliontzis 2014, Table 3-1 and sections 3.5.1-3.5.2, 3.6: geometry, weights,
# the 6000 ksi grout pad, Rayleigh ALPHA 0.5 1/s), released from rest (drift 0)
# into the record; the record is cases/ground/elCentro.AT2 (its PEER header kept:
# Peknold version, 1559 points at 0.02 s, in g). PGA 0.32 g against the block's
# uplift acceleration g tan(alpha) = 0.178 g: it rocks, and stays up.
units: kip-in-s
name: system1_elcentro
source: "Kalliontzis 2014, Table 3-1 and sections 3.5.1-3.5.2, 3.6 (System 1); El Centro 1940 N-S (PEER)"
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
initial:
  drift: 0.0
solver:
  rtol: 1.0e-6
  duration: 12.0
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
ground:
  horizontal:
    record: ground/elCentro.AT2
    scale: 1.0
