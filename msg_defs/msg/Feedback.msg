# The teacher's verdict on an attempt the robot executed (the paper's future work: feedback).
builtin_interfaces/Time stamp
# Unique per verdict (e.g. a UUID); lets a re-sent message be recognised.
string id
# The behaviour primitive, e.g. grip.
string primitive
# The attempted instance: exactly one value for each parameter of the primitive.
ParameterValue[] parameters
# true: the attempt was right (a positive example, like a demonstration for the count);
# false: it was wrong (every hypothesis containing the instance is removed).
bool correct
