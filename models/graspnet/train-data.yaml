# Params of the grasp net's training data and training (make train-grasp): the default params.yaml with
# another seed (so no training image is an image of the default run), 2,000 scenes, the antipodal
# backend in the grasp stage (the net's labels are not used: training recomputes the teacher from the
# true masks), outputs under data/train/, and the train_grasp section that wrote models/graspnet/.
seed: 7
chunk_size: 64          # samples per chunk file; a rerun skips finished chunks

scenes:
  backend: template     # offline: catalog + templates in prompts/
  num_scenes: 2000
  min_objects: 2
  max_objects: 5
  extra_part_instruction: 0.5
  balance:              # template only: base scenes hold base categories only (sides: split.base_fraction's rule)
    enabled: true
    base_scenes: 0.7    # share of scenes drawn from base categories only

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
  depth:                  # procedural only: uint16-mm depth PNG per sample (stages/render/depth.py)
    enabled: true
    camera_distance_mm: 700.0 # top-down pinhole camera to the surface, at the image centre
    mm_per_px: 1.2        # pixel size on the surface at 416 px (scaled by 416 / min(H, W))
    tilt_deg: 3.0         # surface tilt: random angle in [0, tilt_deg], random direction
    noise_mm: 0.5         # std of the per-pixel Gaussian noise
    thickness_ratio: 0.5  # part thickness = ratio * part width, clipped to [min, max]
    min_thickness_mm: 2.0
    max_thickness_mm: 60.0
    handle_lift_mm: 8.0   # handle-like parts (handle, grip, strap, loop, knob, ...) sit this much higher

ground:
  backend: renderer     # the procedural renderer's ground truth, as segmenter records
  min_object_area: 64
  min_part_area: 24

grasp:
  backend: antipodal    # training recomputes the teacher from the true masks; the stage's labels are unused
  net:                  # grconvnet / ggcnn backends
    weights: models/graspnet/graspnet.safetensors
    per_part: 6         # candidates per part: best quality peaks inside the part
    min_distance: 2     # between two grasps of a part (suppression window), net-input pixels
    sigma_q: 1.0
    average_sigma: 2.0  # angle and width averaged around the peak (quality-weighted), net-input pixels
    jaw_ratio: 0.5      # jaw size h = clip(jaw_ratio * w, min_jaw, max_jaw), as the antipodal teacher
    min_jaw: 4.0
    max_jaw: 40.0
    batch_size: 32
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
  clean: true           # after T~ > 0: ownership + jaw-collision checks (false = T~ alone, the anchor's filter)
  jaw_thickness: 4.0    # px (stored image): depth of each jaw footprint along the closing direction
  max_jaw_overlap: 0.05 # share of a jaw footprint's area allowed on an object mask (rasterisation slack)

split:
  base_fraction: 0.7    # of the catalog's categories, by LVIS v1 train image count, are base (domain/catalog/sides.py)
  match_threshold: 0.6
  model: null

shard:
  out_dir: data/train/shards
  max_rows: 10000
  max_bytes: 300000000
  row_group_rows: 64
  license: cc-by-4.0

evaluate:               # base-to-new grasp success, target given (python -m pipeline eval-grasps)
  shards: data/train/shards  # = shard.out_dir
  weights: [models/graspnet/graspnet.safetensors]
  baselines: true       # also min_area_rect, antipodal, the labeller (antipodal + T~ + cleaning) and the ceiling
  teacher_per_part: [16, 6]  # teacher densities (antipodal candidates per part), the first the headline
  min_category_objects: 30  # per-category figures only for categories with this many objects

report:
  metrics: data/train/metrics.json
  summary: data/train/summary.json
  timings: data/train/timings.json
  plots_dir: data/train/report

train_grasp:            # python -m pipeline --params models/graspnet/train-data.yaml train-grasp
  shards: data/train/shards
  out: models/graspnet/graspnet.safetensors
  work_dir: data/train_grasp
  steps: 1800
  epoch_steps: 200
  batch_size: 32
  lr: 0.001
  seed: 0
  threads: 2
  val_fraction: 0.1
  part_targets: 0.5
