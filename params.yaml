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
  balance:              # template only: base scenes hold base categories only (sides: split.base_fraction's rule)
    enabled: true
    base_scenes: 0.7    # share of scenes drawn from base categories only
  prompt:               # LLM backends (openai, transformers): prompts/llm/<version>/
    version: scene-v1
    few_shot: 2         # example turns (template scenes from the catalog) per request
    repair: true        # one repair turn for a refused reply, then a reject keeping the raw reply
  openai:               # any OpenAI-compatible chat-completions server (stages/scenes/openai_chat.py)
    base_url: http://127.0.0.1:8000/v1
    model: ""           # the served model's name; required by this backend
    api_key_env: OPENAI_API_KEY # the variable holding the key (never written anywhere); null = no key
    structured: json_schema # json_schema | llamacpp | vllm | vllm-guided | ollama | none
    temperature: 0.8
    top_p: null
    max_tokens: 1024
    send_seed: true     # a per-sample seed, where the server takes one
    timeout_s: 120.0
    retries: 6          # 429 / 5xx / timeouts / connection errors: backoff with full jitter
    backoff_s: 1.0
    max_backoff_s: 60.0
    concurrency: 8      # requests in flight
  transformers:         # a local causal LM (stages/scenes/hf_chat.py)
    model: null         # local folder
    gguf_file: null     # a GGUF file inside it
    device: auto        # cuda when present, else cpu
    dtype: auto         # bfloat16 on cuda, float32 on cpu
    batch_size: 8
    max_new_tokens: 768
    temperature: 0.8
    top_p: 0.95
    constrained: true   # xgrammar: decoding follows schemas/scene_reply.schema.json

dedup:                  # keep-first: stages/dedup.py states the rule and its cost
  threshold: 0.85       # drop a scene whose BERTScore F1 against an earlier KEPT one is above this
  model: null           # local encoder path; null = packaged all-MiniLM-L6-v2
  num_layers: 6
  idf: false
  baseline_path: null   # bert_score baseline file: rescale scores when given
  candidates: 16        # exact BERTScore on at most the 16 earlier scenes nearest by sentence embedding
  gate: 0.75            # ... among those at pooled cosine >= gate (-1 and candidates 0: all pairs, O(N^2))
  overlap: 0.55         # ... and wordpiece overlap (Dice) >= overlap (0: off; with gate -1, candidates 0: all pairs)
  joint: 1.47           # ... and wordpiece overlap + pooled cosine >= joint (0: off; all pairs also needs it off)
  block: 1024           # scenes per encode / retrieve task (the tasks the executor spreads)
  cluster_scenes: 2048  # scenes per k-means cluster; the exact scores are computed cluster by cluster
  sample_scenes: 32768  # the k-means runs on the first this many scenes
  batch_size: 64        # sentences of one token length per encoder pass
  device: auto          # the encoder's device: auto (cuda when there is one) | cpu | cuda[:N]

render:
  backend: procedural   # procedural | diffusers (text-to-image: no masks, ground needs a segmenter backend)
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
  diffusers:              # backend diffusers (stages/render/diffusion.py)
    model: null           # local pipeline folder (model_index.json) or hub id: stabilityai/stable-diffusion-2-1 (anchor), stabilityai/sd-turbo, stabilityai/sdxl-turbo
    revision: null        # hub branch/tag/commit (hub ids only); the commit that loaded is recorded per sample
    variant: null         # weight variant, e.g. fp16
    device: auto          # cuda when present, else cpu
    dtype: auto           # float16 on cuda, float32 on cpu
    batch_size: 4         # prompts per call, padded to this size: an id's image is the same in any batch (but depends on batch_size)
    steps: 25             # turbo models: 1-4
    guidance_scale: 7.5   # turbo models: 0.0
    negative_prompt: null
    scheduler: null       # a diffusers scheduler class (EulerDiscreteScheduler, ...) built from the model's config; null = the model's own
    native_width: null    # generation size; null = model default (SD 2.1 768, SD-Turbo 512, SDXL 1024; sdxl-turbo is trained at 512)
    native_height: null
  depth_model:            # depth estimated from the image by a transformers model (stages/render/depth_model.py)
    model: null           # null = the backend's own depth (procedural geometry; none for diffusers); e.g. depth-anything/Depth-Anything-V2-Small-hf
    revision: null
    device: auto
    dtype: auto           # float16 on cuda, float32 on cpu
    batch_size: 8         # images per forward pass, padded to this size
    output: disparity     # disparity (larger = nearer: Depth Anything, DPT/MiDaS) | depth (larger = farther)
    low_percentile: 2.0   # per image: p2 -> 0, p98 -> 1, clipped
    high_percentile: 98.0
    near_mm: 600.0        # mm = near_mm + (1 - nearness) * (far_mm - near_mm); 0 = no depth
    far_mm: 700.0         # the procedural camera's support surface

ground:
  backend: renderer     # renderer (the procedural ground truth) | owlv2-sam | grounding-dino-sam
  min_object_area: 64
  min_part_area: 24
  device: auto          # segmenter backends: auto (cuda when present) | cpu | cuda[:N]
  dtype: auto           # segmenter backends: auto (bfloat16 on cuda, float32 on cpu) | float32 | bfloat16 | float16
  query: phrase         # the detector is asked for each object's phrase ("steel spoon") or its name ("spoon")
  rules:                # segmenter backends only (stages/ground/assign.py); the renderer's masks are exact
    same_region_iou: 0.7  # two boxes with IoU above this are one region, for one object at most
    max_mask_iou: 0.5     # two object masks overlapping above this: the lower score is region_claimed
    max_border_share: 0.5 # mask_at_border above this share of the mask's boundary on the image's outermost rows/cols
    min_part_inside: 0.5  # part_outside_object below this share of the part mask inside its object (before clipping)
  owlv2:                # owlv2-sam's detector (stages/ground/detectors.py)
    model: google/owlv2-base-patch16-ensemble  # a local folder or a hub id
    box_threshold: 0.1  # an object takes a box scoring at least this for its phrase (else low_score)
    min_score: 0.01     # below this a box is no detection of the phrase (all below: object_not_found)
    top_k: 8            # candidate boxes kept per phrase, of distinct regions
    batch_size: 8       # images per forward
  grounding_dino:       # grounding-dino-sam's detector
    model: IDEA-Research/grounding-dino-tiny
    box_threshold: 0.35
    min_score: 0.05
    top_k: 8
    batch_size: 8
  sam:                  # object masks from the chosen box (stages/ground/sam.py)
    model: facebook/sam-vit-base
    batch_size: 4       # images per image-encoder forward
    mask_threshold: 0.0 # on SAM's mask logits
  clipseg:              # part masks (stages/ground/clipseg.py)
    model: CIDAS/clipseg-rd64-refined
    prompt: "the {part} of the {name}"  # fields {part}, {name}, {phrase} (the object's)
    threshold: 0.4      # on the sigmoid map
    part_mode: clipseg  # clipseg (map >= threshold, AND the object mask) | clipseg+sam (SAM point at the map's peak in the object)
    batch_size: 16      # (image, prompt) pairs per forward
  review:               # automatic review, every backend (stages/ground/review.py); each rule is a reject reason
    enabled: true
    min_image_std: 4.0  # blank_image: grey-level std below this ...
    max_uniform_share: 0.97 # ... or more than this share of pixels within uniform_tolerance of the median grey
    uniform_tolerance: 6
    min_found_share: 0.0 # objects_missing: grounding found less than this share of the named objects (0 = off)
    size_check: true    # implausible_size: a catalog object's mask long side outside
    min_length_ratio: 0.2 # [min_length_ratio x shortest, max_length_ratio x longest] catalog length (scaled to the image)
    max_length_ratio: 1.6
    clip_model: null    # low_clip_score: a local CLIP folder; the image-description cosine must reach min_clip_score
    min_clip_score: 0.2
    device: auto

grasp:
  backend: grconvnet    # the project's own net (models/graspnet/); antipodal = the geometric teacher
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
  out_dir: shards
  max_rows: 10000
  max_bytes: 300000000
  row_group_rows: 64
  license: cc-by-4.0

evaluate:               # base-to-new grasp success, target given (python -m pipeline eval-grasps)
  shards: shards        # = shard.out_dir
  weights: [models/graspnet/graspnet.safetensors]
  baselines: true       # also min_area_rect, antipodal, the labeller (antipodal + T~ + cleaning) and the ceiling
  teacher_per_part: [16, 6]  # teacher densities (antipodal candidates per part), the first the headline
  max_images: 2000      # per split (the first in shard order); null = all. Bounds the stage's time at scale
  min_category_objects: 30  # per-category figures only for categories with this many objects

report:
  metrics: metrics.json  # every figure (dvc.yaml: an output; read by people and the plots)
  summary: summary.json  # the headline figures: dvc metrics show / diff, dvc exp show
  timings: timings.json  # wall times of the last run of each stage (no DVC output: they vary run to run)
  plots_dir: report     # PNG plots + a CSV of the plotted values each (dvc plots show), and preview.png
  preview: 16           # samples of the shards (shard.out_dir) in report/preview.png; 0 = no preview
  preview_seed: 0       # which samples: drawn with this seed from the sorted ids
  top_n: 20             # names per vocabulary bar chart (object_names, part_names); at most 25

train_grasp:            # python -m pipeline train-grasp; the shipped net: models/graspnet/train-data.yaml
  shards: shards
  out: data/train_grasp/graspnet.safetensors
  work_dir: data/train_grasp
  steps: 1800
  epoch_steps: 100
  batch_size: 32
  lr: 0.001
  seed: 0
  threads: 2
  val_fraction: 0.1
  part_targets: 0.5

executor:               # where chunks are computed (pipeline/executors.py); the bytes written never depend on it
  backend: local        # local: worker processes on this machine | ray: a Ray instance or cluster
  workers: 0            # local: worker processes, 0 = every core; 1 = in the stage's own process. ray: CPUs of a local start
  ray:
    address: null       # null: start Ray on this machine; "auto": join the cluster this node belongs to
    num_cpus: 1.0       # per task / actor
    num_gpus: 0.0       # per model actor (grasp net, segmenters, text-to-image, LLM); 0.5 = two actors a GPU
    actors_per_node: 0  # model actors per node; 0 = as many as its GPUs / num_gpus (or CPUs / num_cpus) allow
    max_in_flight: 0    # chunks queued per actor (0 = 2) or for all tasks (0 = 2 per CPU)
    object_store_mb: null # local start only: Ray's object store (null = Ray's default)
    include_dashboard: false
  stages: {}            # per-stage overrides, e.g. {ground: {num_gpus: 1}, render: {workers: 1}}
