# Free-rocking System 2: the block at the top of the column, its top flush with the column top (bottom at 54 in;
# Table 3-1's Xcg = 51.05 in follows from this placement).
# Kalliontzis (2014), Chapter 3: geometry and weights section 3.5.1, properties
# Table 3-1 (M, I_o, R, alpha, Xcg = 51.05 in, COR), released from 3% initial top
# lateral drift (ITLD, section 3.5.2).
# Column weight INFERRED as 1.18 kip (not the 1220 lb printed in 3.5.1): Table
# 3-1's System 3 (the bare column) has M = 0.0031 k-s^2/in and I_o = 4.64 k-s^2-in,
# which a 14x14x66 in prism has at 1180 lb (1220 lb gives I_o = 4.80); with it
# all seven Table 3-1 columns of all three systems are reproduced (tests/test_specimens.c).
# Pad: 1 in nonshrink grout, E = 6000 ksi (MODEL.md section 1), depth 14 in.
# Body damping: Rayleigh ALPHA = 0.5 1/s, the value the thesis FE used at this
# drift (section 3.6).  Pad damping: Hunt-Crossley, 5% of the pad's vertical mode
# (winkrock's default law; not from the thesis).
# FLEXIBLE COLUMN (issue 4): Fig 3-13 shows System 2's top and bottom rotating
# differently.  Column modulus 3825 ksi: the concrete modulus the Appendix FE
# measured for these units (A.5); gross section (ei_factor 1; a cracked-section
# factor is for the fit to set).  `winkrock modes` prints its fixed-base modes;
# three modes are coupled to the rocking (docs/model.md, "Flexible column").
# The grout pads of Systems 2 and 3 were found inclined (Fig 3-11: beta = 1%); this
# case declares a level pad, as built: see the *_inclined cases for beta = 0.01.
units: kip-in-s
name: system2_free_3pct_flexible
source: "Kalliontzis 2014, Table 3-1 and sections 3.5.1-3.5.2, 3.6 (System 2, ITLD 3%)"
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
  spacing: power         # edges b(1-(1-|t|)^3): clustered at the corners (bench: converges faster than cosine)
  damping_law: hunt-crossley
  damping_ratio: 0.05
  tangential_ratio: 0.4
  friction: 0.6          # thesis FE, Appendix
flexible:
  modulus: 3825          # ksi, A.5
  ei_factor: 1.0
  elements: 40
  modes: 3               # fixed-base bending modes coupled to the rocking
  damping: 0.02          # modal damping ratio (not from the thesis)
initial:
  drift: 0.03
solver:
  rtol: 1.0e-6
  duration: 5.0
  output_rate: 1000
sensors:
  - {name: top, x: 0, y: 66}
  # bottom-edge LEDs of the second instrumentation (Fig 3-5/3-6: four along the
  # bottom edge); positions INFERRED (not printed): 4 in apart, 1 in above the base
  - {name: led1, x: -6, y: 1, bottom: true}
  - {name: led2, x: -2, y: 1, bottom: true}
  - {name: led3, x: 2, y: 1, bottom: true}
  - {name: led4, x: 6, y: 1, bottom: true}
