# Two primitives learned at once, each with its own value sets, space and preference bias.
# Each publishes its own latched state on ambiguity/<primitive>.
/**:
  ros__parameters:
    primitives: [grip, place]
    # support, most_specific or bayesian: used when a choose_parameters request names none.
    choose_strategy: support
    grip:
      # The paper's grip example in H' (power sets), with the Bayesian preference bias.
      space: power_set
      noise: 0.0
      noun_parameter: type
      parameters: [type, colour]
      type:
        values: [cube, ball]
        prior_relevant: 0.5
      colour:
        values: [red, green, blue]
        prior_relevant: 0.5
    place:
      # Where to put the object: in H'' (a single value or the wildcard "?").
      space: value_or_wildcard
      noise: 0.05
      parameters: [location, orientation]
      location:
        values: [table, shelf, bin]
      orientation:
        values: [upright, sideways]
        prior_relevant: 0.3
