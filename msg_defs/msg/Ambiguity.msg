# Ambiguity (paper, Definition 5): the size of the current hypothesis space of one primitive.
builtin_interfaces/Time stamp
string primitive
# unrestricted (the power set of the instance space, H-hat) or cartesian (product of cart sets).
string space_kind
# Demonstrations accepted for this primitive so far.
uint64 demonstrations
# Exact ambiguity in decimal. Empty only when decimal_omitted is true.
string ambiguity
# True when the exact decimal would be astronomically long; log2_ambiguity is still exact.
bool decimal_omitted
float64 log2_ambiguity
# Per-parameter cart sets; empty for the unrestricted space.
CartSetState[] cart_sets
# True when no hypothesis is left (ambiguity 0): the demonstrations contradict the space.
bool collapsed
# Teacher feedback accepted so far: attempts called right, attempts called wrong, and the
# distinct wrong instances. The ambiguity above already excludes every hypothesis holding one.
uint64 positive_feedback
uint64 negative_feedback
uint64 negatives
# The posterior over the hypotheses (size principle, per-parameter priors, noise): its entropy
# in bits and the effective number of hypotheses 2^entropy (inf past float range).
bool posterior_available
float64 posterior_entropy_bits
float64 effective_hypotheses
# The most probable hypothesis as a phrase (e.g. "grip a green ball") and its probability.
string most_probable
float64 most_probable_probability
# Why the posterior is unavailable, when it is (NaN in the float fields then).
string posterior_note
