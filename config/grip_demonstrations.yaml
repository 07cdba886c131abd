# A scripted teacher for the paper's grip example: the intention is "grip a ball of any
# colour", shown by gripping a green, a red and a blue ball.
demonstrations:
  - primitive: grip
    parameters: {type: ball, colour: green}
  - primitive: grip
    parameters: {type: ball, colour: red}
  - primitive: grip
    parameters: {type: ball, colour: blue}
# What the robot perceives when it is asked to act (used by the demo's final query).
candidates:
  grip:
    - {type: cube, colour: green}
    - {type: ball, colour: red}
