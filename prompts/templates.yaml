# Text templates of the offline `template` scenes backend (stages/scenes/template.py).
#
# A description is an opening sentence that lists every object, then detail sentences picked until the
# scene's word budget is spent (see `length`). Slots:
#   {Objects} / {objects}  the object list, capitalised or not ("a steel knife, a polished fork and a plate")
#   {Object} / {object}    the one object of a single-object scene
#   {surface}              in an opener: the surface phrase from materials.yaml ("a wooden table");
#                          elsewhere: its definite form ("the wooden table"); {Surface} capitalised
#   {setting}              in an opener: "" or " in a bright kitchen"; in setting sentences: "in a bright kitchen"
#   {a} {b} {c}            short object names (distinct objects); {part} a part of object a
#   {n} / {N}              the number of objects as a word ("three" / "Three")
#   {phrase} {name} {part} in instructions: the object's identifying phrase, its noun, a part name
# Agreement: "[sg|pl]" picks the first form when object a (in instructions: the target object) is a
# singular noun and the second when it is a plural-only noun (scissors, tongs, headphones):
#   "The {a} [rests|rest] beside the {b}."   "Grasp the {name} at [its|their] {part}."
# Template text outside the slots must not name catalog objects (tests/stages/scenes/test_template_stats.py checks it).
version: 2

grammar:
  # Type / purpose words: they go right before the noun, after colour and material ("a red ceramic coffee
  # mug", "a black plastic wireless mouse"). Every other attribute is an opinion, size, age, shape or
  # condition word and goes before the colour ("a large red ceramic mug").
  purpose_adjectives: [
    alkaline, analog, arcade, "artist's", baking, balloon, ballpoint, bar, barbecue, bath, bathroom,
    battery-powered, bifold, box, camping, "chef's", chamomile, claw, cleaning, coffee, combination, cordless,
    desktop, dessert, detangling, digital, dinner, electric, electronic, energy-saving, felt-tip, five-blade,
    flathead, folding, gaming, garden, gel, handheld, hardcover, house, incandescent, infrared, jam, kitchen,
    locking, manual, masking, mechanical, metal-cutting, metric, needle-nose, noise-cancelling, office,
    optical, paddle, paperback, permanent, picnic, pocket, polarized, power, precision, prescription, pump,
    reading, rechargeable, remote, retractable, school, scientific, scrubbing, serving, solar, souvenir, spice,
    sports, stirring, stovetop, swivel, table, tactical, takeaway, television, touchscreen, tournament,
    travel, travel-size, trigger, universal, vegetable, water, whistling, whitening, whiteboard, wine, wire,
    wireless, woodworking, workshop, wrist, aviator, soup
  ]
  # Origin words go after the colour and before the material ("a ripe red organic apple").
  origin_adjectives: [organic]
  # Condition words the catalog uses as the material of natural things: they go first ("a ripe red apple").
  condition_materials: [fresh, ripe]
  # Materials that already fix the object's colour: a colour word is never added to them
  # ("a cracked black plastic cell phone", not "a cracked red black plastic cell phone").
  fixed_colour_materials: [
    black plastic, white plastic, clear plastic, tinted glass, stainless steel, silver, gold, brass, copper,
    chrome, cast iron, iron, walnut, oak, bamboo, wicker, bristle, cardboard, terracotta, marble, stone, nylon
  ]
  # How a material is written as an adjective where that differs from its name ("a wooden spatula").
  material_words: {wood: wooden, wool: woollen}
  # Parts too generic to carry a detail sentence of their own ("the body of the mug").
  plain_parts: [body]

length:
  # Per scene a word budget min_words + (max_words - min_words) * Beta(a, b) is drawn; detail sentences
  # are added in random order while they fit. The opening sentence alone may be shorter or longer.
  min_words: 10
  max_words: 100
  beta: [1.5, 1.5]

description:
  settings:
    - in a bright kitchen
    - in a cluttered workshop
    - in a quiet home office
    - by a sunny window
    - in a small studio apartment
    - in a school classroom
    - in a busy restaurant kitchen
    - in a garage
    - in a living room
    - at a craft fair stall
    - in a dorm room
    - in a laboratory
    - in a hotel room
    - in a hobby room
    - in a shared office
    - in a rented cabin
    - in a busy cafe
    - at a garage sale
    - in a storage room
    - in a staff break room
    - in a holiday cottage
    - in a basement
    - in a community centre
    - in a student flat
  setting_clause: 0.35     # chance that the opener carries the setting as a clause
  forms:                   # openers for two or more objects
    any:
      - "{Objects} on {surface}{setting}."
      - "{Objects} lie on {surface}{setting}."
      - "{Objects} are arranged on {surface}{setting}."
      - "{Objects} sit together on {surface}{setting}."
      - "{Objects} are scattered across {surface}{setting}."
      - "On {surface}{setting} there are {objects}."
      - "Resting on {surface}{setting} are {objects}."
      - "{Objects} have been left on {surface}{setting}."
      - "Someone has placed {objects} on {surface}{setting}."
      - "{Objects} are laid out on {surface}{setting}."
      - "A few everyday things sit on {surface}{setting}: {objects}."
      - "{Objects} share the space on {surface}{setting}."
      - "There are {objects} on {surface}{setting}."
      - "Spread out on {surface}{setting} are {objects}."
    top_down:
      - "A top-down photo of {objects} laid out on {surface}{setting}."
      - "Seen from directly above, {objects} lie on {surface}{setting}."
      - "An overhead shot shows {objects} on {surface}{setting}."
    angled:
      - "A close-up view of {objects} on {surface}{setting}."
      - "A photo taken at a slight angle shows {objects} on {surface}{setting}."
      - "In this shot, {objects} are gathered on {surface}{setting}."
  single_forms:            # openers for one object
    any:
      - "{Object} on {surface}{setting}."
      - "{Object} lies on {surface}{setting}."
      - "{Object} has been left on {surface}{setting}."
      - "On {surface}{setting} there is {object}."
      - "{Object} sits on its own on {surface}{setting}."
    top_down:
      - "A top-down photo of {object} on {surface}{setting}."
    angled:
      - "A close-up view of {object} on {surface}{setting}."
  setting_sentences:
    - "The photo was taken {setting}."
    - "The scene is set {setting}."
    - "Everything has been put down {setting}."
    - "It looks like a spot {setting}."
  count_sentences:
    - "There are {n} objects in total."
    - "{N} objects are visible in the frame."
    - "Altogether, {n} things can be seen."
    - "The frame holds {n} items."
    - "In all, {n} everyday objects appear in the picture."
  pair_details:
    - "The {a} [rests|rest] beside the {b}."
    - "The {a} [lies|lie] partly on top of the {b}."
    - "The {a} [is|are] placed just in front of the {b}."
    - "The {a} [sits|sit] a little apart from the {b}."
    - "The {a} [points|point] toward the {b}."
    - "The {a} [is|are] tucked close to the {b}."
    - "The {a} [lies|lie] at an angle next to the {b}."
    - "The {a} [overlaps|overlap] the edge of the {b}."
    - "The {a} [is|are] about a hand's width away from the {b}."
    - "Part of the {a} is hidden under the {b}."
    - "The {a} [leans|lean] slightly against the {b}."
    - "To the left of the {b}, the {a} [lies|lie] on [its|their] side."
    - "Just behind the {b}, the {a} [is|are] easy to miss."
    - "The {a} and the {b} are almost touching."
    - "There is a small gap between the {a} and the {b}."
    - "The {a} [has|have] been pushed up against the {b}."
    - "The {a} [lies|lie] diagonally across from the {b}."
    - "One end of the {a} is covered by the {b}."
  group_details:
    - "The {a}, the {b} and the {c} form a loose row."
    - "The {a} [lies|lie] between the {b} and the {c}."
    - "The {a}, the {b} and the {c} are grouped near the centre of the frame."
    - "Near one corner, the {a}, the {b} and the {c} are bunched together."
  single_details:
    - "The {a} [is|are] tilted at an angle."
    - "The {a} [lies|lie] near the edge of the frame."
    - "The {a} [sits|sit] close to the middle of the frame."
    - "The {a} [casts|cast] a soft shadow to one side."
    - "The {a} [looks|look] clean and well kept."
    - "The {a} [appears|appear] to have been used recently."
    - "The {a} [catches|catch] the light."
    - "The {a} [is|are] partly in shadow."
    - "Nobody seems to have touched the {a} for a while."
    - "The {a} [is|are] within easy reach."
    - "The {a} [lies|lie] slightly askew, as if dropped in a hurry."
    - "The {a} [shows|show] a few small signs of wear."
    - "The {a} [has|have] been set down carefully."
    - "The {a} [is|are] turned a little toward the camera."
    - "A faint reflection shows on the {a}."
  part_details:
    - "The {a} [lies|lie] with [its|their] {part} pointing toward the {b}."
    - "The {a} [rests|rest] with [its|their] {part} close to the {b}."
    - "The {a} [is|are] turned with [its|their] {part} toward the camera."
    - "The {a} [lies|lie] with [its|their] {part} nearest the edge of the frame."
    - "You can clearly see the {part} of the {a}."
    - "From this angle, it is easy to make out the {part} of the {a}."
    - "The {a} [is|are] positioned with [its|their] {part} within easy reach."
    - "Light falls across the {part} of the {a}."
  part_states:             # keyed by part name; each sentence is written for that part's number
    handle: ["The handle of the {a} is turned toward the camera.", "The handle of the {a} looks worn from use."]
    handles: ["The handles of the {a} are slightly open.", "The handles of the {a} point toward the camera."]
    blade: ["The blade of the {a} catches the light.", "The blade of the {a} faces away from the camera."]
    blades: ["The blades of the {a} are closed."]
    tines: ["The tines of the {a} are clean and straight."]
    head: ["The head of the {a} points away from the camera."]
    lid: ["The lid of the {a} is closed.", "The lid of the {a} sits slightly crooked."]
    cap: ["The cap of the {a} is screwed on tightly.", "The cap of the {a} is firmly in place."]
    spout: ["The spout of the {a} points to one side."]
    rim: ["The rim of the {a} has a tiny nick.", "The rim of the {a} is clean."]
    leaves: ["The leaves of the {a} are still green."]
    leaf: ["The leaf of the {a} is still green."]
    peel: ["The peel of the {a} has a few brown spots."]
    screen: ["The screen of the {a} is dark."]
    buttons: ["The buttons of the {a} are worn from use."]
    bristles: ["The bristles of the {a} are slightly splayed."]
    strings: ["The strings of the {a} are tight."]
    strap: ["The strap of the {a} is slightly frayed."]
    buckle: ["The buckle of the {a} is polished."]
    cover: ["The cover of the {a} is slightly worn."]
    pages: ["The pages of the {a} are a little dog-eared."]
    wick: ["The wick of the {a} is short and trimmed."]
    lenses: ["The lenses of the {a} are a little smudged."]
    frame: ["The frame of the {a} is scratched in places."]
    dial: ["The dial of the {a} is easy to read."]
    nib: ["The nib of the {a} is slightly inky."]
    lens: ["The lens of the {a} is clean."]
    keycaps: ["The keycaps of the {a} are slightly dusty."]
    icing: ["The icing of the {a} is glossy."]
    frosting: ["The frosting of the {a} is piled high."]
    label: ["The label of the {a} is slightly peeling."]
    wheels: ["The wheels of the {a} are scuffed."]
    cuff: ["The cuff of the {a} is folded over."]
    sole: ["The sole of the {a} is worn thin."]
  surface_details:
    - "{Surface} has a few faint scratches."
    - "{Surface} is clean apart from a few crumbs."
    - "{Surface} shows a subtle texture around the objects."
    - "{Surface} fills most of the frame."
    - "A little dust is visible on {surface}."
    - "The colours of {surface} are slightly muted."
    - "{Surface} looks well used but tidy."
    - "There is plenty of empty space on {surface}."
    - "Near one corner, {surface} is slightly worn."
  lighting:
    - "The scene is lit by soft daylight."
    - "Warm lamp light falls across the scene."
    - "Harsh overhead light casts short, sharp shadows."
    - "The light is dim and bluish, as in the early evening."
    - "Bright morning sun streams in from one side, leaving long shadows across the surface."
    - "Everything is evenly lit, like a product photo."
    - "A single spotlight leaves the corners of the frame in shadow."
    - "Soft, diffuse light from a cloudy sky gives the scene a calm look."
    - "A fluorescent tube overhead gives everything a slightly cold tint."
    - "Late afternoon light gives the whole scene a warm, golden cast."
    - "The lighting is flat and even, with hardly any shadows."
    - "Light from a nearby window falls across the left side of the frame."
    - "The room is fairly dark, and only part of the scene is brightly lit."
    - "A camera flash makes the nearer things look a little brighter."
  views:                   # a scene is shot either from overhead or at an angle; sentences agree with it
    top_down:
      camera:
        - "The picture is taken from directly above."
        - "The camera looks straight down at the scene."
        - "The photo is framed from overhead, like a flat lay."
        - "Shot from above, the layout is easy to read."
      background:
        - "{Surface} runs past every edge of the frame."
        - "Nothing but {surface} is visible around the objects."
        - "The edges of the frame show more of {surface}."
    angled:
      camera:
        - "The camera looks down at a slight angle."
        - "The photo is taken from a low angle, close to the surface."
        - "The shot is taken from standing height, looking down."
        - "The camera is slightly off to one side."
      background:
        - "In the background, a plain wall is slightly out of focus."
        - "The background is softly blurred."
        - "Behind the scene, the corner of a window is just visible."
        - "A blurred shelf can be seen in the distance."
        - "Far in the background, a doorway is out of focus."
        - "The background fades into a soft, neutral blur."
  closing:
    - "The overall scene looks casual, as if someone has just stepped away."
    - "The arrangement feels tidy and uncluttered."
    - "It looks like an ordinary moment in a busy day."
    - "Nothing in the scene looks staged."
    - "The whole arrangement looks slightly messy but lived-in."
    - "Everything is within reach of a person standing nearby."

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
    - "Could you pick up the {phrase}?"
    - "Bring me the {phrase}."
    - "Get the {phrase} for me."
  part:
    - "Grasp the {name} at [its|their] {part}."
    - "Hold the {name} by the {part}."
    - "Pick up the {name} by [its|their] {part}."
    - "Take the {name} by the {part}."
    - "Grab the {part} of the {name}."
    - "Lift the {name} by [its|their] {part}."
    - "Hold the {part} of the {name} and pick [it|them] up."
    - "Use the {part} to pick up the {name}."
