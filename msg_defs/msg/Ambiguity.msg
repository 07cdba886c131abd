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
