# What to execute for one parameter: the values the chosen hypothesis accepts, and one of them.
string name
string[] acceptable_values
string value
# The numbers the chosen value stands for, for a parameter with bins: '[0.03, 0.06)' (lower
# edge included, upper excluded; '(-inf, ...' and '..., inf)' for the outer bins); empty otherwise.
string numeric_range
