# Offline object catalog: everyday graspable objects, their part lists and
# 2-D part geometry for the procedural renderer (stages/render/procedural/).
# Loaded and validated by domain/catalog/ (load_catalog); see its shapes.py
# and objects.py for the exact rules.
#
# Per object:
#   key         unique snake_case id
#   name        noun used in text; plural optional (default name + "s")
#   lvis        the EXACT LVIS v1 category name (prompts/lvis_v1_categories.tsv)
#   length      [min, max] rendered length in px of the object's long axis at
#               a 416 px image; scaled by min(H, W) / 416
#   attributes  >= 3 adjectives for descriptions
#   materials   material words an object's description may use (keys of
#               prompts/materials.yaml); the chosen one colours every part
#               that has no own `materials`
#   colors      true / false (default): whether a colour word may describe the
#               object, or a list of the colour words it allows; a colour word
#               tints the parts that use the object's material
#   parts       ORDERED, most graspable part first; each part has a unique
#               name, >= 1 shape, optional own `materials` and an optional
#               fixed `color` [r, g, b] (natural things: peel, stem, leaf).
#
# Natural objects (fruit, vegetables, plush toys) use a condition word as
# their material (ripe, fresh, plush): it only picks a texture; the colour
# comes from each part's fixed `color`, or from a colour word the object
# allows (an apple: red / green / yellow).
#
# Object frame: x to the right along the object's long axis, y DOWN (image
# convention), units = fractions of the object's length; shapes fit in
# x, y in [-0.5, 0.5] (the loader rejects anything outside [-0.6, 0.6]).
# Angles in degrees from +x towards +y (clockwise on screen).
# Side-view objects (mug, kettle, bottle, ...) are drawn as silhouettes.
#
# Shapes:
#   rect     {center: [x, y], size: [w, h], radius: corner radius (0), angle (0)}
#   ellipse  {center, radii: [rx, ry], angle (0)}
#   polygon  {points: [[x, y], ...]}                       (>= 3 points)
#   ring     {center, radii: [rx, ry] of the band's centre line, thickness,
#             arc: [start_deg, end_deg] (default [0, 360]), angle (0)}
#   line     {points: [[x, y], ...] polyline (>= 2), width}
#   z        optional on any shape: draw order within the object (higher on
#            top; default 0; ties in list order, later on top)
# Every part must keep a visible mask of >= ~40 px at the minimum length
# (tests/stages/render/test_render_procedural.py checks this).
#
# Text rules (tests/stages/scenes/test_template_stats.py checks them): names (and plurals)
# are distinct across the catalog; several object types may share an LVIS
# category (bread knife, paring knife, cleaver: knife). A part, attribute or
# material never names another catalog object ("keys" of a laptop next to a
# key) and a part never repeats a word of its object's name. A plural-only
# noun (scissors, headphones) has plural == name and is written "a pair of".
# Attributes are opinion / size / age / shape / condition words, or type words
# listed as purpose adjectives in prompts/templates.yaml; never colour or
# material words.
version: 1
objects:
  - key: knife
    name: knife
    plural: knives
    lvis: knife
    length: [110, 190]
    attributes: [sharp, polished, shiny, old, brand-new, kitchen, "chef's"]
    materials: [stainless steel, steel]
    colors: false
    parts:
      - name: handle
        materials: [wood, black plastic, walnut]
        shapes:
          - {type: rect, center: [-0.3, 0.005], size: [0.4, 0.1], radius: 0.04}
      - name: blade
        shapes:
          - {type: polygon, points: [[-0.115, -0.05], [0.3, -0.048], [0.5, -0.042], [0.42, 0.0], [0.3, 0.035], [0.12, 0.06], [-0.115, 0.062]]}
          - {type: rect, center: [-0.1, 0.006], size: [0.03, 0.13], radius: 0.01}
  - key: fork
    name: fork
    lvis: fork
    length: [105, 175]
    attributes: [shiny, polished, dinner, clean, old, heavy]
    materials: [stainless steel, steel, silver, plastic]
    colors: false
    parts:
      - name: handle
        shapes:
          - {type: rect, center: [-0.28, 0.0], size: [0.44, 0.075], radius: 0.035}
      - name: neck
        shapes:
          - {type: polygon, points: [[-0.07, -0.024], [0.1, -0.04], [0.2, -0.07], [0.2, 0.07], [0.1, 0.04], [-0.07, 0.024]]}
      - name: tines
        shapes:
          - {type: line, points: [[0.19, -0.057], [0.48, -0.057]], width: 0.02}
          - {type: line, points: [[0.19, -0.019], [0.48, -0.019]], width: 0.02}
          - {type: line, points: [[0.19, 0.019], [0.48, 0.019]], width: 0.02}
          - {type: line, points: [[0.19, 0.057], [0.48, 0.057]], width: 0.02}
  - key: spoon
    name: spoon
    lvis: spoon
    length: [95, 165]
    attributes: [shiny, polished, dessert, clean, small, bent]
    materials: [stainless steel, steel, silver, plastic]
    colors: false
    parts:
      - name: handle
        shapes:
          - {type: polygon, points: [[-0.48, -0.04], [-0.44, -0.05], [0.0, -0.03], [0.14, -0.022], [0.14, 0.022], [0.0, 0.03], [-0.44, 0.05], [-0.48, 0.04]]}
      - name: head
        shapes:
          - {type: ellipse, center: [0.3, 0.0], radii: [0.2, 0.11]}
  - key: spatula
    name: spatula
    lvis: spatula
    length: [120, 190]
    attributes: [flexible, heat-resistant, kitchen, sturdy, flat, worn]
    materials: [silicone, stainless steel, plastic, black plastic]
    colors: true
    parts:
      - name: handle
        materials: [wood, black plastic, bamboo]
        shapes:
          - {type: rect, center: [-0.29, 0.0], size: [0.42, 0.09], radius: 0.04}
      - name: blade
        shapes:
          - {type: polygon, points: [[-0.09, -0.028], [0.08, -0.04], [0.14, -0.14], [0.48, -0.16], [0.5, -0.12], [0.5, 0.12], [0.48, 0.16], [0.14, 0.14], [0.08, 0.04], [-0.09, 0.028]]}
  - key: ladle
    name: ladle
    lvis: ladle
    length: [130, 200]
    attributes: [deep, shiny, soup, large, kitchen, sturdy]
    materials: [stainless steel, plastic, black plastic, silicone]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: rect, center: [-0.13, 0.0], size: [0.7, 0.06], radius: 0.03}
          - {type: ring, center: [-0.44, 0.0], radii: [0.035, 0.02], thickness: 0.02}
      - name: head
        shapes:
          - {type: ellipse, center: [0.33, 0.0], radii: [0.165, 0.165]}
  - key: mug
    name: mug
    lvis: mug
    length: [75, 115]
    attributes: [coffee, large, chipped, glossy, favourite, tall]
    materials: [ceramic, porcelain, stoneware, enamel]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: ring, center: [0.2, 0.0], radii: [0.17, 0.2], thickness: 0.09, arc: [-90, 90]}
      - name: body
        shapes:
          - {type: rect, center: [-0.1, 0.0], size: [0.62, 0.84], radius: 0.06, z: 1}
          - {type: rect, center: [-0.1, -0.4], size: [0.64, 0.05], radius: 0.02, z: 1}
  - key: cup
    name: cup
    lvis: cup
    length: [70, 110]
    attributes: [disposable, empty, small, takeaway, tall, clean]
    materials: [paper, plastic, clear plastic, ceramic]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: polygon, points: [[-0.44, -0.36], [0.5, -0.26], [0.5, 0.26], [-0.44, 0.36]]}
      - name: rim
        shapes:
          - {type: rect, center: [-0.465, 0.0], size: [0.07, 0.78], radius: 0.025}
  - key: bottle
    name: bottle
    lvis: bottle
    length: [100, 160]
    attributes: [empty, full, tall, refillable, reusable, sealed]
    materials: [glass, plastic, clear plastic, tinted glass]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.2, 0.0], size: [0.6, 0.32], radius: 0.06}
      - name: neck
        shapes:
          - {type: polygon, points: [[-0.1, -0.16], [-0.2, -0.1], [-0.26, -0.065], [-0.39, -0.06], [-0.39, 0.06], [-0.26, 0.065], [-0.2, 0.1], [-0.1, 0.16]]}
      - name: cap
        materials: [plastic, aluminium, white plastic]
        shapes:
          - {type: rect, center: [-0.44, 0.0], size: [0.12, 0.15], radius: 0.02}
  - key: wine_glass
    name: wine glass
    lvis: wineglass
    length: [95, 150]
    attributes: [elegant, empty, delicate, tall, clean, half-full]
    materials: [glass, tinted glass]
    colors: false
    parts:
      - name: stem
        shapes:
          - {type: rect, center: [0.22, 0.0], size: [0.42, 0.045], radius: 0.015}
      - name: body
        shapes:
          - {type: polygon, points: [[-0.48, -0.15], [-0.42, -0.188], [-0.32, -0.205], [-0.2, -0.2], [-0.1, -0.175], [-0.03, -0.12], [0.02, -0.05], [0.03, 0.0], [0.02, 0.05], [-0.03, 0.12], [-0.1, 0.175], [-0.2, 0.2], [-0.32, 0.205], [-0.42, 0.188], [-0.48, 0.15]]}
      - name: base
        shapes:
          - {type: rect, center: [0.465, 0.0], size: [0.06, 0.38], radius: 0.025}
  - key: plate
    name: plate
    lvis: plate
    length: [120, 200]
    attributes: [round, dinner, clean, empty, flat, large]
    materials: [ceramic, porcelain, plastic, paper, enamel]
    colors: true
    parts:
      - name: rim
        shapes:
          - {type: ring, center: [0.0, 0.0], radii: [0.43, 0.43], thickness: 0.14}
      - name: base
        shapes:
          - {type: ellipse, center: [0.0, 0.0], radii: [0.37, 0.37], z: -1}
  - key: bowl
    name: bowl
    lvis: bowl
    length: [95, 160]
    attributes: [deep, round, empty, soup, small, shallow]
    materials: [ceramic, porcelain, glass, wood, plastic, stainless steel]
    colors: true
    parts:
      - name: rim
        shapes:
          - {type: rect, center: [0.0, -0.2], size: [1.0, 0.075], radius: 0.03}
      - name: body
        shapes:
          - {type: polygon, points: [[0.48, -0.17], [0.473, -0.088], [0.451, -0.009], [0.416, 0.065], [0.368, 0.132], [0.309, 0.19], [0.24, 0.237], [0.164, 0.272], [0.083, 0.293], [0.0, 0.3], [-0.083, 0.293], [-0.164, 0.272], [-0.24, 0.237], [-0.309, 0.19], [-0.368, 0.132], [-0.416, 0.065], [-0.451, -0.009], [-0.473, -0.088], [-0.48, -0.17]]}
          - {type: rect, center: [0.0, 0.29], size: [0.36, 0.1], radius: 0.03}
  - key: frying_pan
    name: frying pan
    lvis: frying_pan
    length: [150, 230]
    attributes: [non-stick, heavy, large, hot, well-used, round]
    materials: [cast iron, stainless steel, aluminium, copper]
    colors: false
    parts:
      - name: handle
        materials: [black plastic, wood, cast iron]
        shapes:
          - {type: rect, center: [0.29, 0.0], size: [0.42, 0.075], radius: 0.035}
          - {type: rect, center: [0.12, 0.0], size: [0.1, 0.1], radius: 0.02}
      - name: body
        shapes:
          - {type: ellipse, center: [-0.18, 0.0], radii: [0.32, 0.32], z: 1}
          - {type: ring, center: [-0.18, 0.0], radii: [0.3, 0.3], thickness: 0.035, z: 2}
  - key: saucepan
    name: saucepan
    lvis: saucepan
    length: [130, 200]
    attributes: [deep, heavy, small, shiny, well-used, dented]
    materials: [stainless steel, aluminium, copper, enamel]
    colors: false
    parts:
      - name: handle
        materials: [black plastic, wood]
        shapes:
          - {type: rect, center: [0.25, -0.2], size: [0.5, 0.065], radius: 0.03, angle: -8}
      - name: body
        shapes:
          - {type: rect, center: [-0.2, 0.06], size: [0.58, 0.42], radius: 0.04, z: 1}
          - {type: rect, center: [-0.2, -0.16], size: [0.64, 0.05], radius: 0.02, z: 1}
  - key: kettle
    name: kettle
    lvis: kettle
    length: [95, 145]
    attributes: [electric, shiny, old-fashioned, whistling, large, stovetop]
    materials: [stainless steel, plastic, enamel, copper]
    colors: true
    parts:
      - name: handle
        materials: [black plastic]
        shapes:
          - {type: ring, center: [0.0, -0.06], radii: [0.24, 0.26], thickness: 0.065, arc: [180, 360]}
      - name: body
        shapes:
          - {type: ellipse, center: [0.0, 0.12], radii: [0.32, 0.3], z: 1}
          - {type: rect, center: [0.0, 0.38], size: [0.52, 0.08], radius: 0.03, z: 1}
      - name: spout
        shapes:
          - {type: polygon, points: [[0.22, 0.02], [0.44, -0.15], [0.5, -0.14], [0.48, -0.1], [0.3, 0.2]]}
      - name: lid
        shapes:
          - {type: ellipse, center: [0.0, -0.165], radii: [0.15, 0.05], z: 2}
          - {type: ellipse, center: [0.0, -0.22], radii: [0.05, 0.04], z: 2}
  - key: teapot
    name: teapot
    lvis: teapot
    length: [95, 145]
    attributes: [floral, antique, small, round, glazed, chipped]
    materials: [ceramic, porcelain, cast iron, glass]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: ring, center: [-0.2, 0.07], radii: [0.16, 0.14], thickness: 0.06, arc: [90, 270]}
      - name: body
        shapes:
          - {type: ellipse, center: [-0.02, 0.09], radii: [0.28, 0.24], z: 1}
          - {type: rect, center: [-0.02, 0.32], size: [0.3, 0.06], radius: 0.02, z: 1}
      - name: spout
        shapes:
          - {type: polygon, points: [[0.2, 0.04], [0.4, -0.1], [0.47, -0.17], [0.5, -0.15], [0.45, -0.06], [0.26, 0.24]]}
      - name: lid
        shapes:
          - {type: ellipse, center: [-0.02, -0.15], radii: [0.15, 0.05], z: 2}
          - {type: ellipse, center: [-0.02, -0.21], radii: [0.045, 0.04], z: 2}
  - key: cutting_board
    name: cutting board
    lvis: chopping_board
    length: [150, 230]
    attributes: [thick, rectangular, scratched, large, clean, worn]
    materials: [wood, bamboo, plastic, marble]
    colors: false
    parts:
      - name: handle
        shapes:
          - {type: ring, center: [-0.4, 0.0], radii: [0.07, 0.09], thickness: 0.05}
          - {type: rect, center: [-0.33, 0.0], size: [0.06, 0.2], radius: 0.01}
      - name: body
        shapes:
          - {type: rect, center: [0.07, 0.0], size: [0.86, 0.58], radius: 0.05, z: 1}
  - key: rolling_pin
    name: rolling pin
    lvis: rolling_pin
    length: [130, 200]
    attributes: [smooth, floury, long, heavy, classic, worn]
    materials: [wood, bamboo, marble, stainless steel]
    colors: false
    parts:
      - name: handle
        shapes:
          - {type: rect, center: [-0.4, 0.0], size: [0.2, 0.075], radius: 0.035}
          - {type: rect, center: [0.4, 0.0], size: [0.2, 0.075], radius: 0.035}
      - name: barrel
        shapes:
          - {type: rect, center: [0.0, 0.0], size: [0.62, 0.16], radius: 0.03, z: 1}
  - key: whisk
    name: whisk
    lvis: eggbeater
    length: [105, 165]
    attributes: [balloon, wire, kitchen, small, sturdy, clean]
    materials: [stainless steel, steel]
    colors: false
    parts:
      - name: handle
        materials: [black plastic, wood, silicone, stainless steel]
        shapes:
          - {type: rect, center: [-0.3, 0.0], size: [0.4, 0.085], radius: 0.04, z: 1}
      - name: wires
        shapes:
          - {type: ring, center: [0.21, 0.0], radii: [0.29, 0.16], thickness: 0.022}
          - {type: ring, center: [0.21, 0.0], radii: [0.29, 0.1], thickness: 0.022}
          - {type: ring, center: [0.21, 0.0], radii: [0.29, 0.045], thickness: 0.022}
  - key: tongs
    name: tongs
    plural: tongs
    lvis: tongs
    length: [110, 170]
    attributes: [kitchen, serving, locking, long, sturdy, barbecue]
    materials: [stainless steel, silicone, black plastic]
    colors: false
    parts:
      - name: handle
        materials: [stainless steel, black plastic]
        shapes:
          - {type: line, points: [[-0.46, -0.02], [0.18, -0.085]], width: 0.075}
          - {type: line, points: [[-0.46, 0.02], [0.18, 0.085]], width: 0.075}
          - {type: ring, center: [-0.46, 0.0], radii: [0.035, 0.045], thickness: 0.03, arc: [90, 270]}
      - name: tips
        shapes:
          - {type: line, points: [[0.2, -0.088], [0.47, -0.112]], width: 0.1}
          - {type: line, points: [[0.2, 0.088], [0.47, 0.112]], width: 0.1}
  - key: corkscrew
    name: corkscrew
    lvis: corkscrew
    length: [85, 130]
    attributes: [wine, spiral, classic, sturdy, simple, old]
    materials: [steel, stainless steel, brass]
    colors: false
    parts:
      - name: handle
        materials: [wood, black plastic, walnut]
        shapes:
          - {type: rect, center: [-0.44, 0.0], size: [0.12, 0.72], radius: 0.05}
      - name: worm
        shapes:
          - {type: rect, center: [-0.28, 0.0], size: [0.24, 0.06], radius: 0.02}
          - {type: line, points: [[-0.16, 0.0], [-0.1, 0.05], [-0.04, -0.05], [0.02, 0.05], [0.08, -0.05], [0.14, 0.05], [0.2, -0.05], [0.26, 0.05], [0.32, -0.05], [0.38, 0.05], [0.44, -0.05], [0.5, 0.0]], width: 0.035}
  - key: wooden_spoon
    name: wooden spoon
    lvis: wooden_spoon
    length: [115, 180]
    attributes: [long, stirring, worn, smooth, kitchen, stained]
    materials: [wood, bamboo, walnut, oak]
    colors: false
    parts:
      - name: handle
        shapes:
          - {type: rect, center: [-0.17, 0.0], size: [0.66, 0.065], radius: 0.03}
      - name: head
        shapes:
          - {type: ellipse, center: [0.32, 0.0], radii: [0.18, 0.105]}
  - key: measuring_cup
    name: measuring cup
    lvis: measuring_cup
    length: [95, 150]
    attributes: [graduated, baking, small, handy, kitchen, heatproof]
    materials: [stainless steel, plastic, glass, clear plastic]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: rect, center: [-0.3, 0.0], size: [0.42, 0.13], radius: 0.055}
      - name: body
        shapes:
          - {type: ellipse, center: [0.18, 0.0], radii: [0.31, 0.31], z: 1}
          - {type: ring, center: [0.18, 0.0], radii: [0.29, 0.29], thickness: 0.04, z: 2}
  - key: peeler
    name: peeler
    lvis: peeler_(tool_for_fruit_and_vegetables)
    length: [85, 135]
    attributes: [vegetable, swivel, sharp, small, handy, kitchen]
    materials: [stainless steel, steel]
    colors: false
    parts:
      - name: handle
        materials: [black plastic, plastic, silicone, wood]
        shapes:
          - {type: rect, center: [-0.2, 0.0], size: [0.6, 0.14], radius: 0.065}
      - name: blade
        shapes:
          - {type: ring, center: [0.3, 0.0], radii: [0.17, 0.075], thickness: 0.035}
          - {type: line, points: [[0.16, 0.0], [0.44, 0.0]], width: 0.03}
          - {type: rect, center: [0.11, 0.0], size: [0.08, 0.06], radius: 0.01}
  - key: grater
    name: grater
    lvis: grater
    length: [100, 150]
    attributes: [box, sharp, four-sided, kitchen, sturdy, rusty]
    materials: [stainless steel, steel]
    colors: false
    parts:
      - name: handle
        materials: [black plastic, stainless steel]
        shapes:
          - {type: ring, center: [-0.36, 0.0], radii: [0.11, 0.16], thickness: 0.05, arc: [90, 270]}
      - name: body
        shapes:
          - {type: polygon, points: [[-0.36, -0.22], [0.5, -0.3], [0.5, 0.3], [-0.36, 0.22]], z: 1}
  - key: pitcher
    name: pitcher
    lvis: pitcher_(vessel_for_liquid)
    length: [100, 150]
    attributes: [tall, water, empty, full, large, classic]
    materials: [glass, ceramic, plastic, stainless steel]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: ring, center: [-0.08, 0.27], radii: [0.24, 0.15], thickness: 0.07, arc: [0, 180]}
      - name: body
        shapes:
          - {type: rect, center: [0.04, 0.0], size: [0.9, 0.56], radius: 0.05, z: 1}
      - name: spout
        shapes:
          - {type: polygon, points: [[-0.38, -0.28], [-0.5, -0.36], [-0.49, -0.2], [-0.38, -0.14]], z: 1}
  - key: water_bottle
    name: water bottle
    lvis: water_bottle
    length: [95, 150]
    attributes: [reusable, insulated, sports, full, dented, tall]
    materials: [plastic, stainless steel, aluminium, clear plastic]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.1, 0.0], size: [0.8, 0.3], radius: 0.07}
      - name: cap
        materials: [black plastic, plastic, stainless steel]
        shapes:
          - {type: rect, center: [-0.39, 0.0], size: [0.2, 0.22], radius: 0.035}
          - {type: ring, center: [-0.47, 0.0], radii: [0.025, 0.05], thickness: 0.02}
  - key: jar
    name: jar
    lvis: jar
    length: [70, 110]
    attributes: [empty, sealed, small, labelled, jam, spice]
    materials: [glass, clear plastic, ceramic]
    colors: false
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.07, 0.0], size: [0.84, 0.8], radius: 0.12}
      - name: lid
        materials: [aluminium, plastic, brass]
        shapes:
          - {type: rect, center: [-0.42, 0.0], size: [0.14, 0.74], radius: 0.03}
  - key: salt_shaker
    name: salt shaker
    lvis: saltshaker
    length: [60, 95]
    attributes: [small, full, table, refillable, classic, half-empty]
    materials: [glass, ceramic, porcelain, clear plastic]
    colors: false
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.13, 0.0], size: [0.74, 0.52], radius: 0.1}
      - name: cap
        materials: [stainless steel, chrome, plastic]
        shapes:
          - {type: rect, center: [-0.33, 0.0], size: [0.3, 0.46], radius: 0.14}
  - key: pepper_mill
    name: pepper mill
    lvis: pepper_mill
    length: [95, 150]
    attributes: [tall, classic, adjustable, kitchen, heavy, refillable]
    materials: [wood, walnut, stainless steel, black plastic, clear plastic]
    colors: false
    parts:
      - name: body
        shapes:
          - {type: polygon, points: [[-0.26, -0.12], [-0.05, -0.09], [0.1, -0.12], [0.5, -0.16], [0.5, 0.16], [0.1, 0.12], [-0.05, 0.09], [-0.26, 0.12]]}
      - name: top
        shapes:
          - {type: rect, center: [-0.34, 0.0], size: [0.2, 0.26], radius: 0.08}
          - {type: ellipse, center: [-0.46, 0.0], radii: [0.05, 0.06]}
  - key: bottle_opener
    name: bottle opener
    lvis: bottle_opener
    length: [75, 120]
    attributes: [handy, small, sturdy, classic, bar, magnetic]
    materials: [stainless steel, steel, brass]
    colors: false
    parts:
      - name: handle
        materials: [wood, black plastic, rubber]
        shapes:
          - {type: rect, center: [-0.18, 0.0], size: [0.62, 0.14], radius: 0.06}
      - name: head
        shapes:
          - {type: ring, center: [0.3, 0.0], radii: [0.14, 0.14], thickness: 0.1, arc: [40, 320], z: 1}
          - {type: rect, center: [0.15, 0.0], size: [0.08, 0.2], radius: 0.02, z: 1}
  - key: scissors
    name: scissors
    plural: scissors
    lvis: scissors
    length: [95, 155]
    attributes: [sharp, office, large, pointed, sturdy, kitchen]
    materials: [plastic, black plastic, stainless steel]
    colors: true
    parts:
      - name: handles
        shapes:
          - {type: ring, center: [-0.3, -0.12], radii: [0.15, 0.09], thickness: 0.055, angle: 12}
          - {type: ring, center: [-0.3, 0.12], radii: [0.13, 0.085], thickness: 0.055, angle: -12}
          - {type: line, points: [[-0.16, -0.085], [0.0, -0.025]], width: 0.06}
          - {type: line, points: [[-0.17, 0.085], [0.0, 0.025]], width: 0.06}
      - name: blades
        materials: [stainless steel, steel]
        shapes:
          - {type: polygon, points: [[-0.02, -0.05], [0.5, -0.004], [0.49, 0.012], [-0.02, 0.025]], z: 1}
          - {type: polygon, points: [[-0.02, 0.05], [0.5, 0.004], [0.49, -0.012], [-0.02, -0.025]], z: 1}
          - {type: ellipse, center: [0.0, 0.0], radii: [0.035, 0.035], z: 2}
  - key: screwdriver
    name: screwdriver
    lvis: screwdriver
    length: [100, 160]
    attributes: [flathead, magnetic, long, insulated, worn, precision]
    materials: [plastic, rubber, wood]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: rect, center: [-0.28, 0.0], size: [0.44, 0.15], radius: 0.07}
          - {type: rect, center: [-0.04, 0.0], size: [0.06, 0.1], radius: 0.02}
      - name: shaft
        materials: [steel, chrome]
        shapes:
          - {type: rect, center: [0.21, 0.0], size: [0.5, 0.045]}
          - {type: polygon, points: [[0.44, -0.035], [0.5, -0.03], [0.5, 0.03], [0.44, 0.035]]}
  - key: hammer
    name: hammer
    lvis: hammer
    length: [110, 170]
    attributes: [claw, heavy, sturdy, old, rusty, well-used]
    materials: [wood, rubber, black plastic]
    colors: false
    parts:
      - name: handle
        shapes:
          - {type: rect, center: [-0.08, 0.0], size: [0.84, 0.095], radius: 0.045}
      - name: head
        materials: [steel, iron]
        shapes:
          - {type: rect, center: [0.4, 0.0], size: [0.16, 0.14], radius: 0.02, z: 1}
          - {type: rect, center: [0.4, 0.13], size: [0.12, 0.14], radius: 0.01, z: 1}
          - {type: rect, center: [0.4, 0.215], size: [0.15, 0.05], radius: 0.015, z: 1}
          - {type: polygon, points: [[0.33, -0.06], [0.47, -0.06], [0.45, -0.14], [0.4, -0.22], [0.31, -0.29], [0.29, -0.26], [0.34, -0.18], [0.35, -0.11]], z: 1}
  - key: wrench
    name: wrench
    lvis: wrench
    length: [100, 160]
    attributes: [heavy, metric, sturdy, greasy, combination, old]
    materials: [steel, chrome, stainless steel]
    colors: false
    parts:
      - name: handle
        shapes:
          - {type: rect, center: [0.0, 0.0], size: [0.64, 0.1], radius: 0.04}
      - name: head
        shapes:
          - {type: ring, center: [0.38, 0.0], radii: [0.085, 0.085], thickness: 0.07}
          - {type: ring, center: [-0.39, 0.0], radii: [0.075, 0.075], thickness: 0.08, arc: [215, 505]}
  - key: pliers
    name: pliers
    plural: pliers
    lvis: pliers
    length: [95, 150]
    attributes: [needle-nose, insulated, heavy-duty, small, sturdy, gripping]
    materials: [plastic, rubber, black plastic]
    colors: true
    parts:
      - name: handles
        shapes:
          - {type: line, points: [[-0.04, -0.03], [-0.47, -0.13]], width: 0.085}
          - {type: line, points: [[-0.04, 0.03], [-0.47, 0.13]], width: 0.085}
      - name: jaws
        materials: [steel, chrome]
        shapes:
          - {type: polygon, points: [[-0.02, -0.065], [0.5, -0.015], [0.5, 0.015], [-0.02, 0.065]], z: 1}
          - {type: ellipse, center: [0.0, 0.0], radii: [0.075, 0.075], z: 1}
  - key: paintbrush
    name: paintbrush
    lvis: paintbrush
    length: [100, 165]
    attributes: [wide, clean, "artist's", flat, worn, paint-stained]
    materials: [wood, plastic, bamboo]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: polygon, points: [[-0.5, -0.028], [0.1, -0.04], [0.1, 0.04], [-0.5, 0.028]]}
      - name: ferrule
        materials: [aluminium, brass, silver]
        shapes:
          - {type: rect, center: [0.17, 0.0], size: [0.15, 0.11], radius: 0.015}
      - name: bristles
        materials: [bristle]
        shapes:
          - {type: polygon, points: [[0.24, -0.05], [0.42, -0.06], [0.5, -0.03], [0.5, 0.03], [0.42, 0.06], [0.24, 0.05]]}
  - key: handsaw
    name: handsaw
    lvis: handsaw
    length: [140, 210]
    attributes: [sharp, toothed, woodworking, long, old, rusty]
    materials: [wood, plastic, black plastic]
    colors: false
    parts:
      - name: handle
        shapes:
          - {type: ring, center: [-0.38, 0.0], radii: [0.09, 0.13], thickness: 0.075}
          - {type: rect, center: [-0.29, 0.0], size: [0.05, 0.3], radius: 0.02}
      - name: blade
        materials: [steel]
        shapes:
          - {type: polygon, points: [[-0.28, -0.16], [0.5, -0.05], [0.5, 0.02], [-0.28, 0.16]], z: -1}
  - key: mallet
    name: mallet
    lvis: mallet
    length: [100, 155]
    attributes: [heavy, soft-faced, sturdy, workshop, old, worn]
    materials: [wood, bamboo]
    colors: false
    parts:
      - name: handle
        shapes:
          - {type: rect, center: [-0.1, 0.0], size: [0.8, 0.075], radius: 0.035}
      - name: head
        materials: [rubber, wood, black plastic]
        shapes:
          - {type: rect, center: [0.38, 0.0], size: [0.24, 0.42], radius: 0.05, z: 1}
  - key: drill
    name: drill
    lvis: drill
    length: [105, 160]
    attributes: [cordless, power, heavy, rechargeable, electric, compact]
    materials: [plastic, black plastic]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: polygon, points: [[-0.24, -0.1], [-0.04, -0.1], [-0.1, 0.25], [-0.3, 0.25]]}
          - {type: rect, center: [-0.2, 0.32], size: [0.36, 0.14], radius: 0.03, z: 1}
      - name: body
        shapes:
          - {type: rect, center: [-0.07, -0.2], size: [0.62, 0.22], radius: 0.09, z: 1}
      - name: chuck
        materials: [black plastic, steel]
        shapes:
          - {type: rect, center: [0.3, -0.2], size: [0.12, 0.15], radius: 0.02}
          - {type: line, points: [[0.35, -0.2], [0.49, -0.2]], width: 0.03}
  - key: tape_measure
    name: tape measure
    lvis: tape_measure
    length: [75, 115]
    attributes: [retractable, metric, pocket, handy, sturdy, worn]
    materials: [plastic, black plastic]
    colors: true
    parts:
      - name: case
        shapes:
          - {type: rect, center: [-0.15, 0.0], size: [0.7, 0.72], radius: 0.2, z: 1}
          - {type: ellipse, center: [-0.15, 0.0], radii: [0.12, 0.12], z: 2}
      - name: blade
        materials: [steel]
        color: [236, 200, 50]
        shapes:
          - {type: rect, center: [0.31, 0.25], size: [0.4, 0.09]}
          - {type: rect, center: [0.485, 0.25], size: [0.03, 0.14]}
  - key: flashlight
    name: flashlight
    lvis: flashlight
    length: [90, 145]
    attributes: [bright, rechargeable, small, waterproof, tactical, handy]
    materials: [aluminium, black plastic, plastic]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [-0.13, 0.0], size: [0.74, 0.16], radius: 0.04}
          - {type: ellipse, center: [-0.05, -0.08], radii: [0.04, 0.025], z: 1}
      - name: head
        shapes:
          - {type: polygon, points: [[0.22, -0.09], [0.5, -0.14], [0.5, 0.14], [0.22, 0.09]]}
  - key: hair_dryer
    name: hair dryer
    lvis: hair_dryer
    length: [110, 165]
    attributes: [compact, powerful, travel, electric, foldable, hot]
    materials: [plastic, black plastic, white plastic]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: polygon, points: [[-0.2, -0.05], [0.0, -0.05], [-0.06, 0.45], [-0.22, 0.45]]}
      - name: body
        shapes:
          - {type: rect, center: [-0.04, -0.2], size: [0.56, 0.3], radius: 0.13, z: 1}
      - name: nozzle
        shapes:
          - {type: polygon, points: [[0.22, -0.28], [0.5, -0.25], [0.5, -0.15], [0.22, -0.12]]}
  - key: magnifying_glass
    name: magnifying glass
    plural: magnifying glasses
    lvis: hand_glass
    length: [100, 160]
    attributes: [round, handheld, reading, large, old, scratched]
    materials: [black plastic, wood, brass]
    colors: false
    parts:
      - name: handle
        shapes:
          - {type: rect, center: [-0.3, 0.0], size: [0.4, 0.09], radius: 0.045}
      - name: rim
        shapes:
          - {type: ring, center: [0.21, 0.0], radii: [0.27, 0.27], thickness: 0.05, z: 1}
          - {type: rect, center: [-0.09, 0.0], size: [0.06, 0.07]}
      - name: lens
        materials: [glass]
        shapes:
          - {type: ellipse, center: [0.21, 0.0], radii: [0.25, 0.25]}
  - key: pen
    name: pen
    lvis: pen
    length: [85, 135]
    attributes: [ballpoint, gel, retractable, new, chewed, cheap]
    materials: [plastic, black plastic, aluminium, brass]
    colors: true
    parts:
      - name: barrel
        shapes:
          - {type: rect, center: [-0.21, 0.0], size: [0.58, 0.07], radius: 0.03}
          - {type: polygon, points: [[-0.5, -0.025], [-0.48, -0.035], [-0.48, 0.035], [-0.5, 0.025]]}
      - name: cap
        shapes:
          - {type: rect, center: [0.3, 0.0], size: [0.4, 0.085], radius: 0.035, z: 1}
          - {type: line, points: [[0.14, -0.052], [0.44, -0.052]], width: 0.02, z: 2}
  - key: pencil
    name: pencil
    lvis: pencil
    length: [90, 140]
    attributes: [sharpened, short, new, chewed, blunt, long]
    materials: [wood]
    colors: true
    parts:
      - name: body
        color: [236, 184, 40]
        shapes:
          - {type: rect, center: [-0.05, 0.0], size: [0.74, 0.08]}
      - name: tip
        materials: [wood]
        color: [226, 196, 150]
        shapes:
          - {type: polygon, points: [[0.32, -0.04], [0.5, 0.0], [0.32, 0.04]]}
      - name: rubber
        materials: [rubber]
        color: [236, 140, 150]
        shapes:
          - {type: rect, center: [-0.45, 0.0], size: [0.1, 0.08], radius: 0.02, z: 1}
  - key: marker
    name: marker
    lvis: marker
    length: [85, 130]
    attributes: [permanent, whiteboard, felt-tip, thick, new, dry]
    materials: [plastic]
    colors: true
    parts:
      - name: body
        materials: [white plastic, black plastic]
        shapes:
          - {type: rect, center: [-0.1, 0.0], size: [0.8, 0.13], radius: 0.04}
      - name: cap
        shapes:
          - {type: rect, center: [0.34, 0.0], size: [0.32, 0.145], radius: 0.045, z: 1}
          - {type: rect, center: [-0.48, 0.0], size: [0.04, 0.1], z: 1}
  - key: stapler
    name: stapler
    lvis: stapler_(stapling_machine)
    length: [100, 155]
    attributes: [office, heavy-duty, desktop, full, compact, jammed]
    materials: [black plastic, plastic, steel]
    colors: true
    parts:
      - name: top
        shapes:
          - {type: polygon, points: [[-0.5, 0.03], [-0.46, -0.1], [-0.3, -0.15], [0.36, -0.15], [0.46, -0.11], [0.5, -0.05], [0.48, 0.04], [-0.5, 0.05]], z: 1}
      - name: base
        materials: [black plastic, steel]
        shapes:
          - {type: rect, center: [0.0, 0.11], size: [1.0, 0.1], radius: 0.03}
          - {type: ellipse, center: [-0.42, 0.04], radii: [0.06, 0.06]}
  - key: calculator
    name: calculator
    lvis: calculator
    length: [85, 135]
    attributes: [pocket, scientific, solar, old, handheld, basic]
    materials: [black plastic, plastic, white plastic]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.0, 0.0], size: [1.0, 0.64], radius: 0.06}
      - name: screen
        materials: [plastic]
        color: [150, 172, 140]
        shapes:
          - {type: rect, center: [-0.31, 0.0], size: [0.2, 0.5], radius: 0.02, z: 1}
      - name: buttons
        materials: [rubber, plastic]
        color: [80, 80, 88]
        shapes:
          - {type: rect, center: [-0.02, -0.18], size: [0.1, 0.09], radius: 0.02, z: 1}
          - {type: rect, center: [-0.02, -0.06], size: [0.1, 0.09], radius: 0.02, z: 1}
          - {type: rect, center: [-0.02, 0.06], size: [0.1, 0.09], radius: 0.02, z: 1}
          - {type: rect, center: [-0.02, 0.18], size: [0.1, 0.09], radius: 0.02, z: 1}
          - {type: rect, center: [0.11, -0.18], size: [0.1, 0.09], radius: 0.02, z: 1}
          - {type: rect, center: [0.11, -0.06], size: [0.1, 0.09], radius: 0.02, z: 1}
          - {type: rect, center: [0.11, 0.06], size: [0.1, 0.09], radius: 0.02, z: 1}
          - {type: rect, center: [0.11, 0.18], size: [0.1, 0.09], radius: 0.02, z: 1}
          - {type: rect, center: [0.24, -0.18], size: [0.1, 0.09], radius: 0.02, z: 1}
          - {type: rect, center: [0.24, -0.06], size: [0.1, 0.09], radius: 0.02, z: 1}
          - {type: rect, center: [0.24, 0.06], size: [0.1, 0.09], radius: 0.02, z: 1}
          - {type: rect, center: [0.24, 0.18], size: [0.1, 0.09], radius: 0.02, z: 1}
          - {type: rect, center: [0.37, -0.18], size: [0.1, 0.09], radius: 0.02, z: 1}
          - {type: rect, center: [0.37, -0.06], size: [0.1, 0.09], radius: 0.02, z: 1}
          - {type: rect, center: [0.37, 0.06], size: [0.1, 0.09], radius: 0.02, z: 1}
          - {type: rect, center: [0.37, 0.18], size: [0.1, 0.09], radius: 0.02, z: 1}
  - key: book
    name: book
    lvis: book
    length: [100, 160]
    attributes: [hardcover, thick, old, closed, paperback, dog-eared]
    materials: [paper, leather, cardboard, fabric]
    colors: true
    parts:
      - name: cover
        shapes:
          - {type: rect, center: [0.02, 0.0], size: [0.94, 0.7], radius: 0.02, z: 1}
      - name: spine
        shapes:
          - {type: rect, center: [-0.465, 0.0], size: [0.07, 0.72], radius: 0.015, z: 2}
      - name: pages
        materials: [paper]
        shapes:
          - {type: rect, center: [0.05, 0.022], size: [0.92, 0.69], radius: 0.01}
  - key: notebook
    name: notebook
    lvis: notebook
    length: [95, 150]
    attributes: [spiral-bound, ruled, small, new, worn, lined]
    materials: [paper, cardboard, plastic]
    colors: true
    parts:
      - name: cover
        shapes:
          - {type: rect, center: [0.04, 0.0], size: [0.9, 0.72], radius: 0.02}
      - name: spiral
        materials: [steel, black plastic]
        shapes:
          - {type: line, points: [[-0.49, -0.3], [-0.4, -0.3]], width: 0.025, z: 1}
          - {type: line, points: [[-0.49, -0.24], [-0.4, -0.24]], width: 0.025, z: 1}
          - {type: line, points: [[-0.49, -0.18], [-0.4, -0.18]], width: 0.025, z: 1}
          - {type: line, points: [[-0.49, -0.12], [-0.4, -0.12]], width: 0.025, z: 1}
          - {type: line, points: [[-0.49, -0.06], [-0.4, -0.06]], width: 0.025, z: 1}
          - {type: line, points: [[-0.49, 0.0], [-0.4, 0.0]], width: 0.025, z: 1}
          - {type: line, points: [[-0.49, 0.06], [-0.4, 0.06]], width: 0.025, z: 1}
          - {type: line, points: [[-0.49, 0.12], [-0.4, 0.12]], width: 0.025, z: 1}
          - {type: line, points: [[-0.49, 0.18], [-0.4, 0.18]], width: 0.025, z: 1}
          - {type: line, points: [[-0.49, 0.24], [-0.4, 0.24]], width: 0.025, z: 1}
          - {type: line, points: [[-0.49, 0.3], [-0.4, 0.3]], width: 0.025, z: 1}
  - key: clipboard
    name: clipboard
    lvis: clipboard
    length: [110, 170]
    attributes: [office, sturdy, letter-size, worn, empty, battered]
    materials: [wood, plastic, cardboard, aluminium]
    colors: false
    parts:
      - name: board
        shapes:
          - {type: rect, center: [0.04, 0.0], size: [0.92, 0.68], radius: 0.03}
      - name: clip
        materials: [steel, chrome]
        shapes:
          - {type: rect, center: [-0.38, 0.0], size: [0.12, 0.32], radius: 0.03, z: 1}
          - {type: ring, center: [-0.45, 0.0], radii: [0.025, 0.06], thickness: 0.02, z: 1}
  - key: computer_mouse
    name: computer mouse
    plural: computer mice
    lvis: mouse_(computer_equipment)
    length: [80, 120]
    attributes: [wireless, optical, ergonomic, gaming, small, worn]
    materials: [plastic, black plastic, white plastic]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: ellipse, center: [0.05, 0.0], radii: [0.44, 0.25]}
      - name: buttons
        shapes:
          - {type: polygon, points: [[-0.37, -0.02], [-0.3, -0.14], [-0.17, -0.21], [-0.02, -0.24], [-0.02, -0.02]], z: 1}
          - {type: polygon, points: [[-0.37, 0.02], [-0.3, 0.14], [-0.17, 0.21], [-0.02, 0.24], [-0.02, 0.02]], z: 1}
      - name: wheel
        materials: [rubber]
        shapes:
          - {type: rect, center: [-0.2, 0.0], size: [0.12, 0.065], radius: 0.025, z: 2}
  - key: remote_control
    name: remote control
    lvis: remote_control
    length: [95, 145]
    attributes: [television, universal, old, slim, infrared, sticky]
    materials: [black plastic, plastic, white plastic]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.0, 0.0], size: [1.0, 0.26], radius: 0.08}
      - name: buttons
        materials: [rubber]
        color: [90, 90, 96]
        shapes:
          - {type: ellipse, center: [-0.38, 0.0], radii: [0.045, 0.045], z: 1}
          - {type: ellipse, center: [-0.22, -0.055], radii: [0.03, 0.03], z: 1}
          - {type: ellipse, center: [-0.22, 0.055], radii: [0.03, 0.03], z: 1}
          - {type: ellipse, center: [-0.12, -0.055], radii: [0.03, 0.03], z: 1}
          - {type: ellipse, center: [-0.12, 0.055], radii: [0.03, 0.03], z: 1}
          - {type: ellipse, center: [-0.02, -0.055], radii: [0.03, 0.03], z: 1}
          - {type: ellipse, center: [-0.02, 0.055], radii: [0.03, 0.03], z: 1}
          - {type: ellipse, center: [0.08, -0.055], radii: [0.03, 0.03], z: 1}
          - {type: ellipse, center: [0.08, 0.055], radii: [0.03, 0.03], z: 1}
          - {type: ellipse, center: [0.18, -0.055], radii: [0.03, 0.03], z: 1}
          - {type: ellipse, center: [0.18, 0.055], radii: [0.03, 0.03], z: 1}
          - {type: rect, center: [0.24, 0.0], size: [0.1, 0.14], radius: 0.03, z: 1}
  - key: cell_phone
    name: cell phone
    lvis: cellular_telephone
    length: [80, 125]
    attributes: [new, cracked, slim, touchscreen, old, unlocked]
    materials: [black plastic, aluminium, plastic, glass]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.0, 0.0], size: [1.0, 0.5], radius: 0.08}
      - name: screen
        materials: [black plastic]
        color: [24, 30, 44]
        shapes:
          - {type: rect, center: [0.0, 0.0], size: [0.88, 0.43], radius: 0.05, z: 1}
  - key: toothbrush
    name: toothbrush
    lvis: toothbrush
    length: [90, 140]
    attributes: [soft, new, used, manual, worn, firm]
    materials: [plastic, bamboo, silicone]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: polygon, points: [[-0.5, -0.035], [-0.45, -0.045], [0.15, -0.025], [0.22, -0.03], [0.22, 0.03], [0.15, 0.025], [-0.45, 0.045], [-0.5, 0.035]]}
      - name: head
        shapes:
          - {type: rect, center: [0.36, 0.0], size: [0.28, 0.1], radius: 0.045}
      - name: bristles
        materials: [white plastic, plastic]
        shapes:
          - {type: ellipse, center: [0.27, -0.03], radii: [0.017, 0.013], z: 1}
          - {type: ellipse, center: [0.27, 0.0], radii: [0.017, 0.013], z: 1}
          - {type: ellipse, center: [0.27, 0.03], radii: [0.017, 0.013], z: 1}
          - {type: ellipse, center: [0.312, -0.03], radii: [0.017, 0.013], z: 1}
          - {type: ellipse, center: [0.312, 0.0], radii: [0.017, 0.013], z: 1}
          - {type: ellipse, center: [0.312, 0.03], radii: [0.017, 0.013], z: 1}
          - {type: ellipse, center: [0.354, -0.03], radii: [0.017, 0.013], z: 1}
          - {type: ellipse, center: [0.354, 0.0], radii: [0.017, 0.013], z: 1}
          - {type: ellipse, center: [0.354, 0.03], radii: [0.017, 0.013], z: 1}
          - {type: ellipse, center: [0.396, -0.03], radii: [0.017, 0.013], z: 1}
          - {type: ellipse, center: [0.396, 0.0], radii: [0.017, 0.013], z: 1}
          - {type: ellipse, center: [0.396, 0.03], radii: [0.017, 0.013], z: 1}
          - {type: ellipse, center: [0.438, -0.03], radii: [0.017, 0.013], z: 1}
          - {type: ellipse, center: [0.438, 0.0], radii: [0.017, 0.013], z: 1}
          - {type: ellipse, center: [0.438, 0.03], radii: [0.017, 0.013], z: 1}
          - {type: ellipse, center: [0.48, -0.03], radii: [0.017, 0.013], z: 1}
          - {type: ellipse, center: [0.48, 0.0], radii: [0.017, 0.013], z: 1}
          - {type: ellipse, center: [0.48, 0.03], radii: [0.017, 0.013], z: 1}
  - key: hairbrush
    name: hairbrush
    lvis: hairbrush
    length: [100, 155]
    attributes: [paddle, round, detangling, old, soft, large]
    materials: [plastic, wood, black plastic, bamboo]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: rect, center: [-0.26, 0.0], size: [0.5, 0.12], radius: 0.055}
      - name: head
        shapes:
          - {type: ellipse, center: [0.23, 0.0], radii: [0.27, 0.2]}
      - name: bristles
        materials: [black plastic, white plastic]
        shapes:
          - {type: ellipse, center: [0.1, -0.12], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.1, -0.06], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.1, 0.0], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.1, 0.06], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.1, 0.12], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.17, -0.12], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.17, -0.06], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.17, 0.0], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.17, 0.06], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.17, 0.12], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.24, -0.12], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.24, -0.06], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.24, 0.0], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.24, 0.06], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.24, 0.12], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.31, -0.12], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.31, -0.06], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.31, 0.0], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.31, 0.06], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.31, 0.12], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.38, -0.12], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.38, -0.06], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.38, 0.0], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.38, 0.06], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.38, 0.12], radii: [0.018, 0.018], z: 1}
          - {type: ellipse, center: [0.45, 0.0], radii: [0.018, 0.018], z: 1}
  - key: sunglasses
    name: sunglasses
    plural: sunglasses
    lvis: sunglasses
    length: [90, 135]
    attributes: [polarized, aviator, folded, designer, dark, sporty]
    materials: [black plastic, plastic, gold, silver]
    colors: true
    parts:
      - name: frame
        shapes:
          - {type: ring, center: [-0.23, 0.02], radii: [0.2, 0.16], thickness: 0.045, z: 1}
          - {type: ring, center: [0.23, 0.02], radii: [0.2, 0.16], thickness: 0.045, z: 1}
          - {type: ring, center: [0.0, 0.0], radii: [0.06, 0.04], thickness: 0.035, arc: [180, 360], z: 1}
          - {type: line, points: [[-0.43, -0.05], [-0.49, -0.08]], width: 0.04}
          - {type: line, points: [[0.43, -0.05], [0.49, -0.08]], width: 0.04}
      - name: lenses
        materials: [tinted glass]
        shapes:
          - {type: ellipse, center: [-0.23, 0.02], radii: [0.2, 0.16]}
          - {type: ellipse, center: [0.23, 0.02], radii: [0.2, 0.16]}
  - key: glasses
    name: glasses
    plural: glasses
    lvis: spectacles
    length: [85, 130]
    attributes: [reading, round, folded, prescription, thin, scratched]
    materials: [black plastic, silver, gold, plastic]
    colors: false
    parts:
      - name: frame
        shapes:
          - {type: ring, center: [-0.24, 0.0], radii: [0.19, 0.15], thickness: 0.035, z: 1}
          - {type: ring, center: [0.24, 0.0], radii: [0.19, 0.15], thickness: 0.035, z: 1}
          - {type: ring, center: [0.0, -0.01], radii: [0.06, 0.035], thickness: 0.03, arc: [180, 360], z: 1}
          - {type: line, points: [[-0.43, -0.04], [-0.495, -0.07]], width: 0.035}
          - {type: line, points: [[0.43, -0.04], [0.495, -0.07]], width: 0.035}
      - name: lenses
        materials: [glass]
        shapes:
          - {type: ellipse, center: [-0.24, 0.0], radii: [0.19, 0.15]}
          - {type: ellipse, center: [0.24, 0.0], radii: [0.19, 0.15]}
  - key: watch
    name: watch
    lvis: watch
    length: [80, 125]
    attributes: [analog, wrist, luxury, digital, vintage, waterproof]
    materials: [stainless steel, gold, silver, black plastic]
    colors: false
    parts:
      - name: strap
        materials: [leather, rubber, stainless steel, fabric]
        shapes:
          - {type: rect, center: [-0.3, 0.0], size: [0.4, 0.22], radius: 0.04}
          - {type: rect, center: [0.3, 0.0], size: [0.4, 0.22], radius: 0.04}
      - name: case
        shapes:
          - {type: ring, center: [0.0, 0.0], radii: [0.18, 0.18], thickness: 0.06, z: 1}
          - {type: line, points: [[0.0, 0.0], [-0.1, -0.03]], width: 0.025, z: 3}
          - {type: line, points: [[0.0, 0.0], [0.04, 0.11]], width: 0.02, z: 3}
      - name: dial
        materials: [paper]
        color: [240, 240, 234]
        shapes:
          - {type: ellipse, center: [0.0, 0.0], radii: [0.16, 0.16], z: 2}
  - key: umbrella
    name: umbrella
    lvis: umbrella
    length: [140, 210]
    attributes: [folded, closed, compact, wet, striped, large]
    materials: [fabric]
    colors: true
    parts:
      - name: handle
        materials: [wood, black plastic]
        shapes:
          - {type: ring, center: [-0.42, 0.065], radii: [0.06, 0.065], thickness: 0.045, arc: [90, 270]}
          - {type: rect, center: [-0.36, 0.0], size: [0.14, 0.055], radius: 0.02}
      - name: canopy
        shapes:
          - {type: polygon, points: [[-0.3, -0.04], [-0.12, -0.1], [0.1, -0.08], [0.42, -0.01], [0.42, 0.01], [0.1, 0.08], [-0.12, 0.1], [-0.3, 0.04]]}
          - {type: line, points: [[0.42, 0.0], [0.49, 0.0]], width: 0.02}
  - key: key
    name: key
    lvis: key
    length: [65, 100]
    attributes: [old, house, spare, small, shiny, worn]
    materials: [brass, steel, silver, copper]
    colors: false
    parts:
      - name: head
        shapes:
          - {type: ring, center: [-0.32, 0.0], radii: [0.12, 0.12], thickness: 0.14}
      - name: blade
        shapes:
          - {type: polygon, points: [[-0.12, 0.05], [0.0, 0.05], [0.03, 0.1], [0.08, 0.05], [0.14, 0.1], [0.18, 0.05], [0.24, 0.09], [0.28, 0.05], [0.34, 0.08], [0.38, 0.05], [0.47, 0.05], [0.5, 0.0], [0.47, -0.05], [-0.12, -0.05]]}
  - key: padlock
    name: padlock
    lvis: padlock
    length: [70, 110]
    attributes: [locked, heavy-duty, small, combination, rusty, sturdy]
    materials: [brass, steel, stainless steel, aluminium]
    colors: false
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.15, 0.0], size: [0.7, 0.8], radius: 0.09, z: 1}
          - {type: ellipse, center: [0.2, 0.0], radii: [0.05, 0.04], z: 2}
      - name: shackle
        materials: [steel, chrome]
        shapes:
          - {type: ring, center: [-0.22, 0.0], radii: [0.26, 0.25], thickness: 0.09, arc: [90, 270]}
          - {type: rect, center: [-0.11, -0.25], size: [0.22, 0.09]}
          - {type: rect, center: [-0.11, 0.25], size: [0.22, 0.09]}
  - key: wallet
    name: wallet
    lvis: wallet
    length: [80, 125]
    attributes: [slim, folded, worn, bifold, fat, old]
    materials: [leather, fabric, canvas]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.0, 0.0], size: [1.0, 0.72], radius: 0.07}
      - name: strap
        shapes:
          - {type: rect, center: [0.31, 0.0], size: [0.28, 0.2], radius: 0.04, z: 1}
          - {type: ellipse, center: [0.4, 0.0], radii: [0.045, 0.045], z: 2}
  - key: toothpaste
    name: toothpaste tube
    lvis: toothpaste
    length: [90, 140]
    attributes: [squeezed, new, minty, half-empty, travel-size, whitening]
    materials: [plastic, aluminium]
    colors: true
    parts:
      - name: body
        color: [236, 236, 232]
        shapes:
          - {type: polygon, points: [[-0.5, -0.18], [-0.44, -0.18], [0.3, -0.12], [0.36, -0.06], [0.36, 0.06], [0.3, 0.12], [-0.44, 0.18], [-0.5, 0.18]]}
      - name: cap
        materials: [plastic, white plastic]
        shapes:
          - {type: rect, center: [0.43, 0.0], size: [0.14, 0.13], radius: 0.02}
  - key: perfume
    name: perfume bottle
    lvis: perfume
    length: [65, 100]
    attributes: [elegant, luxury, small, designer, square, half-full]
    materials: [glass, tinted glass]
    colors: false
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.14, 0.0], size: [0.72, 0.64], radius: 0.07}
      - name: cap
        materials: [gold, black plastic, silver]
        shapes:
          - {type: rect, center: [-0.36, 0.0], size: [0.26, 0.32], radius: 0.04}
          - {type: rect, center: [-0.2, 0.0], size: [0.06, 0.16]}
  - key: candle
    name: candle
    lvis: candle
    length: [80, 130]
    attributes: [scented, unlit, tall, thick, half-burnt, decorative]
    materials: [wax]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.08, 0.0], size: [0.84, 0.32], radius: 0.03}
      - name: wick
        materials: [fabric]
        color: [40, 36, 32]
        shapes:
          - {type: line, points: [[-0.33, 0.0], [-0.48, -0.01]], width: 0.05}
  - key: vase
    name: vase
    lvis: vase
    length: [95, 150]
    attributes: [decorative, tall, empty, glazed, antique, slender]
    materials: [ceramic, glass, porcelain, stoneware]
    colors: true
    parts:
      - name: neck
        shapes:
          - {type: rect, center: [-0.32, 0.0], size: [0.36, 0.2]}
          - {type: rect, center: [-0.47, 0.0], size: [0.06, 0.32], radius: 0.02}
      - name: body
        shapes:
          - {type: ellipse, center: [0.16, 0.0], radii: [0.33, 0.3], z: 1}
          - {type: rect, center: [0.46, 0.0], size: [0.07, 0.3], radius: 0.02}
  - key: bucket
    name: bucket
    lvis: bucket
    length: [90, 140]
    attributes: [empty, full, large, dented, cleaning, heavy]
    materials: [plastic, aluminium, steel]
    colors: true
    parts:
      - name: handle
        materials: [steel, black plastic]
        shapes:
          - {type: ring, center: [0.0, -0.17], radii: [0.39, 0.3], thickness: 0.03, arc: [180, 360]}
      - name: body
        shapes:
          - {type: polygon, points: [[-0.4, -0.17], [0.4, -0.17], [0.32, 0.45], [-0.32, 0.45]], z: 1}
          - {type: rect, center: [0.0, -0.18], size: [0.86, 0.06], radius: 0.02, z: 1}
  - key: basket
    name: basket
    lvis: basket
    length: [95, 150]
    attributes: [woven, picnic, empty, round, handmade, large]
    materials: [wicker, plastic]
    colors: false
    parts:
      - name: handle
        shapes:
          - {type: ring, center: [0.0, -0.12], radii: [0.36, 0.34], thickness: 0.05, arc: [180, 360]}
      - name: body
        shapes:
          - {type: polygon, points: [[-0.48, -0.12], [0.48, -0.12], [0.4, 0.46], [-0.4, 0.46]], z: 1}
          - {type: rect, center: [0.0, -0.13], size: [0.98, 0.07], radius: 0.03, z: 1}
  - key: spray_bottle
    name: spray bottle
    lvis: atomizer
    length: [95, 145]
    attributes: [cleaning, full, trigger, refillable, empty, sticky]
    materials: [plastic, clear plastic, white plastic]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.18, 0.0], size: [0.64, 0.4], radius: 0.08}
          - {type: rect, center: [-0.17, 0.0], size: [0.1, 0.2]}
      - name: trigger
        shapes:
          - {type: polygon, points: [[-0.25, 0.12], [-0.1, 0.19], [-0.12, 0.26], [-0.28, 0.2]]}
      - name: head
        materials: [white plastic, black plastic, plastic]
        shapes:
          - {type: rect, center: [-0.34, 0.03], size: [0.2, 0.36], radius: 0.05, z: 1}
          - {type: rect, center: [-0.4, 0.24], size: [0.09, 0.1], radius: 0.01, z: 1}
  - key: soap_dispenser
    name: soap dispenser
    lvis: dispenser
    length: [80, 125]
    attributes: [pump, refillable, full, bathroom, half-empty, sleek]
    materials: [plastic, glass, ceramic, clear plastic]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.15, 0.0], size: [0.7, 0.56], radius: 0.09}
      - name: pump
        materials: [white plastic, black plastic, chrome]
        shapes:
          - {type: rect, center: [-0.245, 0.0], size: [0.11, 0.26], radius: 0.02}
          - {type: rect, center: [-0.34, 0.0], size: [0.1, 0.09]}
          - {type: rect, center: [-0.44, 0.07], size: [0.1, 0.36], radius: 0.03}
  - key: lightbulb
    name: light bulb
    lvis: lightbulb
    length: [70, 110]
    attributes: [incandescent, frosted, new, burnt-out, energy-saving, spare]
    materials: [glass]
    colors: false
    parts:
      - name: globe
        shapes:
          - {type: ellipse, center: [-0.14, 0.0], radii: [0.34, 0.3]}
          - {type: polygon, points: [[-0.02, -0.24], [0.26, -0.12], [0.26, 0.12], [-0.02, 0.24]]}
      - name: base
        materials: [aluminium, brass]
        shapes:
          - {type: rect, center: [0.38, 0.0], size: [0.24, 0.24], radius: 0.02}
          - {type: line, points: [[0.3, -0.12], [0.33, 0.12]], width: 0.025, z: 1}
          - {type: line, points: [[0.38, -0.12], [0.41, 0.12]], width: 0.025, z: 1}
  - key: sponge
    name: sponge
    lvis: sponge
    length: [70, 110]
    attributes: [kitchen, soft, damp, new, scrubbing, rectangular]
    materials: [foam]
    colors: true
    parts:
      - name: pad
        shapes:
          - {type: rect, center: [0.0, 0.07], size: [1.0, 0.44], radius: 0.04}
      - name: scourer
        materials: [fabric]
        color: [50, 110, 60]
        shapes:
          - {type: rect, center: [0.0, -0.22], size: [1.0, 0.15], radius: 0.02}
  - key: teddy_bear
    name: teddy bear
    lvis: teddy_bear
    length: [90, 150]
    attributes: [fluffy, soft, cuddly, old, small, stuffed]
    materials: [plush, fabric, felt]
    colors: true
    parts:
      - name: body
        color: [156, 104, 62]
        shapes:
          - {type: ellipse, center: [0.1, 0.0], radii: [0.26, 0.22], z: 1}
      - name: head
        color: [156, 104, 62]
        shapes:
          - {type: ellipse, center: [-0.26, 0.0], radii: [0.19, 0.19], z: 2}
          - {type: ellipse, center: [-0.4, -0.15], radii: [0.075, 0.075], z: 1}
          - {type: ellipse, center: [-0.4, 0.15], radii: [0.075, 0.075], z: 1}
          - {type: ellipse, center: [-0.2, 0.0], radii: [0.08, 0.07], z: 3}
      - name: arms
        color: [156, 104, 62]
        shapes:
          - {type: ellipse, center: [0.0, -0.25], radii: [0.15, 0.075], angle: -35}
          - {type: ellipse, center: [0.0, 0.25], radii: [0.15, 0.075], angle: 35}
      - name: legs
        color: [156, 104, 62]
        shapes:
          - {type: ellipse, center: [0.36, -0.16], radii: [0.12, 0.1], z: 2}
          - {type: ellipse, center: [0.36, 0.16], radii: [0.12, 0.1], z: 2}
  - key: ball
    name: ball
    lvis: ball
    length: [60, 110]
    attributes: [round, bouncy, small, inflatable, striped, new]
    materials: [rubber, plastic, leather]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: ellipse, center: [0.0, 0.0], radii: [0.5, 0.5]}
      - name: stripe
        color: [236, 236, 230]
        shapes:
          - {type: polygon, points: [[-0.49, -0.1], [-0.4, -0.1], [-0.2, -0.1], [0.0, -0.1], [0.2, -0.1], [0.4, -0.1], [0.49, -0.1], [0.5, 0.0], [0.49, 0.1], [0.4, 0.1], [0.2, 0.1], [0.0, 0.1], [-0.2, 0.1], [-0.4, 0.1], [-0.49, 0.1], [-0.5, 0.0]], z: 1}
  - key: tennis_ball
    name: tennis ball
    lvis: tennis_ball
    length: [55, 80]
    attributes: [fuzzy, new, worn, bright, round, bouncy]
    materials: [felt]
    colors: false
    parts:
      - name: body
        color: [206, 226, 64]
        shapes:
          - {type: ellipse, center: [0.0, 0.0], radii: [0.5, 0.5]}
      - name: seam
        materials: [rubber]
        color: [236, 236, 226]
        shapes:
          - {type: ring, center: [-0.5, 0.0], radii: [0.3, 0.36], thickness: 0.06, arc: [-60, 60], z: 1}
          - {type: ring, center: [0.5, 0.0], radii: [0.3, 0.36], thickness: 0.06, arc: [120, 240], z: 1}
  - key: tennis_racket
    name: tennis racket
    lvis: tennis_racket
    length: [150, 220]
    attributes: [lightweight, professional, old, strung, worn, tournament]
    materials: [plastic, aluminium, black plastic]
    colors: true
    parts:
      - name: handle
        materials: [rubber, leather, fabric]
        shapes:
          - {type: rect, center: [-0.37, 0.0], size: [0.26, 0.075], radius: 0.03}
      - name: frame
        shapes:
          - {type: ring, center: [0.21, 0.0], radii: [0.27, 0.2], thickness: 0.04, z: 1}
          - {type: line, points: [[-0.24, 0.0], [-0.06, -0.1]], width: 0.04}
          - {type: line, points: [[-0.24, 0.0], [-0.06, 0.1]], width: 0.04}
          - {type: rect, center: [-0.2, 0.0], size: [0.1, 0.055]}
      - name: strings
        materials: [nylon]
        shapes:
          - {type: line, points: [[0.01, -0.105], [0.01, 0.105]], width: 0.012}
          - {type: line, points: [[0.067, -0.144], [0.067, 0.144]], width: 0.012}
          - {type: line, points: [[0.124, -0.164], [0.124, 0.164]], width: 0.012}
          - {type: line, points: [[0.181, -0.174], [0.181, 0.174]], width: 0.012}
          - {type: line, points: [[0.239, -0.174], [0.239, 0.174]], width: 0.012}
          - {type: line, points: [[0.296, -0.164], [0.296, 0.164]], width: 0.012}
          - {type: line, points: [[0.353, -0.144], [0.353, 0.144]], width: 0.012}
          - {type: line, points: [[0.41, -0.105], [0.41, 0.105]], width: 0.012}
          - {type: line, points: [[0.051, -0.135], [0.369, -0.135]], width: 0.012}
          - {type: line, points: [[-0.012, -0.081], [0.432, -0.081]], width: 0.012}
          - {type: line, points: [[-0.037, -0.027], [0.457, -0.027]], width: 0.012}
          - {type: line, points: [[-0.037, 0.027], [0.457, 0.027]], width: 0.012}
          - {type: line, points: [[-0.012, 0.081], [0.432, 0.081]], width: 0.012}
          - {type: line, points: [[0.051, 0.135], [0.369, 0.135]], width: 0.012}
  - key: frisbee
    name: frisbee
    lvis: frisbee
    length: [85, 140]
    attributes: [bright, round, lightweight, scratched, worn, new]
    materials: [plastic]
    colors: true
    parts:
      - name: rim
        shapes:
          - {type: ring, center: [0.0, 0.0], radii: [0.46, 0.46], thickness: 0.08}
      - name: center
        shapes:
          - {type: ellipse, center: [0.0, 0.0], radii: [0.43, 0.43], z: -1}
          - {type: ring, center: [0.0, 0.0], radii: [0.28, 0.28], thickness: 0.03}
  - key: banana
    name: banana
    lvis: banana
    length: [95, 150]
    attributes: [spotted, curved, organic, sweet, long, bruised]
    materials: [ripe, fresh]
    colors: false
    parts:
      - name: peel
        color: [232, 200, 62]
        shapes:
          - {type: polygon, points: [[-0.487, -0.03], [-0.441, 0.007], [-0.392, 0.039], [-0.34, 0.068], [-0.287, 0.093], [-0.232, 0.113], [-0.175, 0.129], [-0.117, 0.141], [-0.059, 0.148], [0.0, 0.15], [0.059, 0.148], [0.117, 0.141], [0.175, 0.129], [0.232, 0.113], [0.287, 0.093], [0.34, 0.068], [0.392, 0.039], [0.441, 0.007], [0.487, -0.03], [0.44, -0.1], [0.379, -0.079], [0.317, -0.061], [0.255, -0.046], [0.192, -0.035], [0.128, -0.027], [0.064, -0.022], [0.0, -0.02], [-0.064, -0.022], [-0.128, -0.027], [-0.192, -0.035], [-0.255, -0.046], [-0.317, -0.061], [-0.379, -0.079], [-0.44, -0.1]]}
      - name: stem
        color: [112, 100, 44]
        shapes:
          - {type: line, points: [[0.44, -0.06], [0.49, -0.14]], width: 0.06}
  - key: apple
    name: apple
    lvis: apple
    length: [65, 100]
    attributes: [shiny, juicy, crisp, organic, sweet, small]
    materials: [fresh, ripe]
    colors: [red, green, yellow]
    parts:
      - name: body
        color: [196, 36, 40]
        shapes:
          - {type: ellipse, center: [0.08, -0.11], radii: [0.41, 0.3]}
          - {type: ellipse, center: [0.08, 0.11], radii: [0.41, 0.3]}
      - name: stem
        color: [100, 70, 40]
        shapes:
          - {type: line, points: [[-0.28, 0.0], [-0.46, -0.05]], width: 0.055, z: 1}
      - name: leaf
        color: [70, 140, 50]
        shapes:
          - {type: ellipse, center: [-0.38, 0.13], radii: [0.1, 0.05], angle: 30, z: 1}
  - key: carrot
    name: carrot
    lvis: carrot
    length: [100, 160]
    attributes: [long, organic, crunchy, raw, muddy, crisp]
    materials: [fresh]
    colors: false
    parts:
      - name: root
        color: [236, 120, 30]
        shapes:
          - {type: polygon, points: [[-0.3, -0.085], [0.1, -0.05], [0.5, 0.0], [0.1, 0.05], [-0.3, 0.085], [-0.32, 0.0]]}
      - name: leaves
        color: [66, 140, 50]
        shapes:
          - {type: line, points: [[-0.3, 0.0], [-0.49, 0.0]], width: 0.035}
          - {type: line, points: [[-0.3, -0.02], [-0.47, -0.1]], width: 0.035}
          - {type: line, points: [[-0.3, 0.02], [-0.47, 0.1]], width: 0.035}
  - key: pear
    name: pear
    lvis: pear
    length: [70, 110]
    attributes: [juicy, organic, soft, sweet, firm, small]
    materials: [fresh, ripe]
    colors: [green, yellow, brown]
    parts:
      - name: body
        color: [170, 196, 70]
        shapes:
          - {type: ellipse, center: [0.18, 0.0], radii: [0.3, 0.3]}
          - {type: ellipse, center: [-0.14, 0.0], radii: [0.2, 0.19]}
      - name: stem
        color: [100, 70, 40]
        shapes:
          - {type: line, points: [[-0.32, 0.0], [-0.48, -0.05]], width: 0.055, z: 1}
  - key: bread_knife
    name: bread knife
    lvis: knife
    length: [150, 220]
    attributes: [serrated, long, sharp, well-used, old]
    materials: [stainless steel, steel]
    colors: false
    parts:
      - name: handle
        materials: [wood, black plastic, walnut]
        shapes:
          - {type: rect, center: [-0.37, 0.001], size: [0.26, 0.085], radius: 0.04}
      - name: blade
        shapes:
          - {type: polygon, points: [[-0.24, -0.044], [0.46, -0.044], [0.5, -0.019], [0.49, 0.016], [0.47, 0.036], [0.435, 0.024], [0.399, 0.036], [0.364, 0.024], [0.329, 0.036], [0.294, 0.024], [0.258, 0.036], [0.223, 0.024], [0.188, 0.036], [0.153, 0.024], [0.117, 0.036], [0.082, 0.024], [0.047, 0.036], [0.012, 0.024], [-0.024, 0.036], [-0.059, 0.024], [-0.094, 0.036], [-0.129, 0.024], [-0.165, 0.036], [-0.2, 0.024], [-0.24, 0.041]]}
  - key: paring_knife
    name: paring knife
    lvis: knife
    length: [75, 115]
    attributes: [small, sharp, short, handy, pointed]
    materials: [stainless steel, steel]
    colors: false
    parts:
      - name: handle
        materials: [wood, black plastic, plastic]
        shapes:
          - {type: rect, center: [-0.235, 0.0], size: [0.531, 0.133], radius: 0.061}
      - name: blade
        shapes:
          - {type: polygon, points: [[0.031, -0.061], [0.296, -0.051], [0.5, -0.01], [0.296, 0.041], [0.031, 0.066]]}
  - key: butter_knife
    name: butter knife
    lvis: knife
    length: [100, 150]
    attributes: [blunt, shiny, polished, dinner, clean]
    materials: [stainless steel, silver, steel]
    colors: false
    parts:
      - name: handle
        shapes:
          - {type: rect, center: [-0.26, 0.005], size: [0.48, 0.085], radius: 0.04}
      - name: blade
        shapes:
          - {type: polygon, points: [[-0.02, -0.025], [0.1, -0.05], [0.44, -0.05], [0.5, -0.025], [0.5, 0.005], [0.46, 0.045], [0.1, 0.05], [-0.02, 0.035]]}
  - key: cleaver
    name: cleaver
    lvis: knife
    length: [120, 180]
    attributes: [heavy, sharp, broad, kitchen, well-used]
    materials: [stainless steel, steel, cast iron]
    colors: false
    parts:
      - name: handle
        materials: [wood, black plastic, walnut]
        shapes:
          - {type: rect, center: [-0.37, -0.1], size: [0.26, 0.1], radius: 0.045}
      - name: blade
        shapes:
          - {type: polygon, points: [[-0.24, -0.18], [0.47, -0.21], [0.5, -0.18], [0.5, 0.18], [0.46, 0.21], [-0.24, 0.21]]}
  - key: utility_knife
    name: utility knife
    lvis: knife
    length: [85, 130]
    attributes: [retractable, sharp, sturdy, compact, handy]
    materials: [plastic, black plastic, aluminium]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [-0.1, 0.012], size: [0.8, 0.2], radius: 0.07}
          - {type: rect, center: [-0.1, -0.088], size: [0.14, 0.05], radius: 0.02, z: 1}
      - name: blade
        materials: [steel]
        shapes:
          - {type: polygon, points: [[0.28, -0.048], [0.5, -0.008], [0.42, 0.072], [0.28, 0.072]]}
  - key: steak_knife
    name: steak knife
    lvis: "steak_knife"
    length: [100, 150]
    attributes: [serrated, sharp, pointed, dinner, polished]
    materials: [stainless steel, steel]
    colors: false
    parts:
      - name: handle
        materials: [wood, black plastic, walnut]
        shapes:
          - {type: rect, center: [-0.32, 0.0], size: [0.36, 0.1], radius: 0.045}
          - {type: ellipse, center: [-0.4, 0.0], radii: [0.016, 0.016], z: 1}
          - {type: ellipse, center: [-0.25, 0.0], radii: [0.016, 0.016], z: 1}
      - name: blade
        shapes:
          - {type: polygon, points: [[-0.15, -0.04], [0.3, -0.04], [0.5, -0.02], [0.45, 0.035], [0.419, 0.025], [0.389, 0.035], [0.358, 0.025], [0.328, 0.035], [0.297, 0.025], [0.267, 0.035], [0.236, 0.025], [0.206, 0.035], [0.175, 0.025], [0.145, 0.035], [0.114, 0.025], [0.084, 0.035], [0.053, 0.025], [0.023, 0.035], [-0.008, 0.025], [-0.038, 0.035], [-0.069, 0.025], [-0.099, 0.035], [-0.13, 0.025], [-0.15, 0.04]]}
  - key: pocketknife
    name: pocketknife
    lvis: pocketknife
    length: [80, 120]
    attributes: [folding, sharp, small, handy, old]
    materials: [stainless steel, steel]
    colors: false
    parts:
      - name: handle
        materials: [wood, plastic, aluminium]
        shapes:
          - {type: rect, center: [-0.24, 0.0], size: [0.52, 0.16], radius: 0.07}
          - {type: ellipse, center: [-0.03, 0.0], radii: [0.04, 0.04], z: 2}
      - name: blade
        shapes:
          - {type: polygon, points: [[-0.02, -0.06], [0.38, -0.05], [0.5, -0.02], [0.4, 0.03], [-0.02, 0.04]], z: 1}
  - key: carving_fork
    name: carving fork
    lvis: fork
    length: [120, 180]
    attributes: [long, sharp, sturdy, kitchen, two-pronged]
    materials: [stainless steel, steel]
    colors: false
    parts:
      - name: handle
        materials: [wood, black plastic, walnut]
        shapes:
          - {type: rect, center: [-0.301, 0.0], size: [0.398, 0.089], radius: 0.04}
      - name: tines
        shapes:
          - {type: rect, center: [-0.083, 0.0], size: [0.06, 0.099], radius: 0.02}
          - {type: line, points: [[-0.083, -0.02], [0.047, -0.03], [0.196, -0.045], [0.484, -0.045]], width: 0.032}
          - {type: line, points: [[-0.083, 0.02], [0.047, 0.03], [0.196, 0.045], [0.484, 0.045]], width: 0.032}
  - key: teaspoon
    name: teaspoon
    lvis: spoon
    length: [70, 105]
    attributes: [small, shiny, polished, clean, delicate]
    materials: [stainless steel, silver, steel]
    colors: false
    parts:
      - name: handle
        shapes:
          - {type: polygon, points: [[-0.5, -0.035], [-0.45, -0.045], [0.0, -0.025], [0.14, -0.018], [0.14, 0.018], [0.0, 0.025], [-0.45, 0.045], [-0.5, 0.035]]}
      - name: head
        shapes:
          - {type: ellipse, center: [0.31, 0.0], radii: [0.19, 0.105]}
  - key: serving_spoon
    name: serving spoon
    lvis: spoon
    length: [140, 200]
    attributes: [large, deep, sturdy, shiny, long]
    materials: [stainless steel, plastic, black plastic, wood]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: rect, center: [-0.19, 0.0], size: [0.611, 0.064], radius: 0.03}
          - {type: ellipse, center: [-0.475, 0.0], radii: [0.025, 0.039]}
      - name: head
        shapes:
          - {type: ellipse, center: [0.303, 0.0], radii: [0.197, 0.128]}
  - key: soup_spoon
    name: soup spoon
    lvis: soupspoon
    length: [90, 135]
    attributes: [round, deep, shiny, large, clean]
    materials: [stainless steel, porcelain, ceramic, plastic]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: polygon, points: [[-0.5, -0.035], [-0.46, -0.045], [0.02, -0.03], [0.08, -0.03], [0.08, 0.03], [0.02, 0.03], [-0.46, 0.045], [-0.5, 0.035]]}
      - name: head
        shapes:
          - {type: ellipse, center: [0.28, 0.0], radii: [0.22, 0.19]}
  - key: putty_knife
    name: putty knife
    lvis: scraper
    length: [100, 150]
    attributes: [flexible, flat, paint-stained, worn, wide]
    materials: [steel, stainless steel]
    colors: false
    parts:
      - name: handle
        materials: [wood, black plastic, plastic]
        shapes:
          - {type: polygon, points: [[-0.5, -0.07], [-0.1, -0.06], [-0.02, -0.04], [-0.02, 0.04], [-0.1, 0.06], [-0.5, 0.07]]}
      - name: blade
        shapes:
          - {type: polygon, points: [[-0.04, -0.06], [0.5, -0.22], [0.5, 0.22], [-0.04, 0.06]]}
  - key: beer_mug
    name: beer mug
    lvis: mug
    length: [85, 130]
    attributes: [heavy, tall, frosty, empty, large]
    materials: [glass, tinted glass, stoneware]
    colors: false
    parts:
      - name: handle
        shapes:
          - {type: ring, center: [0.223, 0.0], radii: [0.196, 0.283], thickness: 0.109, arc: [-90, 90]}
      - name: body
        shapes:
          - {type: rect, center: [-0.125, -0.022], size: [0.652, 0.957], radius: 0.043, z: 1}
          - {type: rect, center: [-0.125, 0.457], size: [0.696, 0.087], radius: 0.033, z: 1}
  - key: teacup
    name: teacup
    lvis: teacup
    length: [70, 105]
    attributes: [delicate, floral, antique, small, dainty]
    materials: [porcelain, ceramic, stoneware]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: ring, center: [0.307, -0.11], radii: [0.159, 0.159], thickness: 0.067, arc: [-100, 90]}
      - name: body
        shapes:
          - {type: polygon, points: [[-0.5, -0.379], [0.307, -0.379], [0.258, -0.073], [0.161, 0.159], [0.014, 0.281], [-0.206, 0.281], [-0.353, 0.159], [-0.451, -0.073]], z: 1}
          - {type: rect, center: [-0.096, 0.33], size: [0.318, 0.098], radius: 0.024, z: 1}
  - key: saucer
    name: saucer
    lvis: saucer
    length: [90, 140]
    attributes: [round, small, matching, chipped, glazed]
    materials: [porcelain, ceramic, stoneware]
    colors: true
    parts:
      - name: rim
        shapes:
          - {type: ring, center: [0.0, 0.0], radii: [0.43, 0.43], thickness: 0.14}
      - name: well
        shapes:
          - {type: ellipse, center: [0.0, 0.0], radii: [0.37, 0.37], z: -1}
          - {type: ring, center: [0.0, 0.0], radii: [0.16, 0.16], thickness: 0.02, z: 1}
  - key: tumbler
    name: tumbler
    lvis: "glass_(drink_container)"
    length: [65, 100]
    attributes: [heavy, empty, short, clean, ribbed]
    materials: [glass, clear plastic, tinted glass]
    colors: false
    parts:
      - name: body
        shapes:
          - {type: polygon, points: [[-0.5, -0.37], [0.42, -0.31], [0.42, 0.31], [-0.5, 0.37]]}
      - name: base
        shapes:
          - {type: rect, center: [0.46, 0.0], size: [0.08, 0.62], radius: 0.02}
  - key: shot_glass
    name: shot glass
    lvis: "shot_glass"
    length: [50, 75]
    attributes: [small, empty, heavy, clean, souvenir]
    materials: [glass, tinted glass]
    colors: false
    parts:
      - name: body
        shapes:
          - {type: polygon, points: [[-0.5, -0.45], [0.3, -0.36], [0.3, 0.36], [-0.5, 0.45]]}
      - name: base
        shapes:
          - {type: rect, center: [0.4, 0.0], size: [0.2, 0.72], radius: 0.03}
  - key: champagne_flute
    name: champagne flute
    lvis: "flute_glass"
    length: [110, 160]
    attributes: [tall, elegant, slender, empty, delicate]
    materials: [glass]
    colors: false
    parts:
      - name: stem
        shapes:
          - {type: rect, center: [0.247, 0.0], size: [0.404, 0.04], radius: 0.015}
      - name: body
        shapes:
          - {type: polygon, points: [[-0.5, -0.111], [-0.298, -0.126], [-0.116, -0.116], [0.005, -0.081], [0.056, -0.03], [0.056, 0.03], [0.005, 0.081], [-0.116, 0.116], [-0.298, 0.126], [-0.5, 0.111]]}
      - name: base
        shapes:
          - {type: rect, center: [0.475, 0.0], size: [0.051, 0.303], radius: 0.02}
  - key: wine_bottle
    name: wine bottle
    lvis: "wine_bottle"
    length: [120, 180]
    attributes: [tall, full, sealed, dusty, empty]
    materials: [tinted glass, glass]
    colors: false
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.163, 0.0], size: [0.673, 0.277], radius: 0.05}
      - name: neck
        shapes:
          - {type: polygon, points: [[-0.173, -0.139], [-0.252, -0.064], [-0.411, -0.054], [-0.411, 0.054], [-0.252, 0.064], [-0.173, 0.139]]}
      - name: cap
        materials: [aluminium, gold, wax]
        shapes:
          - {type: rect, center: [-0.45, 0.0], size: [0.099, 0.124], radius: 0.02}
  - key: beer_bottle
    name: beer bottle
    lvis: "beer_bottle"
    length: [100, 150]
    attributes: [cold, full, empty, sealed, small]
    materials: [tinted glass, glass]
    colors: false
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.2, 0.0], size: [0.6, 0.3], radius: 0.06}
      - name: neck
        shapes:
          - {type: polygon, points: [[-0.1, -0.15], [-0.22, -0.06], [-0.42, -0.05], [-0.42, 0.05], [-0.22, 0.06], [-0.1, 0.15]]}
      - name: cap
        materials: [steel, gold, aluminium]
        shapes:
          - {type: rect, center: [-0.46, 0.0], size: [0.08, 0.13], radius: 0.02}
  - key: soda_can
    name: soda can
    lvis: can
    length: [60, 95]
    attributes: [cold, unopened, dented, empty, fizzy]
    materials: [aluminium]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.049, 0.0], size: [0.863, 0.549], radius: 0.059}
          - {type: rect, center: [0.461, 0.0], size: [0.078, 0.49], radius: 0.029}
      - name: lid
        materials: [aluminium]
        shapes:
          - {type: rect, center: [-0.422, 0.0], size: [0.098, 0.49], radius: 0.029}
          - {type: rect, center: [-0.48, 0.0], size: [0.039, 0.529], radius: 0.015}
  - key: beer_can
    name: beer can
    lvis: "beer_can"
    length: [65, 100]
    attributes: [cold, unopened, crushed, empty, tall]
    materials: [aluminium]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.054, 0.0], size: [0.851, 0.475], radius: 0.05}
          - {type: rect, center: [0.46, 0.0], size: [0.079, 0.416], radius: 0.03}
      - name: lid
        materials: [aluminium]
        shapes:
          - {type: rect, center: [-0.421, 0.0], size: [0.099, 0.436], radius: 0.03}
          - {type: rect, center: [-0.48, 0.0], size: [0.04, 0.475], radius: 0.015}
  - key: tin_can
    name: tin can
    lvis: can
    length: [65, 100]
    attributes: [sealed, dented, labelled, unopened, heavy]
    materials: [steel]
    colors: false
    parts:
      - name: label
        materials: [paper]
        shapes:
          - {type: rect, center: [0.0, 0.0], size: [0.82, 0.62], radius: 0.01}
      - name: rims
        shapes:
          - {type: rect, center: [-0.45, 0.0], size: [0.1, 0.64], radius: 0.02}
          - {type: rect, center: [0.45, 0.0], size: [0.1, 0.64], radius: 0.02}
  - key: thermos
    name: thermos
    lvis: "thermos_bottle"
    length: [100, 150]
    attributes: [insulated, tall, dented, full, travel]
    materials: [stainless steel, plastic, aluminium]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.102, 0.0], size: [0.796, 0.306], radius: 0.082}
          - {type: rect, center: [-0.265, 0.0], size: [0.061, 0.265], radius: 0.02}
      - name: cap
        materials: [black plastic, plastic, stainless steel]
        shapes:
          - {type: rect, center: [-0.398, 0.0], size: [0.204, 0.327], radius: 0.051}
  - key: milk_carton
    name: milk carton
    lvis: carton
    length: [85, 125]
    attributes: [full, open, cold, half-empty, small]
    materials: [cardboard, paper]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.114, 0.0], size: [0.772, 0.508], radius: 0.02}
      - name: top
        shapes:
          - {type: polygon, points: [[-0.272, -0.254], [-0.434, 0.0], [-0.272, 0.254]]}
          - {type: rect, center: [-0.464, 0.0], size: [0.071, 0.223], radius: 0.01}
  - key: water_jug
    name: water jug
    lvis: "water_jug"
    length: [100, 150]
    attributes: [large, full, heavy, refillable, empty]
    materials: [plastic, clear plastic, glass]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: ring, center: [0.163, -0.216], radii: [0.2, 0.15], thickness: 0.088, arc: [180, 360]}
      - name: body
        shapes:
          - {type: rect, center: [0.0, 0.059], size: [1.0, 0.7], radius: 0.125, z: 1}
      - name: cap
        materials: [white plastic, black plastic, plastic]
        shapes:
          - {type: rect, center: [-0.338, -0.341], size: [0.225, 0.125], radius: 0.037}
  - key: creamer
    name: creamer
    lvis: "cream_pitcher"
    length: [60, 95]
    attributes: [small, dainty, glazed, full, matching]
    materials: [porcelain, ceramic, stainless steel]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: ring, center: [-0.298, 0.012], radii: [0.162, 0.231], thickness: 0.081, arc: [90, 270]}
      - name: body
        shapes:
          - {type: polygon, points: [[-0.24, -0.335], [0.269, -0.335], [0.315, -0.104], [0.384, 0.185], [0.338, 0.382], [0.246, 0.451], [-0.217, 0.451], [-0.309, 0.382], [-0.356, 0.185], [-0.286, -0.104]], z: 1}
      - name: spout
        shapes:
          - {type: polygon, points: [[0.176, -0.335], [0.5, -0.451], [0.431, -0.312], [0.292, -0.104]]}
  - key: coffee_pot
    name: coffee pot
    lvis: coffeepot
    length: [100, 150]
    attributes: [full, hot, old-fashioned, large, stovetop]
    materials: [stainless steel, enamel, glass, aluminium]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: ring, center: [-0.324, 0.043], radii: [0.141, 0.201], thickness: 0.07, arc: [90, 270]}
      - name: body
        shapes:
          - {type: polygon, points: [[-0.224, -0.269], [0.219, -0.269], [0.299, 0.415], [-0.304, 0.415]], z: 1}
      - name: spout
        shapes:
          - {type: polygon, points: [[0.198, 0.063], [0.44, -0.289], [0.5, -0.269], [0.299, 0.214]]}
      - name: lid
        shapes:
          - {type: ellipse, center: [-0.003, -0.299], radii: [0.221, 0.06], z: 2}
          - {type: ellipse, center: [-0.003, -0.369], radii: [0.05, 0.045], z: 2}
  - key: wok
    name: wok
    lvis: wok
    length: [150, 230]
    attributes: [large, seasoned, heavy, round, well-used]
    materials: [cast iron, steel, stainless steel]
    colors: false
    parts:
      - name: handle
        materials: [wood, black plastic, bamboo]
        shapes:
          - {type: rect, center: [-0.359, 0.0], size: [0.283, 0.071], radius: 0.03}
          - {type: rect, center: [-0.217, 0.0], size: [0.061, 0.051]}
      - name: body
        shapes:
          - {type: ellipse, center: [0.136, 0.0], radii: [0.364, 0.364], z: 1}
          - {type: ring, center: [0.136, 0.0], radii: [0.343, 0.343], thickness: 0.03, z: 2}
  - key: stockpot
    name: stockpot
    lvis: pot
    length: [110, 170]
    attributes: [large, heavy, deep, well-used, lidded]
    materials: [stainless steel, aluminium, enamel]
    colors: true
    parts:
      - name: handles
        materials: [stainless steel, black plastic]
        shapes:
          - {type: rect, center: [-0.433, -0.118], size: [0.135, 0.058], radius: 0.019}
          - {type: rect, center: [0.433, -0.118], size: [0.135, 0.058], radius: 0.019}
      - name: body
        shapes:
          - {type: rect, center: [0.0, 0.055], size: [0.731, 0.596], radius: 0.038, z: 1}
      - name: lid
        shapes:
          - {type: rect, center: [0.0, -0.262], size: [0.769, 0.058], radius: 0.019, z: 2}
          - {type: rect, center: [0.0, -0.32], size: [0.135, 0.067], radius: 0.019, z: 2}
  - key: colander
    name: colander
    lvis: colander
    length: [110, 170]
    attributes: [round, perforated, large, deep, kitchen]
    materials: [stainless steel, plastic, enamel]
    colors: true
    parts:
      - name: handles
        shapes:
          - {type: rect, center: [-0.43, 0.0], size: [0.14, 0.17], radius: 0.05}
          - {type: rect, center: [0.43, 0.0], size: [0.14, 0.17], radius: 0.05}
      - name: body
        shapes:
          - {type: ellipse, center: [0.0, 0.0], radii: [0.37, 0.37], z: 1}
          - {type: ring, center: [0.0, 0.0], radii: [0.35, 0.35], thickness: 0.025, z: 2}
          - {type: ring, center: [0.0, 0.0], radii: [0.23, 0.23], thickness: 0.02, z: 2}
          - {type: ring, center: [0.0, 0.0], radii: [0.12, 0.12], thickness: 0.02, z: 2}
  - key: strainer
    name: strainer
    lvis: strainer
    length: [110, 170]
    attributes: [fine, small, kitchen, handy, sturdy]
    materials: [stainless steel, steel]
    colors: false
    parts:
      - name: handle
        materials: [stainless steel, black plastic, wood]
        shapes:
          - {type: rect, center: [-0.284, 0.0], size: [0.412, 0.059], radius: 0.029}
          - {type: ring, center: [-0.461, 0.0], radii: [0.029, 0.029], thickness: 0.02}
      - name: rim
        shapes:
          - {type: ring, center: [0.235, 0.0], radii: [0.245, 0.245], thickness: 0.039, z: 1}
      - name: mesh
        shapes:
          - {type: ellipse, center: [0.235, 0.0], radii: [0.245, 0.245]}
          - {type: line, points: [[0.01, 0.0], [0.461, 0.0]], width: 0.01}
          - {type: line, points: [[0.235, -0.225], [0.235, 0.225]], width: 0.01}
  - key: can_opener
    name: can opener
    lvis: "can_opener"
    length: [90, 140]
    attributes: [manual, sturdy, old, handy, kitchen]
    materials: [stainless steel, steel]
    colors: false
    parts:
      - name: handles
        materials: [black plastic, plastic, rubber]
        shapes:
          - {type: line, points: [[-0.462, -0.067], [0.062, -0.048]], width: 0.076}
          - {type: line, points: [[-0.462, 0.067], [0.062, 0.048]], width: 0.076}
      - name: head
        shapes:
          - {type: ellipse, center: [0.129, 0.0], radii: [0.114, 0.114], z: 1}
          - {type: rect, center: [0.338, 0.0], size: [0.248, 0.048], z: 1}
          - {type: ellipse, center: [0.452, 0.0], radii: [0.048, 0.067], z: 1}
  - key: funnel
    name: funnel
    lvis: funnel
    length: [75, 115]
    attributes: [small, kitchen, wide, clean, handy]
    materials: [plastic, stainless steel, silicone]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: polygon, points: [[-0.5, -0.416], [-0.441, -0.416], [0.094, -0.069], [0.094, 0.069], [-0.441, 0.416], [-0.5, 0.416]]}
      - name: spout
        shapes:
          - {type: rect, center: [0.292, 0.0], size: [0.416, 0.099], radius: 0.02}
  - key: potato_masher
    name: potato masher
    lvis: masher
    length: [110, 170]
    attributes: [sturdy, kitchen, heavy, old, clean]
    materials: [stainless steel, steel]
    colors: false
    parts:
      - name: handle
        materials: [wood, black plastic, plastic]
        shapes:
          - {type: rect, center: [-0.296, 0.0], size: [0.408, 0.092], radius: 0.041}
      - name: head
        shapes:
          - {type: line, points: [[-0.092, 0.0], [0.418, -0.204]], width: 0.036}
          - {type: line, points: [[-0.092, 0.0], [0.418, 0.204]], width: 0.036}
          - {type: rect, center: [0.459, 0.0], size: [0.082, 0.633], radius: 0.02}
  - key: nutcracker
    name: nutcracker
    lvis: nutcracker
    length: [90, 140]
    attributes: [heavy, sturdy, festive, old, hinged]
    materials: [stainless steel, steel, silver]
    colors: false
    parts:
      - name: handles
        shapes:
          - {type: line, points: [[-0.466, -0.106], [0.094, -0.039]], width: 0.068}
          - {type: line, points: [[-0.466, 0.106], [0.094, 0.039]], width: 0.068}
      - name: jaws
        shapes:
          - {type: polygon, points: [[0.094, -0.072], [0.452, -0.068], [0.5, -0.029], [0.5, 0.029], [0.452, 0.068], [0.094, 0.072]], z: 1}
          - {type: ellipse, center: [0.307, 0.0], radii: [0.058, 0.029], z: 2}
  - key: tea_bag
    name: tea bag
    lvis: "tea_bag"
    length: [80, 130]
    attributes: [used, chamomile, fresh, damp, soggy]
    materials: [paper]
    colors: false
    parts:
      - name: tag
        shapes:
          - {type: rect, center: [-0.397, 0.0], size: [0.206, 0.227], radius: 0.021}
      - name: string
        materials: [fabric]
        color: [236, 232, 220]
        shapes:
          - {type: line, points: [[-0.294, 0.0], [-0.139, 0.031], [-0.005, 0.0]], width: 0.031}
      - name: pouch
        color: [214, 190, 140]
        shapes:
          - {type: rect, center: [0.242, 0.0], size: [0.515, 0.433], radius: 0.031}
  - key: dish_brush
    name: dish brush
    lvis: "scrubbing_brush"
    length: [100, 160]
    attributes: [stiff, worn, kitchen, wet, soft]
    materials: [plastic, bamboo, wood]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: rect, center: [-0.193, 0.0], size: [0.614, 0.089], radius: 0.04}
      - name: bristles
        materials: [bristle, nylon]
        shapes:
          - {type: ellipse, center: [0.361, 0.0], radii: [0.139, 0.139], z: 1}
          - {type: rect, center: [0.203, 0.0], size: [0.059, 0.139], radius: 0.02}
  - key: oven_mitt
    name: oven mitt
    lvis: mitten
    length: [110, 160]
    attributes: [quilted, padded, thick, stained, heat-resistant]
    materials: [fabric, silicone, cotton]
    colors: true
    parts:
      - name: cuff
        shapes:
          - {type: rect, center: [-0.382, 0.035], size: [0.237, 0.538], radius: 0.054}
      - name: body
        shapes:
          - {type: ellipse, center: [0.134, 0.035], radii: [0.366, 0.301], z: 1}
      - name: thumb
        shapes:
          - {type: ellipse, center: [0.027, -0.212], radii: [0.183, 0.097], angle: -30}
  - key: dustpan
    name: dustpan
    lvis: dustpan
    length: [120, 180]
    attributes: [dusty, flat, wide, handy, sturdy]
    materials: [plastic, black plastic, steel]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: rect, center: [-0.292, 0.0], size: [0.416, 0.089], radius: 0.04}
      - name: pan
        shapes:
          - {type: polygon, points: [[-0.094, -0.257], [0.5, -0.356], [0.5, 0.356], [-0.094, 0.257]], z: 1}
          - {type: rect, center: [0.47, 0.0], size: [0.059, 0.713], radius: 0.01, z: 2}
  - key: lemon
    name: lemon
    lvis: lemon
    length: [55, 85]
    attributes: [juicy, fresh, small, organic, bright]
    materials: [fresh, ripe]
    colors: false
    parts:
      - name: body
        color: [236, 210, 60]
        shapes:
          - {type: ellipse, center: [0.0, 0.0], radii: [0.422, 0.304]}
      - name: tip
        color: [210, 196, 60]
        shapes:
          - {type: ellipse, center: [-0.431, 0.0], radii: [0.069, 0.069]}
          - {type: ellipse, center: [0.431, 0.0], radii: [0.069, 0.059]}
  - key: orange
    name: navel orange
    lvis: "orange_(fruit)"
    length: [60, 90]
    attributes: [juicy, round, sweet, organic, large]
    materials: [fresh, ripe]
    colors: false
    parts:
      - name: body
        color: [236, 140, 30]
        shapes:
          - {type: ellipse, center: [0.0, 0.0], radii: [0.5, 0.5]}
      - name: stem
        color: [70, 140, 50]
        shapes:
          - {type: ellipse, center: [0.0, 0.0], radii: [0.078, 0.078], z: 1}
          - {type: ellipse, center: [0.156, -0.111], radii: [0.156, 0.067], angle: -35, z: 1}
  - key: peach
    name: peach
    lvis: peach
    length: [55, 85]
    attributes: [juicy, soft, fuzzy, sweet, organic]
    materials: [fresh, ripe]
    colors: false
    parts:
      - name: body
        color: [236, 150, 100]
        shapes:
          - {type: ellipse, center: [0.067, 0.0], radii: [0.433, 0.412]}
      - name: stem
        color: [100, 70, 40]
        shapes:
          - {type: line, points: [[-0.325, 0.0], [-0.469, -0.041]], width: 0.062, z: 1}
      - name: leaf
        color: [70, 140, 50]
        shapes:
          - {type: ellipse, center: [-0.387, 0.144], radii: [0.113, 0.052], angle: 30, z: 1}
  - key: strawberry
    name: strawberry
    lvis: strawberry
    length: [45, 70]
    attributes: [juicy, sweet, plump, fresh, organic]
    materials: [fresh, ripe]
    colors: false
    parts:
      - name: body
        color: [206, 36, 44]
        shapes:
          - {type: polygon, points: [[-0.28, -0.332], [0.012, -0.322], [0.305, -0.195], [0.5, 0.0], [0.305, 0.195], [0.012, 0.322], [-0.28, 0.332], [-0.339, 0.0]]}
      - name: leaves
        color: [70, 140, 50]
        shapes:
          - {type: ellipse, center: [-0.339, -0.156], radii: [0.137, 0.059], angle: -35, z: 1}
          - {type: ellipse, center: [-0.339, 0.156], radii: [0.137, 0.059], angle: 35, z: 1}
          - {type: ellipse, center: [-0.359, 0.0], radii: [0.137, 0.059], z: 1}
          - {type: line, points: [[-0.378, 0.0], [-0.476, 0.0]], width: 0.049, z: 1}
  - key: tomato
    name: tomato
    lvis: tomato
    length: [55, 85]
    attributes: [juicy, round, plump, organic, firm]
    materials: [fresh, ripe]
    colors: false
    parts:
      - name: body
        color: [206, 40, 30]
        shapes:
          - {type: ellipse, center: [0.0, 0.0], radii: [0.5, 0.457]}
      - name: stem
        color: [70, 140, 50]
        shapes:
          - {type: line, points: [[0.0, 0.0], [0.191, 0.0]], width: 0.064, z: 1}
          - {type: line, points: [[0.0, 0.0], [-0.106, 0.16]], width: 0.064, z: 1}
          - {type: line, points: [[0.0, 0.0], [-0.106, -0.16]], width: 0.064, z: 1}
          - {type: line, points: [[0.0, 0.0], [0.064, 0.181]], width: 0.064, z: 1}
          - {type: line, points: [[0.0, 0.0], [0.064, -0.181]], width: 0.064, z: 1}
  - key: cucumber
    name: cucumber
    lvis: cucumber
    length: [110, 170]
    attributes: [long, crisp, organic, firm, fresh]
    materials: [fresh]
    colors: false
    parts:
      - name: body
        color: [50, 110, 50]
        shapes:
          - {type: rect, center: [0.029, 0.0], size: [0.941, 0.216], radius: 0.098}
      - name: stem
        color: [150, 160, 80]
        shapes:
          - {type: ellipse, center: [-0.451, 0.0], radii: [0.049, 0.044], z: 1}
  - key: eggplant
    name: eggplant
    lvis: eggplant
    length: [110, 170]
    attributes: [glossy, large, firm, organic, long]
    materials: [fresh, ripe]
    colors: false
    parts:
      - name: body
        color: [80, 40, 90]
        shapes:
          - {type: ellipse, center: [0.116, 0.0], radii: [0.384, 0.222]}
          - {type: ellipse, center: [-0.187, -0.02], radii: [0.172, 0.141]}
      - name: cap
        color: [70, 140, 50]
        shapes:
          - {type: polygon, points: [[-0.227, -0.182], [-0.288, -0.081], [-0.369, -0.101], [-0.369, 0.061], [-0.288, 0.04], [-0.227, 0.141], [-0.328, 0.101], [-0.409, 0.03], [-0.409, -0.071], [-0.328, -0.141]], z: 1}
          - {type: rect, center: [-0.449, -0.02], size: [0.101, 0.061], radius: 0.01, z: 1}
  - key: bell_pepper
    name: bell pepper
    lvis: "bell_pepper"
    length: [70, 105]
    attributes: [crisp, shiny, large, organic, firm]
    materials: [fresh, ripe]
    colors: [red, yellow, green, orange]
    parts:
      - name: body
        color: [206, 40, 36]
        shapes:
          - {type: ellipse, center: [0.056, -0.141], radii: [0.384, 0.222]}
          - {type: ellipse, center: [0.056, 0.141], radii: [0.384, 0.222]}
          - {type: ellipse, center: [0.136, 0.0], radii: [0.364, 0.242]}
      - name: stem
        color: [70, 140, 50]
        shapes:
          - {type: ellipse, center: [-0.308, 0.0], radii: [0.061, 0.162], z: 1}
          - {type: rect, center: [-0.409, 0.0], size: [0.182, 0.071], radius: 0.02, z: 1}
  - key: mushroom
    name: mushroom
    lvis: mushroom
    length: [45, 75]
    attributes: [small, fresh, firm, organic, wild]
    materials: [fresh]
    colors: false
    parts:
      - name: stem
        color: [226, 214, 190]
        shapes:
          - {type: rect, center: [0.0, 0.19], size: [0.26, 0.36], radius: 0.08}
      - name: cap
        color: [176, 140, 104]
        shapes:
          - {type: polygon, points: [[-0.5, 0.05], [-0.495, -0.008], [-0.481, -0.064], [-0.459, -0.118], [-0.427, -0.169], [-0.388, -0.216], [-0.341, -0.257], [-0.288, -0.294], [-0.23, -0.323], [-0.167, -0.346], [-0.102, -0.362], [-0.034, -0.37], [0.034, -0.37], [0.102, -0.362], [0.167, -0.346], [0.23, -0.323], [0.288, -0.294], [0.341, -0.257], [0.388, -0.216], [0.427, -0.169], [0.459, -0.118], [0.481, -0.064], [0.495, -0.008], [0.5, 0.05]], z: 1}
  - key: doughnut
    name: doughnut
    lvis: doughnut
    length: [65, 100]
    attributes: [glazed, sweet, round, sticky, sugary]
    materials: [fresh]
    colors: [pink, white, brown]
    parts:
      - name: dough
        materials: [fresh]
        color: [206, 146, 82]
        shapes:
          - {type: ring, center: [0.0, 0.0], radii: [0.364, 0.364], thickness: 0.273}
      - name: icing
        color: [236, 140, 170]
        shapes:
          - {type: ring, center: [0.0, 0.0], radii: [0.359, 0.359], thickness: 0.192, z: 1}
  - key: cupcake
    name: cupcake
    lvis: cupcake
    length: [60, 90]
    attributes: [sweet, frosted, small, homemade, delicious]
    materials: [fresh]
    colors: [pink, white, blue, yellow, brown]
    parts:
      - name: wrapper
        materials: [paper]
        color: [226, 200, 170]
        shapes:
          - {type: polygon, points: [[-0.37, 0.0], [0.37, 0.0], [0.283, 0.5], [-0.283, 0.5]]}
          - {type: line, points: [[-0.13, 0.022], [-0.109, 0.478]], width: 0.033, z: 1}
          - {type: line, points: [[0.13, 0.022], [0.109, 0.478]], width: 0.033, z: 1}
      - name: frosting
        color: [236, 160, 190]
        shapes:
          - {type: ellipse, center: [0.0, -0.065], radii: [0.478, 0.174], z: 1}
          - {type: ellipse, center: [0.0, -0.239], radii: [0.326, 0.152], z: 1}
          - {type: ellipse, center: [0.0, -0.391], radii: [0.152, 0.109], z: 1}
  - key: fountain_pen
    name: fountain pen
    lvis: pen
    length: [90, 140]
    attributes: [elegant, refillable, vintage, expensive, leaky]
    materials: [black plastic, plastic, brass, silver]
    colors: true
    parts:
      - name: barrel
        shapes:
          - {type: rect, center: [-0.12, 0.014], size: [0.5, 0.085], radius: 0.04}
          - {type: rect, center: [0.17, 0.014], size: [0.1, 0.065], radius: 0.02}
      - name: cap
        shapes:
          - {type: rect, center: [-0.38, 0.014], size: [0.24, 0.1], radius: 0.045, z: 1}
          - {type: line, points: [[-0.48, -0.051], [-0.3, -0.051]], width: 0.025, z: 2}
      - name: nib
        materials: [gold, steel]
        shapes:
          - {type: polygon, points: [[0.21, -0.021], [0.44, 0.002], [0.5, 0.014], [0.44, 0.026], [0.21, 0.049]]}
  - key: mechanical_pencil
    name: mechanical pencil
    lvis: pencil
    length: [90, 140]
    attributes: [refillable, slim, new, precise, clicky]
    materials: [plastic, black plastic, aluminium]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [-0.104, 0.018], size: [0.792, 0.078], radius: 0.031}
      - name: clip
        materials: [steel, chrome]
        shapes:
          - {type: rect, center: [-0.354, -0.039], size: [0.229, 0.036], radius: 0.01, z: 1}
      - name: tip
        materials: [steel, chrome]
        shapes:
          - {type: polygon, points: [[0.292, -0.018], [0.458, 0.006], [0.5, 0.018], [0.458, 0.031], [0.292, 0.055]]}
  - key: highlighter
    name: highlighter
    lvis: marker
    length: [80, 120]
    attributes: [fluorescent, chunky, new, dry, bright]
    materials: [plastic]
    colors: [yellow, green, pink, orange, blue]
    parts:
      - name: body
        shapes:
          - {type: rect, center: [-0.133, 0.013], size: [0.735, 0.204], radius: 0.061}
      - name: cap
        shapes:
          - {type: rect, center: [0.327, 0.013], size: [0.347, 0.214], radius: 0.061, z: 1}
          - {type: rect, center: [0.276, -0.099], size: [0.204, 0.041], radius: 0.01, z: 2}
  - key: crayon
    name: crayon
    lvis: crayon
    length: [60, 95]
    attributes: [worn, broken, new, blunt, stubby]
    materials: [wax]
    colors: true
    parts:
      - name: wrapper
        shapes:
          - {type: rect, center: [-0.06, 0.0], size: [0.76, 0.14], radius: 0.02}
          - {type: rect, center: [-0.47, 0.0], size: [0.06, 0.13], radius: 0.02}
      - name: tip
        shapes:
          - {type: polygon, points: [[0.3, -0.065], [0.44, -0.04], [0.5, 0.0], [0.44, 0.04], [0.3, 0.065]]}
  - key: eraser
    name: eraser
    lvis: eraser
    length: [50, 80]
    attributes: [small, worn, new, soft, rectangular]
    materials: [rubber]
    colors: [pink, white, blue]
    parts:
      - name: sleeve
        materials: [cardboard, paper]
        shapes:
          - {type: rect, center: [-0.187, 0.0], size: [0.626, 0.465], radius: 0.02, z: 1}
      - name: body
        color: [236, 140, 150]
        shapes:
          - {type: rect, center: [0.136, 0.0], size: [0.727, 0.404], radius: 0.061}
  - key: pencil_sharpener
    name: pencil sharpener
    lvis: "pencil_sharpener"
    length: [45, 70]
    attributes: [small, handheld, sharp, pocket, old]
    materials: [plastic, aluminium]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.0, 0.0], size: [1.0, 0.64], radius: 0.08}
          - {type: ellipse, center: [-0.22, 0.06], radii: [0.14, 0.14], z: 1}
      - name: blade
        materials: [steel]
        shapes:
          - {type: rect, center: [0.14, -0.14], size: [0.46, 0.14], radius: 0.01, z: 2}
          - {type: ellipse, center: [0.14, -0.14], radii: [0.035, 0.035], z: 3}
  - key: ruler
    name: ruler
    lvis: "measuring_stick"
    length: [150, 230]
    attributes: [straight, long, flexible, metric, worn]
    materials: [plastic, wood, stainless steel, clear plastic]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.0, 0.003], size: [1.0, 0.12], radius: 0.01}
      - name: markings
        materials: [black plastic]
        shapes:
          - {type: line, points: [[-0.45, -0.057], [-0.45, -0.012]], width: 0.012, z: 1}
          - {type: line, points: [[-0.4, -0.057], [-0.4, -0.032]], width: 0.012, z: 1}
          - {type: line, points: [[-0.35, -0.057], [-0.35, -0.012]], width: 0.012, z: 1}
          - {type: line, points: [[-0.3, -0.057], [-0.3, -0.032]], width: 0.012, z: 1}
          - {type: line, points: [[-0.25, -0.057], [-0.25, -0.012]], width: 0.012, z: 1}
          - {type: line, points: [[-0.2, -0.057], [-0.2, -0.032]], width: 0.012, z: 1}
          - {type: line, points: [[-0.15, -0.057], [-0.15, -0.012]], width: 0.012, z: 1}
          - {type: line, points: [[-0.1, -0.057], [-0.1, -0.032]], width: 0.012, z: 1}
          - {type: line, points: [[-0.05, -0.057], [-0.05, -0.012]], width: 0.012, z: 1}
          - {type: line, points: [[0.0, -0.057], [0.0, -0.032]], width: 0.012, z: 1}
          - {type: line, points: [[0.05, -0.057], [0.05, -0.012]], width: 0.012, z: 1}
          - {type: line, points: [[0.1, -0.057], [0.1, -0.032]], width: 0.012, z: 1}
          - {type: line, points: [[0.15, -0.057], [0.15, -0.012]], width: 0.012, z: 1}
          - {type: line, points: [[0.2, -0.057], [0.2, -0.032]], width: 0.012, z: 1}
          - {type: line, points: [[0.25, -0.057], [0.25, -0.012]], width: 0.012, z: 1}
          - {type: line, points: [[0.3, -0.057], [0.3, -0.032]], width: 0.012, z: 1}
          - {type: line, points: [[0.35, -0.057], [0.35, -0.012]], width: 0.012, z: 1}
          - {type: line, points: [[0.4, -0.057], [0.4, -0.032]], width: 0.012, z: 1}
          - {type: line, points: [[0.45, -0.057], [0.45, -0.012]], width: 0.012, z: 1}
  - key: envelope
    name: envelope
    lvis: envelope
    length: [100, 150]
    attributes: [sealed, stamped, crumpled, unopened, padded]
    materials: [paper]
    colors: [white, cream, brown, beige, red, blue]
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.0, 0.0], size: [1.0, 0.62], radius: 0.01}
      - name: flap
        shapes:
          - {type: polygon, points: [[-0.5, -0.31], [0.5, -0.31], [0.0, 0.06]], z: 1}
  - key: notepad
    name: notepad
    lvis: notepad
    length: [80, 130]
    attributes: [lined, blank, small, half-used, new]
    materials: [paper]
    colors: [yellow, white, pink, blue, green]
    parts:
      - name: pad
        shapes:
          - {type: rect, center: [0.05, 0.0], size: [0.9, 0.7], radius: 0.01}
          - {type: line, points: [[-0.3, -0.24], [0.44, -0.24]], width: 0.012, z: 1}
          - {type: line, points: [[-0.3, -0.12], [0.44, -0.12]], width: 0.012, z: 1}
          - {type: line, points: [[-0.3, 0.0], [0.44, 0.0]], width: 0.012, z: 1}
          - {type: line, points: [[-0.3, 0.12], [0.44, 0.12]], width: 0.012, z: 1}
          - {type: line, points: [[-0.3, 0.24], [0.44, 0.24]], width: 0.012, z: 1}
      - name: binding
        materials: [cardboard, fabric]
        shapes:
          - {type: rect, center: [-0.44, 0.0], size: [0.12, 0.72], radius: 0.01, z: 1}
  - key: binder_clip
    name: binder clip
    lvis: clip
    length: [45, 70]
    attributes: [small, strong, office, spring-loaded, large]
    materials: [steel, chrome]
    colors: false
    parts:
      - name: handles
        shapes:
          - {type: ring, center: [-0.101, 0.0], radii: [0.372, 0.328], thickness: 0.055, arc: [90, 270]}
          - {type: ring, center: [-0.101, 0.0], radii: [0.262, 0.219], thickness: 0.055, arc: [90, 270]}
      - name: body
        color: [30, 30, 32]
        shapes:
          - {type: polygon, points: [[-0.068, -0.393], [0.5, -0.328], [0.5, 0.328], [-0.068, 0.393]], z: 1}
  - key: tape_roll
    name: tape roll
    lvis: "tape_(sticky_cloth_or_paper)"
    length: [55, 90]
    attributes: [sticky, half-used, new, wide, masking]
    materials: [clear plastic, paper, fabric]
    colors: true
    parts:
      - name: outer layer
        shapes:
          - {type: ring, center: [0.0, 0.0], radii: [0.388, 0.388], thickness: 0.224}
      - name: core
        materials: [cardboard]
        shapes:
          - {type: ring, center: [0.0, 0.0], radii: [0.245, 0.245], thickness: 0.071, z: 1}
  - key: tape_dispenser
    name: tape dispenser
    lvis: dispenser
    length: [85, 130]
    attributes: [heavy, desktop, office, weighted, full]
    materials: [plastic, black plastic, clear plastic]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: polygon, points: [[-0.5, 0.07], [-0.44, -0.08], [-0.1, -0.18], [0.3, -0.18], [0.44, -0.08], [0.5, 0.07], [0.5, 0.22], [-0.5, 0.22]]}
      - name: roll
        materials: [clear plastic]
        shapes:
          - {type: ring, center: [-0.08, 0.0], radii: [0.18, 0.18], thickness: 0.1, z: 1}
      - name: cutter
        materials: [steel]
        shapes:
          - {type: polygon, points: [[0.4, -0.12], [0.5, -0.1], [0.5, 0.0], [0.44, -0.04]], z: 1}
  - key: laptop_computer
    name: laptop
    lvis: "laptop_computer"
    length: [170, 240]
    attributes: [open, thin, new, powerful, old]
    materials: [aluminium, plastic, black plastic]
    colors: true
    parts:
      - name: base
        shapes:
          - {type: rect, center: [0.0, 0.178], size: [1.0, 0.556], radius: 0.033}
          - {type: rect, center: [0.0, 0.378], size: [0.289, 0.111], radius: 0.011, z: 1}
      - name: lid
        shapes:
          - {type: rect, center: [0.0, -0.289], size: [1.0, 0.333], radius: 0.033}
      - name: screen
        materials: [black plastic]
        color: [24, 30, 44]
        shapes:
          - {type: rect, center: [0.0, -0.289], size: [0.911, 0.267], radius: 0.011, z: 1}
      - name: keycaps
        materials: [black plastic]
        shapes:
          - {type: rect, center: [0.0, 0.111], size: [0.867, 0.267], radius: 0.011, z: 1}
  - key: keyboard
    name: keyboard
    lvis: "computer_keyboard"
    length: [180, 250]
    attributes: [wireless, mechanical, slim, dusty, compact]
    materials: [plastic, black plastic, white plastic, aluminium]
    colors: true
    parts:
      - name: frame
        shapes:
          - {type: rect, center: [0.0, 0.0], size: [1.0, 0.36], radius: 0.03}
      - name: keycaps
        materials: [black plastic, white plastic, plastic]
        shapes:
          - {type: rect, center: [-0.43, -0.12], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [-0.352, -0.12], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [-0.274, -0.12], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [-0.196, -0.12], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [-0.118, -0.12], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [-0.04, -0.12], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [0.038, -0.12], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [0.116, -0.12], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [0.194, -0.12], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [0.272, -0.12], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [0.35, -0.12], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [0.428, -0.12], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [-0.43, -0.045], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [-0.352, -0.045], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [-0.274, -0.045], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [-0.196, -0.045], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [-0.118, -0.045], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [-0.04, -0.045], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [0.038, -0.045], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [0.116, -0.045], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [0.194, -0.045], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [0.272, -0.045], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [0.35, -0.045], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [0.428, -0.045], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [-0.43, 0.03], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [-0.352, 0.03], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [-0.274, 0.03], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [-0.196, 0.03], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [-0.118, 0.03], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [-0.04, 0.03], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [0.038, 0.03], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [0.116, 0.03], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [0.194, 0.03], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [0.272, 0.03], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [0.35, 0.03], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [0.428, 0.03], size: [0.066, 0.062], radius: 0.01, z: 1}
          - {type: rect, center: [0.0, 0.11], size: [0.42, 0.06], radius: 0.01, z: 1}
          - {type: rect, center: [-0.37, 0.11], size: [0.18, 0.06], radius: 0.01, z: 1}
          - {type: rect, center: [0.37, 0.11], size: [0.18, 0.06], radius: 0.01, z: 1}
  - key: headphones
    name: headphones
    plural: headphones
    lvis: headset
    length: [110, 160]
    attributes: [wireless, noise-cancelling, folded, padded, old]
    materials: [plastic, black plastic, white plastic, aluminium]
    colors: true
    parts:
      - name: headband
        shapes:
          - {type: ring, center: [0.0, 0.075], radii: [0.396, 0.375], thickness: 0.073, arc: [180, 360]}
      - name: ear pads
        shapes:
          - {type: rect, center: [-0.417, 0.18], size: [0.167, 0.312], radius: 0.062, z: 1}
          - {type: rect, center: [0.417, 0.18], size: [0.167, 0.312], radius: 0.062, z: 1}
  - key: film_camera
    name: film camera
    lvis: camera
    length: [90, 140]
    attributes: [compact, vintage, expensive, old, battered]
    materials: [black plastic, plastic, aluminium, leather]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.0, 0.04], size: [1.0, 0.6], radius: 0.08}
          - {type: rect, center: [-0.2, -0.29], size: [0.26, 0.1], radius: 0.03}
      - name: lens
        materials: [black plastic]
        shapes:
          - {type: ellipse, center: [0.08, 0.07], radii: [0.23, 0.23], z: 1}
          - {type: ring, center: [0.08, 0.07], radii: [0.14, 0.14], thickness: 0.04, z: 2}
      - name: button
        materials: [chrome, black plastic]
        shapes:
          - {type: rect, center: [0.3, -0.28], size: [0.13, 0.08], radius: 0.02}
  - key: alarm_clock
    name: alarm clock
    lvis: "alarm_clock"
    length: [80, 120]
    attributes: [loud, old-fashioned, ticking, small, vintage]
    materials: [plastic, steel, brass]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: ellipse, center: [0.0, 0.028], radii: [0.381, 0.381]}
          - {type: line, points: [[-0.212, 0.336], [-0.297, 0.463]], width: 0.074}
          - {type: line, points: [[0.212, 0.336], [0.297, 0.463]], width: 0.074}
      - name: bells
        materials: [brass, steel, chrome]
        shapes:
          - {type: ellipse, center: [-0.286, -0.374], radii: [0.159, 0.106], angle: -35, z: -1}
          - {type: ellipse, center: [0.286, -0.374], radii: [0.159, 0.106], angle: 35, z: -1}
          - {type: line, points: [[0.0, -0.342], [0.0, -0.469]], width: 0.042}
      - name: dial
        materials: [paper]
        color: [240, 238, 230]
        shapes:
          - {type: ellipse, center: [0.0, 0.028], radii: [0.318, 0.318], z: 1}
          - {type: line, points: [[0.0, 0.028], [0.0, -0.183]], width: 0.032, z: 2}
          - {type: line, points: [[0.0, 0.028], [0.148, 0.103]], width: 0.032, z: 2}
  - key: battery
    name: battery
    lvis: battery
    length: [60, 95]
    attributes: [rechargeable, new, dead, alkaline, spare]
    materials: [steel, plastic]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.046, 0.0], size: [0.907, 0.309], radius: 0.041}
          - {type: rect, center: [0.397, 0.0], size: [0.206, 0.32], radius: 0.021, z: 1}
      - name: terminal
        materials: [chrome, steel]
        shapes:
          - {type: rect, center: [-0.448, 0.0], size: [0.103, 0.165], radius: 0.021}
  - key: joystick
    name: joystick
    lvis: joystick
    length: [80, 125]
    attributes: [arcade, gaming, old, worn, wired]
    materials: [black plastic, plastic]
    colors: true
    parts:
      - name: stick
        shapes:
          - {type: line, points: [[0.0, 0.137], [0.0, -0.302]], width: 0.077}
          - {type: ellipse, center: [0.0, -0.368], radii: [0.132, 0.132]}
      - name: base
        shapes:
          - {type: rect, center: [0.0, 0.313], size: [0.989, 0.374], radius: 0.088, z: 1}
          - {type: ellipse, center: [0.33, 0.203], radii: [0.066, 0.044], z: 2}
  - key: electric_toothbrush
    name: electric toothbrush
    lvis: toothbrush
    length: [100, 150]
    attributes: [rechargeable, new, used, sleek, soft]
    materials: [white plastic, plastic]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [-0.197, 0.0], size: [0.606, 0.162], radius: 0.071}
          - {type: ellipse, center: [-0.056, 0.0], radii: [0.045, 0.045], z: 1}
      - name: head
        materials: [white plastic]
        shapes:
          - {type: rect, center: [0.177, 0.0], size: [0.202, 0.071], radius: 0.03}
          - {type: rect, center: [0.399, 0.0], size: [0.202, 0.101], radius: 0.04}
      - name: bristles
        materials: [plastic, white plastic]
        shapes:
          - {type: rect, center: [0.409, 0.0], size: [0.162, 0.071], radius: 0.02, z: 1}
  - key: razor
    name: razor
    lvis: razorblade
    length: [80, 130]
    attributes: [disposable, sharp, new, used, five-blade]
    materials: [plastic, stainless steel, chrome]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: rect, center: [-0.061, 0.0], size: [0.878, 0.092], radius: 0.041}
      - name: head
        shapes:
          - {type: rect, center: [0.429, 0.0], size: [0.143, 0.367], radius: 0.041, z: 1}
          - {type: line, points: [[0.469, -0.163], [0.469, 0.163]], width: 0.031, z: 2}
  - key: lip_balm
    name: lip balm
    lvis: "lip_balm"
    length: [45, 70]
    attributes: [small, soothing, new, half-used, pocket]
    materials: [plastic]
    colors: true
    parts:
      - name: tube
        shapes:
          - {type: rect, center: [0.14, 0.0], size: [0.72, 0.28], radius: 0.06}
      - name: cap
        shapes:
          - {type: rect, center: [-0.33, 0.0], size: [0.34, 0.3], radius: 0.06, z: 1}
  - key: shampoo_bottle
    name: shampoo bottle
    lvis: shampoo
    length: [100, 150]
    attributes: [half-empty, full, travel-size, new, slippery]
    materials: [plastic, white plastic, clear plastic]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.116, 0.0], size: [0.768, 0.424], radius: 0.121}
      - name: cap
        materials: [white plastic, black plastic, plastic]
        shapes:
          - {type: rect, center: [-0.379, 0.0], size: [0.242, 0.303], radius: 0.04}
  - key: hand_mirror
    name: hand mirror
    lvis: mirror
    length: [110, 170]
    attributes: [round, antique, small, ornate, handheld]
    materials: [plastic, silver, brass, wood]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: rect, center: [-0.322, 0.0], size: [0.356, 0.089], radius: 0.04}
          - {type: rect, center: [-0.124, 0.0], size: [0.079, 0.099], radius: 0.02}
      - name: frame
        shapes:
          - {type: ring, center: [0.193, 0.0], radii: [0.277, 0.238], thickness: 0.059, z: 1}
      - name: glass
        materials: [glass]
        shapes:
          - {type: ellipse, center: [0.193, 0.0], radii: [0.267, 0.228]}
  - key: nail_file
    name: nail file
    lvis: nailfile
    length: [85, 130]
    attributes: [slim, worn, small, double-sided, handy]
    materials: [steel, paper, glass]
    colors: false
    parts:
      - name: grip
        materials: [plastic, rubber]
        shapes:
          - {type: rect, center: [-0.36, 0.0], size: [0.28, 0.11], radius: 0.05}
      - name: blade
        shapes:
          - {type: polygon, points: [[-0.22, -0.05], [0.44, -0.05], [0.5, 0.0], [0.44, 0.05], [-0.22, 0.05]]}
  - key: adjustable_wrench
    name: adjustable wrench
    lvis: wrench
    length: [110, 170]
    attributes: [heavy, adjustable, greasy, sturdy, old]
    materials: [steel, chrome, stainless steel]
    colors: false
    parts:
      - name: handle
        shapes:
          - {type: polygon, points: [[-0.5, -0.035], [0.15, -0.05], [0.15, 0.07], [-0.5, 0.055]]}
          - {type: ellipse, center: [-0.42, 0.01], radii: [0.025, 0.025], z: 1}
      - name: head
        shapes:
          - {type: polygon, points: [[0.1, -0.07], [0.2, -0.15], [0.42, -0.15], [0.5, -0.09], [0.5, -0.03], [0.34, -0.03], [0.34, 0.05], [0.48, 0.05], [0.48, 0.11], [0.4, 0.15], [0.2, 0.14], [0.1, 0.09]], z: 1}
  - key: wire_cutters
    name: wire cutters
    plural: wire cutters
    lvis: pliers
    length: [90, 140]
    attributes: [insulated, sharp, small, sturdy, heavy-duty]
    materials: [plastic, rubber, black plastic]
    colors: true
    parts:
      - name: handles
        shapes:
          - {type: line, points: [[-0.032, -0.03], [-0.456, -0.138]], width: 0.089}
          - {type: line, points: [[-0.032, 0.03], [-0.456, 0.138]], width: 0.089}
      - name: jaws
        materials: [steel, chrome]
        shapes:
          - {type: polygon, points: [[-0.012, -0.079], [0.303, -0.069], [0.5, 0.0], [0.303, 0.069], [-0.012, 0.079]], z: 1}
          - {type: ellipse, center: [0.007, 0.0], radii: [0.074, 0.074], z: 1}
  - key: hatchet
    name: hatchet
    lvis: ax
    length: [110, 170]
    attributes: [sharp, heavy, old, rusty, camping]
    materials: [steel, iron]
    colors: false
    parts:
      - name: handle
        materials: [wood, oak, black plastic]
        shapes:
          - {type: rect, center: [-0.05, -0.09], size: [0.9, 0.09], radius: 0.04}
      - name: head
        shapes:
          - {type: polygon, points: [[0.32, -0.21], [0.46, -0.21], [0.46, -0.05], [0.5, 0.21], [0.28, 0.21], [0.34, 0.01], [0.32, -0.01]], z: 1}
  - key: crowbar
    name: crowbar
    lvis: crowbar
    length: [130, 200]
    attributes: [heavy, long, rusty, sturdy, old]
    materials: [steel, iron]
    colors: [red, black, blue, grey]
    parts:
      - name: shaft
        shapes:
          - {type: rect, center: [-0.045, -0.108], size: [0.812, 0.059], radius: 0.02}
          - {type: polygon, points: [[-0.45, -0.137], [-0.5, -0.118], [-0.5, -0.088], [-0.45, -0.078]]}
      - name: claw
        shapes:
          - {type: ring, center: [0.371, -0.009], radii: [0.099, 0.099], thickness: 0.059, arc: [-90, 90]}
          - {type: line, points: [[0.371, 0.09], [0.272, 0.11]], width: 0.054}
  - key: hacksaw
    name: hacksaw
    lvis: handsaw
    length: [130, 200]
    attributes: [sharp, sturdy, metal-cutting, old, fine-toothed]
    materials: [steel, aluminium]
    colors: true
    parts:
      - name: handle
        materials: [black plastic, rubber, plastic]
        shapes:
          - {type: polygon, points: [[-0.5, -0.051], [-0.357, -0.122], [-0.296, 0.204], [-0.439, 0.224]]}
      - name: frame
        shapes:
          - {type: line, points: [[-0.357, -0.082], [-0.357, -0.204], [0.48, -0.204], [0.48, 0.102]], width: 0.041}
      - name: blade
        materials: [steel]
        shapes:
          - {type: rect, center: [0.061, 0.082], size: [0.837, 0.051]}
  - key: rasp
    name: rasp
    lvis: "file_(tool)"
    length: [110, 170]
    attributes: [coarse, rough, old, woodworking, long]
    materials: [steel]
    colors: false
    parts:
      - name: handle
        materials: [wood, black plastic, plastic]
        shapes:
          - {type: rect, center: [-0.36, 0.0], size: [0.28, 0.1], radius: 0.045}
      - name: blade
        shapes:
          - {type: polygon, points: [[-0.22, -0.05], [0.46, -0.035], [0.5, 0.0], [0.46, 0.035], [-0.22, 0.05]]}
  - key: toolbox
    name: toolbox
    lvis: toolbox
    length: [130, 200]
    attributes: [heavy, full, battered, portable, sturdy]
    materials: [plastic, steel, aluminium]
    colors: true
    parts:
      - name: handle
        materials: [black plastic, steel]
        shapes:
          - {type: ring, center: [0.0, -0.23], radii: [0.26, 0.14], thickness: 0.06, arc: [180, 360]}
      - name: body
        shapes:
          - {type: rect, center: [0.0, 0.12], size: [1.0, 0.56], radius: 0.04, z: 1}
          - {type: rect, center: [0.0, -0.18], size: [1.0, 0.08], radius: 0.03, z: 1}
      - name: latch
        materials: [steel, chrome]
        shapes:
          - {type: rect, center: [0.0, -0.1], size: [0.12, 0.12], radius: 0.02, z: 2}
  - key: lantern
    name: lantern
    lvis: lantern
    length: [90, 140]
    attributes: [old, camping, rusty, battery-powered, vintage]
    materials: [steel, black plastic, brass]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: ring, center: [0.0, -0.304], radii: [0.217, 0.174], thickness: 0.043, arc: [180, 360]}
      - name: globe
        materials: [glass]
        shapes:
          - {type: rect, center: [0.0, 0.087], size: [0.478, 0.565], radius: 0.109}
      - name: frame
        shapes:
          - {type: rect, center: [0.0, 0.435], size: [0.609, 0.13], radius: 0.033, z: 1}
          - {type: polygon, points: [[-0.304, -0.196], [0.304, -0.196], [0.13, -0.304], [-0.13, -0.304]], z: 1}
  - key: candlestick
    name: candlestick
    lvis: "candle_holder"
    length: [90, 140]
    attributes: [tall, ornate, antique, polished, heavy]
    materials: [brass, silver, glass, wood]
    colors: false
    parts:
      - name: stem
        shapes:
          - {type: rect, center: [0.041, 0.0], size: [0.714, 0.102], radius: 0.031}
          - {type: ellipse, center: [0.112, 0.0], radii: [0.051, 0.092]}
          - {type: ellipse, center: [-0.163, 0.0], radii: [0.041, 0.082]}
      - name: base
        shapes:
          - {type: polygon, points: [[0.337, -0.082], [0.5, -0.265], [0.5, 0.265], [0.337, 0.082]]}
      - name: socket
        shapes:
          - {type: rect, center: [-0.418, 0.0], size: [0.163, 0.245], radius: 0.031}
          - {type: rect, center: [-0.316, 0.0], size: [0.041, 0.367], radius: 0.01}
  - key: lighter
    name: lighter
    lvis: igniter
    length: [55, 85]
    attributes: [refillable, disposable, small, old, pocket]
    materials: [plastic, clear plastic, chrome]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.12, 0.01], size: [0.76, 0.42], radius: 0.08}
      - name: top
        materials: [chrome, steel, black plastic]
        shapes:
          - {type: rect, center: [-0.36, 0.01], size: [0.28, 0.4], radius: 0.04}
          - {type: ellipse, center: [-0.32, -0.13], radii: [0.09, 0.09], z: 1}
  - key: whistle
    name: whistle
    lvis: whistle
    length: [50, 80]
    attributes: [loud, small, shiny, sports, old]
    materials: [plastic, steel, brass]
    colors: true
    parts:
      - name: mouthpiece
        shapes:
          - {type: rect, center: [-0.23, -0.18], size: [0.54, 0.17], radius: 0.04}
      - name: body
        shapes:
          - {type: ellipse, center: [0.18, 0.0], radii: [0.32, 0.3], z: 1}
          - {type: ellipse, center: [0.18, 0.0], radii: [0.08, 0.08], z: 2}
  - key: hand_bell
    name: hand bell
    lvis: bell
    length: [80, 120]
    attributes: [loud, old, shiny, small, school]
    materials: [brass, silver, steel]
    colors: false
    parts:
      - name: handle
        materials: [wood, black plastic, walnut]
        shapes:
          - {type: rect, center: [-0.34, 0.0], size: [0.32, 0.12], radius: 0.05}
      - name: body
        shapes:
          - {type: polygon, points: [[-0.18, -0.12], [0.1, -0.2], [0.34, -0.34], [0.5, -0.38], [0.5, 0.38], [0.34, 0.34], [0.1, 0.2], [-0.18, 0.12]]}
  - key: pocket_watch
    name: pocket watch
    lvis: "pocket_watch"
    length: [60, 95]
    attributes: [antique, ticking, engraved, small, vintage]
    materials: [gold, silver, brass]
    colors: false
    parts:
      - name: case
        shapes:
          - {type: ellipse, center: [0.121, 0.0], radii: [0.379, 0.379]}
      - name: bow
        shapes:
          - {type: ring, center: [-0.378, 0.0], radii: [0.1, 0.1], thickness: 0.045}
          - {type: rect, center: [-0.268, 0.0], size: [0.07, 0.11], radius: 0.02}
      - name: dial
        materials: [paper]
        color: [240, 238, 228]
        shapes:
          - {type: ellipse, center: [0.121, 0.0], radii: [0.319, 0.319], z: 1}
          - {type: line, points: [[0.121, 0.0], [-0.059, -0.04]], width: 0.03, z: 2}
          - {type: line, points: [[0.121, 0.0], [0.181, 0.16]], width: 0.025, z: 2}
  - key: tea_light
    name: tea light
    lvis: candle
    length: [55, 80]
    attributes: [small, unlit, scented, half-burnt, new]
    materials: [aluminium]
    colors: false
    parts:
      - name: holder
        shapes:
          - {type: ring, center: [0.0, 0.0], radii: [0.46, 0.46], thickness: 0.08}
      - name: wax
        materials: [wax]
        shapes:
          - {type: ellipse, center: [0.0, 0.0], radii: [0.42, 0.42], z: -1}
      - name: wick
        materials: [fabric]
        color: [40, 36, 32]
        shapes:
          - {type: ellipse, center: [0.0, 0.0], radii: [0.09, 0.09], z: 1}
  - key: car_key
    name: car key
    lvis: key
    length: [70, 110]
    attributes: [spare, electronic, worn, new, remote]
    materials: [stainless steel, steel, chrome]
    colors: false
    parts:
      - name: fob
        materials: [black plastic]
        shapes:
          - {type: rect, center: [-0.3, 0.0], size: [0.4, 0.3], radius: 0.1}
          - {type: ellipse, center: [-0.34, 0.0], radii: [0.06, 0.06], z: 1}
      - name: blade
        shapes:
          - {type: polygon, points: [[-0.12, -0.05], [0.45, -0.05], [0.5, 0.0], [0.45, 0.05], [-0.12, 0.05]]}
  - key: mason_jar
    name: mason jar
    lvis: jar
    length: [75, 115]
    attributes: [empty, sealed, full, old, large]
    materials: [glass, tinted glass]
    colors: false
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.076, 0.0], size: [0.848, 0.707], radius: 0.101}
      - name: lid
        materials: [aluminium, brass, white plastic]
        shapes:
          - {type: rect, center: [-0.419, 0.0], size: [0.141, 0.626], radius: 0.03}
          - {type: rect, center: [-0.48, 0.0], size: [0.04, 0.566], radius: 0.01}
  - key: baseball
    name: baseball
    lvis: baseball
    length: [50, 80]
    attributes: [worn, new, signed, scuffed, official]
    materials: [leather]
    colors: false
    parts:
      - name: body
        color: [236, 232, 220]
        shapes:
          - {type: ellipse, center: [0.0, 0.0], radii: [0.5, 0.5]}
      - name: seams
        color: [200, 40, 40]
        shapes:
          - {type: ring, center: [-0.5, 0.0], radii: [0.3, 0.36], thickness: 0.05, arc: [-60, 60], z: 1}
          - {type: ring, center: [0.5, 0.0], radii: [0.3, 0.36], thickness: 0.05, arc: [120, 240], z: 1}
  - key: baseball_bat
    name: baseball bat
    lvis: "baseball_bat"
    length: [170, 240]
    attributes: [heavy, long, old, signed, scuffed]
    materials: [wood, aluminium, oak]
    colors: false
    parts:
      - name: handle
        shapes:
          - {type: rect, center: [-0.294, 0.0], size: [0.397, 0.055], radius: 0.025}
          - {type: ellipse, center: [-0.482, 0.0], radii: [0.018, 0.05]}
      - name: barrel
        shapes:
          - {type: polygon, points: [[-0.095, -0.03], [0.302, -0.06], [0.48, -0.064], [0.5, -0.05], [0.5, 0.05], [0.48, 0.064], [0.302, 0.06], [-0.095, 0.03]]}
  - key: soccer_ball
    name: soccer ball
    lvis: "soccer_ball"
    length: [70, 105]
    attributes: [worn, new, scuffed, inflated, muddy]
    materials: [leather, rubber, plastic]
    colors: false
    parts:
      - name: body
        color: [240, 240, 236]
        shapes:
          - {type: ellipse, center: [0.0, 0.0], radii: [0.5, 0.5]}
      - name: patches
        color: [30, 30, 32]
        shapes:
          - {type: polygon, points: [[0.0, -0.13], [0.124, -0.04], [0.076, 0.105], [-0.076, 0.105], [-0.124, -0.04]], z: 1}
          - {type: polygon, points: [[-0.1, -0.37], [-0.031, -0.465], [0.081, -0.429], [0.081, -0.311], [-0.031, -0.275]], z: 1}
          - {type: polygon, points: [[0.321, -0.209], [0.433, -0.173], [0.433, -0.056], [0.321, -0.019], [0.252, -0.114]], z: 1}
          - {type: polygon, points: [[0.298, 0.241], [0.298, 0.358], [0.187, 0.394], [0.117, 0.299], [0.187, 0.204]], z: 1}
          - {type: polygon, points: [[-0.137, 0.358], [-0.248, 0.394], [-0.317, 0.299], [-0.248, 0.204], [-0.137, 0.241]], z: 1}
          - {type: polygon, points: [[-0.383, -0.019], [-0.452, -0.114], [-0.383, -0.209], [-0.271, -0.173], [-0.271, -0.056]], z: 1}
  - key: basketball
    name: basketball
    lvis: basketball
    length: [80, 110]
    attributes: [worn, bouncy, new, grippy, inflated]
    materials: [rubber, leather]
    colors: false
    parts:
      - name: body
        color: [210, 110, 40]
        shapes:
          - {type: ellipse, center: [0.0, 0.0], radii: [0.495, 0.495]}
      - name: seams
        color: [30, 28, 26]
        shapes:
          - {type: line, points: [[-0.485, 0.0], [0.485, 0.0]], width: 0.03, z: 1}
          - {type: line, points: [[0.0, -0.485], [0.0, 0.485]], width: 0.03, z: 1}
          - {type: ring, center: [-0.495, 0.0], radii: [0.297, 0.396], thickness: 0.03, arc: [-55, 55], z: 1}
          - {type: ring, center: [0.495, 0.0], radii: [0.297, 0.396], thickness: 0.03, arc: [125, 235], z: 1}
  - key: dumbbell
    name: dumbbell
    lvis: dumbbell
    length: [90, 140]
    attributes: [heavy, small, worn, hexagonal, light]
    materials: [cast iron, rubber, plastic]
    colors: true
    parts:
      - name: handle
        materials: [chrome, steel]
        shapes:
          - {type: rect, center: [0.0, 0.0], size: [0.595, 0.119], radius: 0.036}
      - name: weights
        shapes:
          - {type: rect, center: [-0.417, 0.0], size: [0.167, 0.548], radius: 0.048}
          - {type: rect, center: [0.417, 0.0], size: [0.167, 0.548], radius: 0.048}
          - {type: rect, center: [-0.31, 0.0], size: [0.071, 0.357], radius: 0.024}
          - {type: rect, center: [0.31, 0.0], size: [0.071, 0.357], radius: 0.024}
  - key: ping_pong_paddle
    name: ping-pong paddle
    lvis: racket
    length: [100, 150]
    attributes: [worn, new, lightweight, grippy, old]
    materials: [rubber]
    colors: [red, black]
    parts:
      - name: handle
        materials: [wood, bamboo]
        shapes:
          - {type: rect, center: [-0.34, 0.0], size: [0.32, 0.1], radius: 0.04}
          - {type: rect, center: [-0.17, 0.0], size: [0.06, 0.14], radius: 0.02}
      - name: blade
        color: [196, 40, 40]
        shapes:
          - {type: ellipse, center: [0.17, 0.0], radii: [0.33, 0.3], z: 1}
  - key: toy_car
    name: toy car
    lvis: toy
    length: [60, 100]
    attributes: [small, shiny, battered, vintage, miniature]
    materials: [plastic, steel]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.0, 0.0], size: [1.0, 0.489], radius: 0.156, z: 1}
      - name: wheels
        materials: [rubber]
        shapes:
          - {type: rect, center: [-0.311, -0.267], size: [0.2, 0.111], radius: 0.033}
          - {type: rect, center: [0.311, -0.267], size: [0.2, 0.111], radius: 0.033}
          - {type: rect, center: [-0.311, 0.267], size: [0.2, 0.111], radius: 0.033}
          - {type: rect, center: [0.311, 0.267], size: [0.2, 0.111], radius: 0.033}
      - name: windows
        materials: [tinted glass]
        shapes:
          - {type: rect, center: [0.044, 0.0], size: [0.356, 0.378], radius: 0.056, z: 2}
  - key: rubber_duck
    name: rubber duck
    lvis: toy
    length: [55, 90]
    attributes: [squeaky, small, cute, bath, floating]
    materials: [rubber, plastic]
    colors: [yellow, pink, white, blue]
    parts:
      - name: body
        color: [240, 210, 50]
        shapes:
          - {type: ellipse, center: [0.084, 0.109], radii: [0.396, 0.277]}
          - {type: polygon, points: [[0.381, -0.01], [0.5, -0.168], [0.46, 0.089]]}
      - name: head
        color: [240, 210, 50]
        shapes:
          - {type: ellipse, center: [-0.193, -0.188], radii: [0.198, 0.198], z: 1}
          - {type: ellipse, center: [-0.233, -0.248], radii: [0.035, 0.035], z: 2}
      - name: beak
        materials: [plastic]
        color: [236, 130, 30]
        shapes:
          - {type: ellipse, center: [-0.411, -0.139], radii: [0.089, 0.05], z: 2}
  - key: piggy_bank
    name: piggy bank
    lvis: "piggy_bank"
    length: [80, 120]
    attributes: [cute, heavy, full, glossy, small]
    materials: [ceramic, porcelain, plastic]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: ellipse, center: [0.048, 0.005], radii: [0.452, 0.323], z: 1}
          - {type: polygon, points: [[-0.231, -0.253], [-0.296, -0.425], [-0.102, -0.296]], z: 1}
          - {type: rect, center: [0.027, -0.285], size: [0.172, 0.027], z: 2}
      - name: snout
        shapes:
          - {type: ellipse, center: [-0.425, 0.027], radii: [0.075, 0.108], z: 2}
      - name: legs
        shapes:
          - {type: rect, center: [-0.21, 0.349], size: [0.097, 0.129], radius: 0.022}
          - {type: rect, center: [-0.038, 0.36], size: [0.097, 0.129], radius: 0.022}
          - {type: rect, center: [0.156, 0.36], size: [0.097, 0.129], radius: 0.022}
          - {type: rect, center: [0.306, 0.349], size: [0.097, 0.129], radius: 0.022}
  - key: glove
    name: glove
    lvis: glove
    length: [90, 140]
    attributes: [warm, worn, lined, thick, odd]
    materials: [leather, wool, rubber, cotton]
    colors: true
    parts:
      - name: cuff
        shapes:
          - {type: rect, center: [-0.379, 0.075], size: [0.241, 0.402], radius: 0.06}
      - name: palm
        shapes:
          - {type: rect, center: [-0.078, 0.095], size: [0.422, 0.442], radius: 0.121, z: 1}
      - name: fingers
        shapes:
          - {type: line, points: [[0.103, -0.075], [0.455, -0.075]], width: 0.09}
          - {type: line, points: [[0.103, 0.025], [0.455, 0.025]], width: 0.09}
          - {type: line, points: [[0.103, 0.126], [0.455, 0.126]], width: 0.09}
          - {type: line, points: [[0.103, 0.226], [0.455, 0.226]], width: 0.09}
          - {type: line, points: [[-0.038, -0.106], [0.103, -0.266]], width: 0.101}
  - key: sock
    name: sock
    lvis: sock
    length: [100, 150]
    attributes: [striped, odd, warm, thick, new]
    materials: [cotton, wool]
    colors: true
    parts:
      - name: cuff
        shapes:
          - {type: rect, center: [-0.431, -0.174], size: [0.138, 0.295], radius: 0.029, z: 1}
      - name: leg
        shapes:
          - {type: rect, center: [-0.107, -0.174], size: [0.589, 0.275], radius: 0.059}
      - name: foot
        shapes:
          - {type: rect, center: [0.247, 0.042], size: [0.491, 0.275], radius: 0.128, angle: 55}
  - key: baseball_cap
    name: baseball cap
    lvis: "baseball_cap"
    length: [100, 150]
    attributes: [faded, adjustable, old, sporty, new]
    materials: [cotton, canvas, wool]
    colors: true
    parts:
      - name: brim
        shapes:
          - {type: ellipse, center: [0.235, 0.0], radii: [0.265, 0.327], z: -1}
      - name: crown
        shapes:
          - {type: ellipse, center: [-0.112, 0.0], radii: [0.388, 0.367]}
          - {type: ellipse, center: [-0.112, 0.0], radii: [0.041, 0.041], z: 1}
          - {type: line, points: [[-0.112, 0.0], [0.255, 0.0]], width: 0.015, z: 1}
          - {type: line, points: [[-0.112, 0.0], [-0.418, -0.204]], width: 0.015, z: 1}
          - {type: line, points: [[-0.112, 0.0], [-0.418, 0.204]], width: 0.015, z: 1}
  - key: belt
    name: belt
    lvis: belt
    length: [170, 240]
    attributes: [long, worn, thin, braided, new]
    materials: [leather, canvas, fabric]
    colors: [black, brown, beige, navy, grey]
    parts:
      - name: buckle
        materials: [brass, silver, steel, chrome]
        shapes:
          - {type: ring, center: [-0.419, 0.0], radii: [0.066, 0.092], thickness: 0.029, z: 1}
          - {type: line, points: [[-0.481, 0.0], [-0.348, 0.0]], width: 0.015, z: 1}
      - name: strap
        shapes:
          - {type: rect, center: [0.061, 0.0], size: [0.878, 0.092], radius: 0.02}
          - {type: ellipse, center: [0.194, 0.0], radii: [0.01, 0.01], z: 1}
          - {type: ellipse, center: [0.255, 0.0], radii: [0.01, 0.01], z: 1}
          - {type: ellipse, center: [0.316, 0.0], radii: [0.01, 0.01], z: 1}
          - {type: ellipse, center: [0.377, 0.0], radii: [0.01, 0.01], z: 1}
  - key: necktie
    name: necktie
    lvis: necktie
    length: [130, 200]
    attributes: [striped, narrow, patterned, formal, loosened]
    materials: [silk, fabric]
    colors: true
    parts:
      - name: knot
        shapes:
          - {type: polygon, points: [[-0.5, -0.06], [-0.38, -0.08], [-0.38, 0.08], [-0.5, 0.06]], z: 1}
      - name: blade
        shapes:
          - {type: polygon, points: [[-0.38, -0.05], [0.36, -0.11], [0.5, 0.0], [0.36, 0.11], [-0.38, 0.05]]}
  - key: handbag
    name: handbag
    lvis: handbag
    length: [100, 150]
    attributes: [stylish, small, designer, worn, elegant]
    materials: [leather, canvas, fabric]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: ring, center: [0.0, -0.105], radii: [0.26, 0.26], thickness: 0.06, arc: [180, 360]}
      - name: body
        shapes:
          - {type: polygon, points: [[-0.44, -0.105], [0.44, -0.105], [0.5, 0.395], [-0.5, 0.395]], z: 1}
      - name: clasp
        materials: [gold, silver, brass]
        shapes:
          - {type: rect, center: [0.0, -0.035], size: [0.12, 0.09], radius: 0.02, z: 2}
  - key: flip_flop
    name: flip-flop
    plural: flip-flops
    lvis: "flip-flop_(sandal)"
    length: [100, 150]
    attributes: [worn, sandy, comfortable, cheap, new]
    materials: [rubber, foam, plastic]
    colors: true
    parts:
      - name: strap
        shapes:
          - {type: line, points: [[0.3, 0.0], [-0.06, -0.15]], width: 0.05, z: 1}
          - {type: line, points: [[0.3, 0.0], [-0.06, 0.15]], width: 0.05, z: 1}
          - {type: ellipse, center: [0.3, 0.0], radii: [0.035, 0.035], z: 2}
      - name: sole
        shapes:
          - {type: ellipse, center: [0.22, 0.0], radii: [0.28, 0.19]}
          - {type: ellipse, center: [-0.24, 0.0], radii: [0.26, 0.15]}
          - {type: rect, center: [0.0, 0.0], size: [0.4, 0.3], radius: 0.05}
  - key: tote_bag
    name: tote bag
    lvis: "tote_bag"
    length: [110, 170]
    attributes: [roomy, reusable, empty, printed, sturdy]
    materials: [canvas, cotton, fabric]
    colors: true
    parts:
      - name: handles
        shapes:
          - {type: ring, center: [-0.17, -0.245], radii: [0.128, 0.234], thickness: 0.043, arc: [180, 360]}
          - {type: ring, center: [0.17, -0.245], radii: [0.128, 0.234], thickness: 0.043, arc: [180, 360]}
      - name: body
        shapes:
          - {type: rect, center: [0.0, 0.128], size: [0.851, 0.745], radius: 0.021, z: 1}
  - key: watering_can
    name: watering can
    lvis: "watering_can"
    length: [120, 180]
    attributes: [large, old, dented, full, garden]
    materials: [plastic, steel, copper]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: ring, center: [-0.191, -0.148], radii: [0.272, 0.247], thickness: 0.074, arc: [180, 360]}
      - name: body
        shapes:
          - {type: rect, center: [-0.191, 0.148], size: [0.618, 0.569], radius: 0.062, z: 1}
      - name: spout
        shapes:
          - {type: line, points: [[0.056, 0.321], [0.39, -0.247]], width: 0.074}
          - {type: ellipse, center: [0.427, -0.309], radii: [0.062, 0.099], angle: -30}
  - key: flowerpot
    name: flowerpot
    lvis: flowerpot
    length: [80, 120]
    attributes: [empty, small, cracked, round, garden]
    materials: [terracotta, ceramic, plastic]
    colors: true
    parts:
      - name: rim
        shapes:
          - {type: rect, center: [0.0, -0.372], size: [1.0, 0.156], radius: 0.033, z: 1}
      - name: body
        shapes:
          - {type: polygon, points: [[-0.444, -0.306], [0.444, -0.306], [0.333, 0.45], [-0.333, 0.45]]}
  - key: shears
    name: shears
    plural: shears
    lvis: shears
    length: [130, 200]
    attributes: [sharp, heavy, garden, rusty, long]
    materials: [steel, stainless steel]
    colors: false
    parts:
      - name: handles
        materials: [wood, plastic, rubber]
        shapes:
          - {type: line, points: [[-0.457, -0.096], [-0.026, -0.024]], width: 0.086}
          - {type: line, points: [[-0.457, 0.096], [-0.026, 0.024]], width: 0.086}
      - name: blades
        shapes:
          - {type: polygon, points: [[-0.026, -0.048], [0.5, -0.01], [0.481, 0.013], [-0.026, 0.029]], z: 1}
          - {type: polygon, points: [[-0.026, 0.048], [0.5, 0.01], [0.481, -0.013], [-0.026, -0.029]], z: 1}
          - {type: ellipse, center: [0.022, 0.0], radii: [0.038, 0.038], z: 2}
