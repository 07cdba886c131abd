# A teacher for config/mixed_cart_sets.yaml. Ambiguity after each demonstration:
# 280 -> 24 (3 objects * 2 colours * 1 grasp * 4 places) -> 8 (2 * 2 * 1 * 2)
#     -> 4 (2 * 1 * 1 * 2: a second colour leaves only the wildcard).
demonstrations:
  - {primitive: pick, parameters: {object: cup, colour: red, grasp: top, place: shelf}}
  - {primitive: pick, parameters: {object: bowl, colour: red, grasp: top, place: table}}
  - {primitive: pick, parameters: {object: cup, colour: green, grasp: top, place: shelf}}
candidates:
  pick:
    - {object: plate, colour: blue, grasp: top, place: shelf}
    - {object: bowl, colour: blue, grasp: top, place: table}
