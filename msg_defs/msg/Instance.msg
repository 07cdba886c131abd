# An instance (paper, Definition 1): one value for every parameter of a primitive.
# The order of the entries does not matter; names must be those of the primitive's parameters.
ParameterValue[] parameters
