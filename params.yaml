# Parameters of the pipeline. Each stage reads the two globals and its own section (dvc.yaml lists
# exactly those keys). Unknown or out-of-range keys fail at start, naming the key:
#   python -m pipeline check
seed: 20261213
chunk_size: 64          # samples per chunk file; a rerun skips finished chunks

scenes:
  backend: template     # offline: catalog + templates in prompts/
  num_scenes: 300
  min_objects: 2
  max_objects: 5
  extra_part_instruction: 0.5

dedup:
  threshold: 0.85       # drop a scene whose BERTScore F1 against an earlier kept one is above this
  model: null           # local encoder path; null = packaged all-MiniLM-L6-v2
  num_layers: 6
  idf: false
  baseline_path: null   # bert_score baseline file: rescale scores when given
  candidates: 64        # exact BERTScore on the 64 nearest earlier kept scenes (0 = all)
  batch_size: 64

render:
  backend: procedural
  width: 416            # the anchor dataset's resolution
  height: 416
  png_level: 3
  procedural:
    min_visible: 0.6
    max_tries: 50

ground:
  backend: renderer     # the procedural renderer's ground truth, as segmenter records
  min_object_area: 64
  min_part_area: 24

grasp:
  backend: antipodal
  antipodal:
    per_part: 6
    opening_margin: 0.2
    opening_pad: 2.0
    jaw_ratio: 0.5
    min_jaw: 4.0
    max_jaw: 40.0
    angle_jitter: 8.0
    end_margin: 0.12
    round_ratio: 1.6
    max_opening: 200.0

filter:
  boundary: hull        # the anchor's convex-hull T~; "contour" is an opt-in variant
  keep_negatives: true
  min_positive: 1

split:
  base_fraction: 0.7
  match_threshold: 0.6
  model: null

shard:
  out_dir: shards
  max_rows: 10000
  max_bytes: 300000000
  row_group_rows: 64
  license: cc-by-4.0

report:
  metrics: metrics.json
  timings: timings.json
