cmake_minimum_required(VERSION 3.8)
project(lfd_ambiguity_msgs)

find_package(ament_cmake REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(rosidl_default_generators REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/ParameterValue.msg"
  "msg/Instance.msg"
  "msg/Demonstration.msg"
  "msg/CartSetState.msg"
  "msg/Ambiguity.msg"
  "msg/ParameterChoice.msg"
  "srv/ChooseParameters.srv"
  "srv/Reset.srv"
  "msg/Feedback.msg"
  "msg/ParameterSet.msg"
  "msg/HypothesisExplanation.msg"
  "msg/SuggestedDemonstration.msg"
  "msg/Intent.msg"
  "srv/GiveFeedback.srv"
  "srv/ExplainHypotheses.srv"
  "srv/SuggestDemonstration.srv"
  DEPENDENCIES builtin_interfaces
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
