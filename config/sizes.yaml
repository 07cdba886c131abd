# Sizes straight from perception: the paper's value set s, m, l, xl (Section 2), measured as a
# width in metres and learned as an interval (a teacher who grips an m and an l ball means
# "m to l", never "s or l but not m"). type and colour are power sets (H').
# `bins` are the numeric edges between the sizes: below 0.03 is s, [0.03, 0.06) m, [0.06, 0.10)
# l, 0.10 and above xl; a demonstration, a verdict or a candidate may give the size as a
# number as text ('0.047', read as m) or by name ('l').
# Initial ambiguity: 3 (type) * 7 (colour) * 10 (size intervals) = 210; after a green ball of
# width 0.047: 2 * 4 * 6 = 48; after a green ball of size l as well: 2 * 4 * 4 = 32.
/**:
  ros__parameters:
    primitives: [grip]
    grip:
      space: power_set
      parameters: [type, colour, size]
      type:
        values: [cube, ball]
      colour:
        values: [red, green, blue]
      size:
        values: [s, m, l, xl]           # in their order: an interval is a run of them
        cart_set: interval
        bins: [0.03, 0.06, 0.10]        # metres
