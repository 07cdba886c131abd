# The default demonstration sequence of `make figure2` (the paper shows "12 fixed
# demonstrations" in Figure 2 but does not list them). The teacher's intention here is
# "grip a small or medium ball, of any colour and any label": twelve distinct instances, all
# balls, sizes s and m only, every colour and every label shown.
#
# Expected (exact): Ĥ = 2^144 - 1, then 2^143, 2^142, ..., 2^132 (halves every step: each
# instance is new). H' = 19845, 2048, 512, 128, 64, 32, 16, 8, then 8 to the end: the type
# ({ball} or {cube, ball}) and the size (any superset of {s, m}) can never be narrowed by
# positive demonstrations alone. H'' = 420, 16, 4, 2, then 2 ((ball, ?, ?, ?) and
# (?, ?, ?, ?)). H''' = 144, 1, then 0 from the second demonstration on: a singleton space
# cannot hold two different instances.
demonstrations:
  - {primitive: grip, parameters: {type: ball, colour: green, size: s, label: a}}
  - {primitive: grip, parameters: {type: ball, colour: red, size: s, label: b}}
  - {primitive: grip, parameters: {type: ball, colour: blue, size: m, label: a}}
  - {primitive: grip, parameters: {type: ball, colour: green, size: m, label: c}}
  - {primitive: grip, parameters: {type: ball, colour: red, size: s, label: d}}
  - {primitive: grip, parameters: {type: ball, colour: blue, size: s, label: e}}
  - {primitive: grip, parameters: {type: ball, colour: green, size: m, label: f}}
  - {primitive: grip, parameters: {type: ball, colour: red, size: m, label: a}}
  - {primitive: grip, parameters: {type: ball, colour: blue, size: s, label: b}}
  - {primitive: grip, parameters: {type: ball, colour: green, size: s, label: c}}
  - {primitive: grip, parameters: {type: ball, colour: red, size: m, label: e}}
  - {primitive: grip, parameters: {type: ball, colour: blue, size: m, label: d}}
