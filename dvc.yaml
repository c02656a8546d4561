# The pipeline DAG. Each stage runs `python -m pipeline run <stage>`, reads only the params keys listed
# (its section and the globals it declares in `globals_read`),
# and depends on the code it imports (tests/pipeline/test_dvc.py checks this file against the stage classes).
# Chunk directories are `persist: true` (the stages resume by chunk fingerprint themselves) and
# `cache: false` (they are reproducible intermediates; caching them would double the disk they take).
stages:
  scenes:
    cmd: python -m pipeline run scenes
    deps: [pipeline, schemas, domain, stages/__init__.py, stages/scenes, prompts/catalog.yaml, prompts/materials.yaml, prompts/templates.yaml, prompts/lvis_v1_categories.tsv, prompts/llm]
    params: [seed, chunk_size, scenes, split]
    outs:
      - data/scenes: {persist: true, cache: false}
  dedup:
    cmd: python -m pipeline run dedup
    deps: [pipeline, schemas, domain, stages/__init__.py, stages/dedup, data/scenes]
    params: [dedup]
    outs:
      - data/dedup: {persist: true, cache: false}
  render:
    cmd: python -m pipeline run render
    deps: [pipeline, schemas, domain, stages/__init__.py, stages/render, prompts/catalog.yaml, prompts/materials.yaml, prompts/lvis_v1_categories.tsv, data/dedup]
    params: [seed, render]
    outs:
      - data/render: {persist: true, cache: false}
  ground:
    cmd: python -m pipeline run ground
    deps: [pipeline, schemas, domain, stages/__init__.py, stages/ground, prompts/catalog.yaml, prompts/materials.yaml, prompts/lvis_v1_categories.tsv, data/render, data/dedup]
    params: [ground]
    outs:
      - data/ground: {persist: true, cache: false}
  grasp:
    cmd: python -m pipeline run grasp
    deps: [pipeline, schemas, domain, dataset, stages/__init__.py, stages/grasp, graspnet, stages/filter, stages/render, models/graspnet/graspnet.safetensors, data/ground, data/render]
    params: [seed, grasp]
    outs:
      - data/grasp: {persist: true, cache: false}
  filter:
    cmd: python -m pipeline run filter
    deps: [pipeline, schemas, domain, stages/__init__.py, stages/filter, data/grasp, data/ground]
    params: [filter]
    outs:
      - data/filter: {persist: true, cache: false}
  split:
    cmd: python -m pipeline run split
    deps: [pipeline, schemas, domain, stages/__init__.py, stages/split.py, prompts/catalog.yaml, prompts/materials.yaml, prompts/lvis_v1_categories.tsv, data/filter, data/dedup, data/ground]
    params: [split]
    outs:
      - data/split: {persist: true, cache: false}
  shard:
    cmd: python -m pipeline run shard
    deps: [pipeline, schemas, domain, dataset, stages, schemas/README.md, schemas/shard_features.json, data/split, data/dedup, data/render, data/ground, data/grasp, data/filter]
    params: [seed, shard]
    outs:
      - shards
      - data/shard: {persist: true, cache: false}
  evaluate:
    cmd: python -m pipeline run evaluate
    deps: [pipeline, schemas, domain, dataset, stages/__init__.py, stages/evaluate.py, stages/grasp, graspnet, stages/filter, stages/render, models/graspnet/graspnet.safetensors, shards, data/shard]
    params: [seed, evaluate, grasp, filter]
    outs:
      - data/evaluate: {cache: false}
  report:
    cmd: python -m pipeline run report
    deps: [pipeline, schemas, domain, dataset, stages/__init__.py, stages/report.py, stages/report_plots.py, stages/filter, data/scenes, data/dedup, data/render, data/ground, data/grasp, data/filter, data/split, data/shard, data/evaluate, shards]
    params: [report, shard]
    metrics:
      - summary.json: {cache: false}  # the headline figures (stages/report.py headline)
    outs:
      - metrics.json: {cache: false}  # every figure; timings.json is written beside it, unhashed
      - report: {cache: false}  # the plots, their tables and preview.png (the top-level plots: below)

# What `dvc plots show` draws (stages/report_plots.py): the report stage's PNG figures as images, and the
# same numbers from the CSV table beside each figure as Vega-Lite charts. `dvc plots show --json` needs no
# browser; the PNGs are the offline route (the HTML loads vega from a CDN).
plots:
  - report/description_words.png
  - report/object_names.png
  - report/part_names.png
  - report/split.png
  - report/torque.png
  - report/grasps_per_part.png
  - report/grasps_per_object.png
  - report/rejects.png
  - report/preview.png
  - report/description_words.csv:
      template: bar_horizontal
      x: descriptions
      y: words
      title: Words per scene description
  - report/object_names.csv:
      template: bar_horizontal_sorted
      x: mentions
      y: object
      title: Most frequent object names
  - report/part_names.csv:
      template: bar_horizontal_sorted
      x: mentions
      y: part
      title: Most frequent part names
  - report/split.csv:
      template: bar_horizontal
      x: count
      y: label
      title: Base / new split
  - report/torque.csv:
      template: bar_horizontal
      x: grasps
      y: bin
      title: Grasps per T~ bin
  - report/grasps_per_part.csv:
      template: linear
      x: grasps
      y: [parts_stored, parts_positive]
      title: Parts by stored and positive grasps
  - report/grasps_per_object.csv:
      template: linear
      x: grasps
      y: [objects_stored, objects_positive]
      title: Objects by stored and positive grasps
  - report/rejects.csv:
      template: bar_horizontal
      x: count
      y: label
      title: Rejects by stage and reason
