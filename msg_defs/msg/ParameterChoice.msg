# What to execute for one parameter: the values the chosen hypothesis accepts, and one of them.
string name
string[] acceptable_values
string value
