# One prompt version of the LLM scenes backends (stages/scenes/llm.py). Every file named here goes into
# the prompt's fingerprint (scenes.prompt.version + sha256 of these files), which is written with every
# scene (the `prompt` field) and into the request cache key. Change a file => new fingerprint => the
# requests are sent again. To change the wording, copy this folder to a new version and point
# scenes.prompt.version at it.
version: scene-v1
# The system message: the paper's Table 1 steps, in order, joined by blank lines.
steps:
  - 1-scene.md        # scene description: <Object.1><Object.2>...<Verb><Container_Object>, rich lexicon
  - 2-parts.md        # object list and part lists, most graspable part first
  - 3-instructions.md # grasp instructions at object and part level
  - 4-output.md       # the JSON reply, its fields and the checks it must pass
request: request.md   # the user message of one request (slots below)
repair: repair.md     # the one repair turn: the reply's problems sent back
themes: themes.yaml   # settings a request asks for (drawn per sample)
