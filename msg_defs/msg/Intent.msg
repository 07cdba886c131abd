# The most probable intention for one primitive, in the shape of hri_actions_msgs/msg/Intent
# (same field names, types and constants), so intent consumers of ROS4HRI can read it.
# Published latched on intent/<primitive> after every state change (docs/interfaces.md).

# The intended action: the primitive's name (e.g. "pick"); a custom string, as the
# hri_actions_msgs constants below allow.
string action

string ENGAGE_WITH = "__intent_engage_with__"
string MOVE_TO = "__intent_move_to__"
string GUIDE = "__intent_guide__"
string GRAB_OBJECT = "__intent_grab_object__"
string BRING_OBJECT = "__intent_bring_object__"
string PLACE_OBJECT = "__intent_place_object__"
string GREET = "__intent_greet__"
string SAY = "__intent_say__"
string PRESENT_CONTENT = "__intent_present_content__"
string PERFORM_MOTION = "__intent_perform_motion__"
string START_ACTIVITY = "__intent_start_activity__"
string STOP_ACTIVITY = "__intent_stop_activity__"

# A JSON object with what instantiates the action: the chosen value per parameter and the
# acceptable values per parameter (docs/interfaces.md gives the keys).
string data

# Who expressed the intent (not the publishing node): one of the constants below or a person id.
string source

string ROBOT_ITSELF = "__myself__"
string REMOTE_SUPERVISOR = "__remote_supervisor__"
string UNKNOWN_AGENT = "__unknown_agent__"
string UNKNOWN = "__unknown__"

# How the intent was conveyed; one of the MODALITY_ constants.
string modality

string MODALITY_SPEECH = "speech"
string MODALITY_MOTION = "motion"
string MODALITY_TOUCHSCREEN = "touchscreen"
string MODALITY_OTHER = "other"
string MODALITY_INTERNAL = "internal"

# A scheduling hint: 0 lowest, 128 default, 255 highest.
uint8 priority

# From 0.0 (none) to 1.0 (full): here the posterior probability of the most probable intention.
float32 confidence
