# What showing one instance would do, in expectation (see srv/SuggestDemonstration).
# Index into the request's candidates (or into the tried instances when none were given).
int32 index
Instance instance
# Share of the remaining hypotheses containing it: the chance it is intended, by count.
float64 support
# Exact ambiguity if the teacher shows it (it is intended) or calls it wrong, in decimal
# (empty when astronomically long).
string ambiguity_if_shown
string ambiguity_if_wrong
# Exact expected ambiguity after the answer, (|H_x|^2 + |H_not x|^2) / |H|, as "p/q" or an
# integer; empty when |H| is too large to hold exactly (expected_log2_ambiguity still holds).
string expected_ambiguity
float64 expected_log2_ambiguity
# Entropy criterion only (NaN otherwise): posterior probability that it is intended, the
# expected posterior entropy after the answer and the information gain, in bits.
float64 probability
float64 expected_entropy_bits
float64 information_gain_bits
