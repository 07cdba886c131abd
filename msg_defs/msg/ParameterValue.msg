# One parameter of a behaviour primitive and the value it took, e.g. name: colour, value: green.
string name
string value
