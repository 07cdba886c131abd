# The paper's grip example (Bensch & Hellström, Section 2): type {cube, ball},
# colour {red, green, blue}, learned in the power-set Cartesian space H'.
/**:
  ros__parameters:
    primitives: [grip]
    grip:
      # unrestricted (H-hat), power_set (H'), value_or_wildcard (H''), singletons (H''')
      space: power_set
      parameters: [type, colour]
      type:
        values: [cube, ball]
      colour:
        values: [red, green, blue]
