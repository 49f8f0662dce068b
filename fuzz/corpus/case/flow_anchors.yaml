# A seed for the case parser's fuzzer: flow style, an anchor and an alias, a
# tendon and a sensor list (the parser must accept or reject every mutation
# with a message naming the field).
units: kip-in-s
name: flow_anchors
body: {column: {width: 14, height: 66, depth: 14, weight: &w 1.18}, rayleigh_alpha: 0.5}
pad: {modulus: 6000, thickness: 1, depth: 14, springs: 8, damping_law: kelvin-voigt, damping_ratio: 0.8}
initial: {drift: 0.03}
solver: {duration: 0.5, formulation: condensed}
