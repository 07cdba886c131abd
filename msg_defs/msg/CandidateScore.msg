# One candidate of a choose_parameters request, scored by the strategy used.
# Index into the request's candidates.
int32 index
# support: share of remaining hypotheses containing it; most_specific: the same share;
# bayesian: posterior probability that the intention contains it. In [0, 1].
float64 confidence
# Whether the strategy would execute it (support/bayesian: confidence > 0; most_specific:
# inside the most specific remaining hypothesis).
bool acceptable
