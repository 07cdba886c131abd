# Custom and mixed cart sets (Definition 6): every parameter of one primitive may use its own
# cart-set family. `space` is the default family; a parameter's `cart_set` overrides it; an
# `explicit` cart set lists its members, each a comma-separated subset of the value set.
# Initial ambiguity: 5 (object) * 4 (colour) * 2 (grasp) * 7 (place) = 280.
/**:
  ros__parameters:
    primitives: [pick]
    pick:
      space: power_set
      parameters: [object, colour, grasp, place]
      object:
        values: [cup, bowl, plate]
        cart_set: explicit
        # One object; "something to pour into" (cup or bowl); or any object. No other subset
        # (e.g. "cup or plate") can be the teacher's intention.
        members: ['cup', 'bowl', 'plate', 'cup, bowl', 'cup, bowl, plate']
      colour:
        values: [red, green, blue]
        cart_set: value_or_wildcard     # one colour, or any colour (H'')
      grasp:
        values: [top, side]
        cart_set: singletons            # exactly the demonstrated grasp (H''')
      place:
        values: [shelf, table, sink]    # no cart_set: the space's power_set (H')
