# Materials, colour words and table surfaces for the offline procedural
# renderer (stages/render/procedural/) and the scene descriptions.
# Loaded and validated by domain/catalog/ (load_catalog, domain/catalog/materials.py).
#
# materials: name -> {color, jitter, texture, alpha}
#   name     the material word a description may use ("a steel knife").
#   color    [r, g, b] base colour, or null: the scene picks a colour word
#            (objects with `colors: true`) or the renderer a random hue.
#   jitter   per-channel random variation (+-) of the base colour.
#   texture  flat | metal | grain | speckle | fabric | glass | plastic |
#            ceramic | rubber | paper | marble
#   alpha    opacity, 1.0 = opaque; glass ~0.55 lets the surface show through.
#
# Natural things (fruit, vegetables, plush toys) use condition words as their
# material ("a ripe banana", "a fresh carrot", "a plush teddy bear"): those
# entries only choose a texture; the real colour comes from the fixed
# `color` of each catalog part (a yellow peel, a brown stem), or from a colour
# word the object allows (an apple: red / green / yellow).
#
# colors: colour word -> [r, g, b]  (used when a description names a colour)
#
# surfaces: list of {phrase, texture, color, jitter}
#   phrase   used in text as "... on <phrase>", e.g. "a wooden table".
#   texture  any material texture, or tiles | checker. Checker squares
#            alternate `color` with an off-white; tiles get darker grout.
version: 1

materials:
  # metals
  steel:            {color: [150, 154, 160], jitter: 10, texture: metal, alpha: 1.0}
  stainless steel:  {color: [190, 194, 200], jitter: 8, texture: metal, alpha: 1.0}
  aluminium:        {color: [200, 202, 206], jitter: 8, texture: metal, alpha: 1.0}
  chrome:           {color: [210, 214, 222], jitter: 6, texture: metal, alpha: 1.0}
  brass:            {color: [196, 160, 72], jitter: 10, texture: metal, alpha: 1.0}
  copper:           {color: [186, 104, 64], jitter: 12, texture: metal, alpha: 1.0}
  gold:             {color: [216, 178, 70], jitter: 8, texture: metal, alpha: 1.0}
  silver:           {color: [196, 198, 204], jitter: 6, texture: metal, alpha: 1.0}
  cast iron:        {color: [58, 58, 62], jitter: 6, texture: speckle, alpha: 1.0}
  iron:             {color: [92, 94, 98], jitter: 8, texture: metal, alpha: 1.0}
  # woods
  wood:             {color: [160, 112, 66], jitter: 22, texture: grain, alpha: 1.0}
  oak:              {color: [178, 134, 82], jitter: 14, texture: grain, alpha: 1.0}
  walnut:           {color: [104, 70, 44], jitter: 12, texture: grain, alpha: 1.0}
  bamboo:           {color: [206, 174, 112], jitter: 12, texture: grain, alpha: 1.0}
  # plastics and rubbers
  plastic:          {color: null, jitter: 14, texture: plastic, alpha: 1.0}
  black plastic:    {color: [34, 34, 38], jitter: 6, texture: plastic, alpha: 1.0}
  white plastic:    {color: [232, 232, 228], jitter: 6, texture: plastic, alpha: 1.0}
  clear plastic:    {color: [214, 228, 236], jitter: 6, texture: glass, alpha: 0.6}
  rubber:           {color: [46, 46, 48], jitter: 8, texture: rubber, alpha: 1.0}
  silicone:         {color: null, jitter: 12, texture: rubber, alpha: 1.0}
  # ceramics and glass
  ceramic:          {color: null, jitter: 12, texture: ceramic, alpha: 1.0}
  porcelain:        {color: [240, 240, 236], jitter: 5, texture: ceramic, alpha: 1.0}
  stoneware:        {color: [150, 120, 96], jitter: 14, texture: speckle, alpha: 1.0}
  enamel:           {color: null, jitter: 10, texture: ceramic, alpha: 1.0}
  glass:            {color: [200, 224, 230], jitter: 6, texture: glass, alpha: 0.55}
  tinted glass:     {color: [70, 110, 80], jitter: 10, texture: glass, alpha: 0.75}
  # soft and organic
  fabric:           {color: null, jitter: 14, texture: fabric, alpha: 1.0}
  canvas:           {color: [196, 182, 150], jitter: 12, texture: fabric, alpha: 1.0}
  leather:          {color: [110, 66, 38], jitter: 16, texture: rubber, alpha: 1.0}
  paper:            {color: [236, 232, 220], jitter: 6, texture: paper, alpha: 1.0}
  cardboard:        {color: [182, 144, 100], jitter: 12, texture: paper, alpha: 1.0}
  wax:              {color: [238, 228, 200], jitter: 10, texture: ceramic, alpha: 1.0}
  marble:           {color: [226, 224, 220], jitter: 8, texture: marble, alpha: 1.0}
  stone:            {color: [128, 124, 118], jitter: 12, texture: speckle, alpha: 1.0}
  wicker:           {color: [186, 146, 90], jitter: 14, texture: fabric, alpha: 1.0}
  felt:             {color: null, jitter: 10, texture: fabric, alpha: 1.0}
  bristle:          {color: [220, 206, 176], jitter: 14, texture: fabric, alpha: 1.0}
  foam:             {color: [236, 206, 90], jitter: 14, texture: speckle, alpha: 1.0}
  nylon:            {color: [236, 234, 222], jitter: 8, texture: flat, alpha: 1.0}
  cotton:           {color: null, jitter: 12, texture: fabric, alpha: 1.0}
  wool:             {color: null, jitter: 14, texture: fabric, alpha: 1.0}
  silk:             {color: null, jitter: 8, texture: plastic, alpha: 1.0}
  terracotta:       {color: [184, 96, 60], jitter: 12, texture: ceramic, alpha: 1.0}
  # natural condition words (colour from the catalog part; see header)
  fresh:            {color: null, jitter: 10, texture: speckle, alpha: 1.0}
  ripe:             {color: null, jitter: 10, texture: speckle, alpha: 1.0}
  plush:            {color: null, jitter: 12, texture: fabric, alpha: 1.0}

colors:
  red:      [200, 40, 40]
  blue:     [40, 80, 200]
  navy:     [30, 40, 100]
  green:    [50, 150, 60]
  yellow:   [236, 200, 40]
  orange:   [236, 130, 30]
  purple:   [120, 60, 160]
  pink:     [236, 130, 170]
  black:    [30, 30, 32]
  white:    [238, 238, 236]
  grey:     [128, 130, 134]
  teal:     [30, 140, 140]
  brown:    [120, 76, 40]
  beige:    [214, 196, 160]
  maroon:   [120, 30, 40]
  turquoise: [60, 200, 200]
  lime:     [150, 210, 60]
  cream:    [240, 228, 196]

surfaces:
  - {phrase: a wooden table, texture: grain, color: [150, 104, 62], jitter: 18}
  - {phrase: a dark wooden desk, texture: grain, color: [90, 60, 40], jitter: 12}
  - {phrase: a marble countertop, texture: marble, color: [222, 220, 216], jitter: 6}
  - {phrase: a white desk, texture: flat, color: [232, 232, 228], jitter: 6}
  - {phrase: a granite kitchen counter, texture: speckle, color: [110, 106, 104], jitter: 10}
  - {phrase: a grey carpet, texture: fabric, color: [126, 126, 130], jitter: 8}
  - {phrase: a tiled floor, texture: tiles, color: [206, 200, 188], jitter: 10}
  - {phrase: a picnic blanket, texture: checker, color: [190, 44, 44], jitter: 10}
  - {phrase: a metal workbench, texture: metal, color: [140, 144, 150], jitter: 8}
  - {phrase: a glass table, texture: glass, color: [150, 176, 180], jitter: 6}
  - {phrase: a linen tablecloth, texture: fabric, color: [226, 218, 200], jitter: 8}
  - {phrase: a concrete floor, texture: speckle, color: [150, 148, 144], jitter: 10}
  - {phrase: a bamboo mat, texture: grain, color: [200, 170, 110], jitter: 10}
  - {phrase: a blue checkered tablecloth, texture: checker, color: [60, 90, 170], jitter: 8}
  - {phrase: a black rubber mat, texture: rubber, color: [44, 44, 46], jitter: 6}
  - {phrase: a sheet of paper, texture: paper, color: [240, 238, 230], jitter: 4}
  - {phrase: a green cutting mat, texture: plastic, color: [50, 110, 80], jitter: 6}
  # containers the objects lie in (seen from above, their floor fills the frame)
  - {phrase: a wooden serving tray, texture: grain, color: [172, 120, 72], jitter: 12}
  - {phrase: the bottom of a cardboard box, texture: paper, color: [186, 150, 106], jitter: 6}
  - {phrase: a plastic storage tray, texture: plastic, color: [200, 204, 210], jitter: 6}
  - {phrase: a metal baking sheet, texture: metal, color: [168, 170, 174], jitter: 6}
