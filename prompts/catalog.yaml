# Offline object catalog: everyday graspable objects, their part lists and
# 2-D part geometry for the procedural renderer (stages/render/procedural.py).
# Loaded and validated by pipeline/catalog.py (load_catalog); see that module
# for the exact rules.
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
# (tests/test_render_procedural.py checks this).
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
    attributes: [shiny, polished, silver, dinner, clean, old]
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
    attributes: [shiny, polished, silver, dessert, clean, small]
    materials: [stainless steel, steel, silver, plastic]
    colors: false
    parts:
      - name: handle
        shapes:
          - {type: polygon, points: [[-0.48, -0.04], [-0.44, -0.05], [0.0, -0.03], [0.14, -0.022], [0.14, 0.022], [0.0, 0.03], [-0.44, 0.05], [-0.48, 0.04]]}
      - name: bowl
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
      - name: bowl
        shapes:
          - {type: ellipse, center: [0.33, 0.0], radii: [0.165, 0.165]}
  - key: mug
    name: mug
    lvis: mug
    length: [75, 115]
    attributes: [coffee, ceramic, large, chipped, glossy, favourite]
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
    attributes: [empty, full, tall, refillable, transparent, sealed]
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
    attributes: [crystal, elegant, empty, delicate, tall, clean]
    materials: [glass, tinted glass]
    colors: false
    parts:
      - name: stem
        shapes:
          - {type: rect, center: [0.22, 0.0], size: [0.42, 0.045], radius: 0.015}
      - name: bowl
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
    attributes: [deep, round, empty, soup, small, glazed]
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
    attributes: [deep, stainless, heavy, small, shiny, well-used]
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
    attributes: [porcelain, floral, antique, small, round, glazed]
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
    attributes: [wooden, thick, rectangular, scratched, large, clean]
    materials: [wood, bamboo, plastic, marble]
    colors: false
    parts:
      - name: handle
        shapes:
          - {type: ring, center: [-0.4, 0.0], radii: [0.07, 0.09], thickness: 0.05}
          - {type: rect, center: [-0.33, 0.0], size: [0.06, 0.2], radius: 0.01}
      - name: board
        shapes:
          - {type: rect, center: [0.07, 0.0], size: [0.86, 0.58], radius: 0.05, z: 1}
  - key: rolling_pin
    name: rolling pin
    lvis: rolling_pin
    length: [130, 200]
    attributes: [wooden, smooth, floury, long, heavy, classic]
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
    attributes: [wooden, long, stirring, worn, smooth, kitchen]
    materials: [wood, bamboo, walnut, oak]
    colors: false
    parts:
      - name: handle
        shapes:
          - {type: rect, center: [-0.17, 0.0], size: [0.66, 0.065], radius: 0.03}
      - name: bowl
        shapes:
          - {type: ellipse, center: [0.32, 0.0], radii: [0.18, 0.105]}
  - key: measuring_cup
    name: measuring cup
    lvis: measuring_cup
    length: [95, 150]
    attributes: [graduated, baking, small, handy, clear, kitchen]
    materials: [stainless steel, plastic, glass, clear plastic]
    colors: true
    parts:
      - name: handle
        shapes:
          - {type: rect, center: [-0.3, 0.0], size: [0.42, 0.13], radius: 0.055}
      - name: cup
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
    attributes: [box, sharp, four-sided, metal, kitchen, sturdy]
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
    attributes: [glass, empty, sealed, mason, small, labelled]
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
    attributes: [small, glass, full, table, refillable, classic]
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
    attributes: [wooden, tall, classic, adjustable, kitchen, heavy]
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
    attributes: [metal, handy, small, sturdy, classic, bar]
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
    attributes: [sharp, office, large, stainless, pointed, sturdy]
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
    attributes: [flathead, phillips, magnetic, long, insulated, worn]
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
    attributes: [adjustable, heavy, chrome, metric, sturdy, greasy]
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
    attributes: [rubber, wooden, heavy, soft-faced, sturdy, workshop]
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
    attributes: [retractable, yellow, metric, pocket, handy, sturdy]
    materials: [plastic, black plastic]
    colors: true
    parts:
      - name: case
        shapes:
          - {type: rect, center: [-0.15, 0.0], size: [0.7, 0.72], radius: 0.2, z: 1}
          - {type: ellipse, center: [-0.15, 0.0], radii: [0.12, 0.12], z: 2}
      - name: tape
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
    attributes: [round, handheld, reading, large, old, brass-rimmed]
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
    attributes: [ballpoint, fountain, gel, retractable, new, chewed]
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
    attributes: [sharpened, graphite, yellow, short, new, chewed]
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
      - name: eraser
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
    attributes: [office, heavy-duty, desktop, full, metal, compact]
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
    attributes: [hardcover, thick, old, closed, paperback, leather-bound]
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
    attributes: [wooden, office, sturdy, letter-size, worn, empty]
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
    attributes: [tv, universal, black, old, slim, infrared]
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
    attributes: [smartphone, new, cracked, slim, touchscreen, old]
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
    attributes: [electric, soft, new, used, bamboo, manual]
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
    attributes: [paddle, round, wooden, detangling, old, soft]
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
    attributes: [reading, round, wire-rimmed, folded, prescription, thin]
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
    attributes: [folded, closed, compact, black, wet, striped]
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
    attributes: [brass, old, house, spare, small, shiny]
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
    attributes: [locked, heavy-duty, brass, small, combination, rusty]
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
    attributes: [leather, slim, folded, worn, bifold, fat]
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
      - name: tube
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
      - name: bottle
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
    attributes: [scented, unlit, tall, white, half-burnt, decorative]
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
    attributes: [empty, plastic, full, large, dented, cleaning]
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
    attributes: [woven, picnic, empty, wicker, round, handmade]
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
    attributes: [plastic, cleaning, full, trigger, refillable, empty]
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
    attributes: [pump, refillable, full, bathroom, liquid, glass]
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
    attributes: [incandescent, led, frosted, new, burnt-out, energy-saving]
    materials: [glass]
    colors: false
    parts:
      - name: bulb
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
    attributes: [round, bouncy, small, inflatable, striped, rubber]
    materials: [rubber, plastic, leather]
    colors: true
    parts:
      - name: ball
        shapes:
          - {type: ellipse, center: [0.0, 0.0], radii: [0.5, 0.5]}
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
    attributes: [lightweight, professional, old, graphite, strung, junior]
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
    attributes: [flying, plastic, bright, round, lightweight, scratched]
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
    attributes: [ripe, yellow, fresh, spotted, curved, organic]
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
    attributes: [ripe, shiny, fresh, juicy, crisp, organic]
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
    attributes: [fresh, orange, long, organic, crunchy, raw]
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
    attributes: [ripe, juicy, fresh, green, organic, soft]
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
