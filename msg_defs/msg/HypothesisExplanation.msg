# One hypothesis (a possible intention of the teacher) with its posterior probability.
# Readable phrase, e.g. "grip a ball of any colour" or "grip a green or blue cube".
string phrase
# Posterior probability of this hypothesis, in [0, 1].
float64 probability
# Number of instances the hypothesis contains, exact, in decimal.
string size
# Cartesian spaces: what each parameter accepts, in the primitive's parameter order.
ParameterSet[] parameter_sets
# Unrestricted space: the instances of the hypothesis (at most 50 listed; see size).
Instance[] instances
