# The learning scenario of Section 3 of Bensch & Hellström: four value sets, 2*3*4*6 = 144
# instances. The paper leaves the parameters of V3 and V4 unnamed; here they are `size` and
# `label`. `space` is H' (power_set); `lfd_figure2` replays the same value sets in all four
# spaces (unrestricted, power_set, value_or_wildcard, singletons) for Figure 2.
/**:
  ros__parameters:
    primitives: [grip]
    grip:
      space: power_set
      parameters: [type, colour, size, label]
      type:
        values: [cube, ball]
      colour:
        values: [red, green, blue]
      size:
        values: [s, m, l, xl]
      label:
        values: [a, b, c, d, e, f]
