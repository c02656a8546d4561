# Text templates of the offline `template` scenes backend (stages/scenes/template.py).
# Slots: {objects} the object list ("a steel knife, a polished fork and a ceramic plate"),
# {surface} a surface phrase from materials.yaml ("a wooden table"), {setting}, {lighting},
# {a}/{b} short object names, {phrase} an object's identifying phrase ("red plastic mug"),
# {name} its noun, {part} a part name. A form starting with "{Objects}" capitalises the list.
version: 1
description:
  forms:
    - "{Objects} on {surface}."
    - "{Objects} on {surface}{setting}."
    - "{Objects} lie on {surface}{setting}."
    - "{Objects} are arranged on {surface}{setting}."
    - "{Objects} sit together on {surface}{setting}."
    - "{Objects} are scattered across {surface}{setting}."
    - "On {surface} there are {objects}{setting}."
    - "Resting on {surface}{setting} are {objects}."
    - "A close-up view of {objects} on {surface}."
    - "A top-down photo of {objects} laid out on {surface}."
    - "{Objects} have been left on {surface}{setting}."
    - "Someone has placed {objects} on {surface}{setting}."
  settings:
    - " in a bright kitchen"
    - " in a cluttered workshop"
    - " in a quiet home office"
    - " by a sunny window"
    - " in a small studio apartment"
    - " in a school classroom"
    - " in a busy restaurant kitchen"
    - " in a garage"
    - " in a living room"
    - " at a craft fair stall"
    - " in a dorm room"
    - " in a laboratory"
  lighting:
    - "The scene is lit by soft daylight."
    - "Warm lamp light falls across the scene."
    - "Harsh overhead light casts short shadows."
    - "The light is dim and bluish, as in the early evening."
    - "Bright morning sun streams in from one side."
    - "Everything is evenly lit, like a product photo."
    - "A single spotlight leaves the corners in shadow."
  details:
    - "The {a} rests beside the {b}."
    - "The {a} lies partly on top of the {b}."
    - "The {a} is placed just in front of the {b}."
    - "The {a} sits a little apart from the {b}."
    - "The {a} points toward the {b}."
    - "The {a} is tucked close to the {b}."
    - "The {a} lies at an angle next to the {b}."
    - "The {a} overlaps the edge of the {b}."
  single_details:
    - "The {a} is tilted at an angle."
    - "The {a} lies near the edge."
    - "The {a} sits in the middle of the frame."
instructions:
  object:
    - "Give me the {phrase}."
    - "Hand me the {phrase}."
    - "Pass me the {phrase}, please."
    - "Pick up the {phrase}."
    - "I need the {phrase}."
    - "Can you bring me the {phrase}?"
    - "Fetch the {phrase}."
    - "Please grab the {phrase}."
  part:
    - "Grasp the {name} at its {part}."
    - "Hold the {name} by the {part}."
    - "Pick up the {name} by its {part}."
    - "Take the {name} by the {part}."
    - "Grab the {part} of the {name}."
    - "Lift the {name} by its {part}."
