# The current cart set C_{i,j} of one parameter (paper, Definitions 6 and 9).
string parameter
# Cart-set family: power_set, value_or_wildcard, singletons or explicit.
string family
# Number of value subsets still in the cart set, exact, in decimal.
string size
float64 log2_size
# Distinct values demonstrated so far; every remaining member contains all of them.
string[] demonstrated_values
