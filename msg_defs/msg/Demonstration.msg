# What behaviour recognition saw the teacher demonstrate: one positive example of the intention.
builtin_interfaces/Time stamp
# Unique per demonstration (e.g. a UUID or "session-42/7"); lets a re-sent message be recognised.
# Required: non-empty, at most 256 characters, never reused for other content.
string id
# The behaviour primitive, e.g. grip.
string primitive
# The demonstrated instance: exactly one value for each parameter of the primitive.
ParameterValue[] parameters
