# What one parameter of a hypothesis accepts.
string name
# The accepted values, in value-set order.
string[] values
# True when that is the whole value set (the paper's "?": the parameter does not matter).
bool wildcard
