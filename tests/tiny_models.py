"""Tiny models with random weights, built from small configs and saved as local folders, so every model
backend runs through its real ``from_pretrained`` path offline (DESIGN.md section 6): a Stable Diffusion
pipeline, a DPT depth model, OWLv2 / Grounding DINO / SAM / CLIPSeg, CLIP, and a chat LM.

The tests build them in temporary folders; ``python tests/tiny_models.py DIR`` writes them all to DIR
and prints the params that switch the whole DAG to them (tests/pipeline/test_dag_models.py runs that through
``dvc repro``).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

# printable ASCII, each also as a word end, two merges, then bos/eos last (DESIGN.md section 6)
CHARS = [chr(i) for i in range(33, 127)]
VOCAB = CHARS + [c + "</w>" for c in CHARS] + ["an", "and</w>", "<|startoftext|>", "<|endoftext|>"]
MERGES = "#version: 0.2\na n\nan d</w>\n"


def build_tiny_sd(folder: Path, seed: int = 0) -> Path:
    """A random StableDiffusionPipeline (32 px native, 4-channel latents at 16 px) saved to ``folder``."""
    import torch
    from diffusers import AutoencoderKL, DDIMScheduler, StableDiffusionPipeline, UNet2DConditionModel
    from transformers import CLIPTextConfig, CLIPTextModel, CLIPTokenizer

    folder.mkdir(parents=True, exist_ok=True)
    (folder / "vocab.json").write_text(json.dumps({t: i for i, t in enumerate(VOCAB)}))
    (folder / "merges.txt").write_text(MERGES)
    tok = CLIPTokenizer(str(folder / "vocab.json"), str(folder / "merges.txt"), model_max_length=77)
    torch.manual_seed(seed)
    unet = UNet2DConditionModel(
        block_out_channels=(32, 64), layers_per_block=1, sample_size=16, in_channels=4, out_channels=4,
        down_block_types=("DownBlock2D", "CrossAttnDownBlock2D"), up_block_types=("CrossAttnUpBlock2D", "UpBlock2D"),
        cross_attention_dim=32, attention_head_dim=4)
    vae = AutoencoderKL(block_out_channels=(32, 64), in_channels=3, out_channels=3, latent_channels=4, sample_size=32,
                        down_block_types=("DownEncoderBlock2D",) * 2, up_block_types=("UpDecoderBlock2D",) * 2)
    text = CLIPTextModel(CLIPTextConfig(
        vocab_size=len(VOCAB), hidden_size=32, intermediate_size=37, num_hidden_layers=2, num_attention_heads=4,
        max_position_embeddings=77, bos_token_id=tok.bos_token_id, eos_token_id=tok.eos_token_id,
        pad_token_id=tok.pad_token_id))
    scheduler = DDIMScheduler(beta_start=0.00085, beta_end=0.012, beta_schedule="scaled_linear", clip_sample=False,
                              set_alpha_to_one=False, steps_offset=1)
    pipe = StableDiffusionPipeline(unet=unet, vae=vae, text_encoder=text, tokenizer=tok, scheduler=scheduler,
                                   safety_checker=None, feature_extractor=None, requires_safety_checker=False)
    pipe.save_pretrained(folder / "sd")
    return folder / "sd"


def build_tiny_dpt(folder: Path) -> Path:
    """A random DPT depth model (32 px input) and its processor, saved to ``folder``."""
    import torch
    from transformers import DPTConfig, DPTForDepthEstimation, DPTImageProcessorPil

    folder.mkdir(parents=True, exist_ok=True)
    torch.manual_seed(0)
    config = DPTConfig(hidden_size=32, num_hidden_layers=4, num_attention_heads=4, intermediate_size=37, image_size=32,
                       patch_size=8, neck_hidden_sizes=[16, 16, 32, 32], fusion_hidden_size=16,
                       backbone_out_indices=[0, 1, 2, 3], reassemble_factors=[4, 2, 1, 0.5])
    DPTForDepthEstimation(config).save_pretrained(folder)
    DPTImageProcessorPil(size={"height": 32, "width": 32}).save_pretrained(folder)
    return folder


def _clip_tokenizer(folder, max_length):
    """A byte-level CLIP tokenizer on printable ASCII, no merges; bos/eos last in the vocabulary (OWL
    takes the highest id in a query as its end token)."""
    from transformers import CLIPTokenizer

    chars = [chr(c) for c in range(33, 127)]  # bytes that the byte-level table maps to themselves
    tokens = chars + [c + "</w>" for c in chars] + ["<|startoftext|>", "<|endoftext|>"]
    (folder / "vocab.json").write_text(json.dumps({t: i for i, t in enumerate(tokens)}))
    (folder / "merges.txt").write_text("#version: 0.2\n")
    return CLIPTokenizer(str(folder / "vocab.json"), str(folder / "merges.txt"), model_max_length=max_length), len(tokens)


def _text(n, width, positions):
    return {"vocab_size": n, "hidden_size": width, "intermediate_size": 2 * width, "num_hidden_layers": 1,
            "num_attention_heads": 2, "max_position_embeddings": positions, "bos_token_id": n - 2, "eos_token_id": n - 1}


def _vision(image_size, patch_size, layers=1):
    return {"hidden_size": 32, "intermediate_size": 64, "num_hidden_layers": layers, "num_attention_heads": 2,
            "image_size": image_size, "patch_size": patch_size}


def build_ground_models(root: Path) -> dict[str, str]:
    """Folders of tiny OWLv2, Grounding DINO, SAM and CLIPSeg models (random weights, seed 0)."""
    from transformers import (BertTokenizer, CLIPSegConfig, CLIPSegForImageSegmentation, CLIPSegProcessor,
                              GroundingDinoConfig, GroundingDinoForObjectDetection, GroundingDinoProcessor,
                              Owlv2Config, Owlv2ForObjectDetection, Owlv2Processor, SamConfig, SamModel, SamProcessor)
    from transformers.models.grounding_dino.image_processing_pil_grounding_dino import GroundingDinoImageProcessorPil
    from transformers.models.owlv2.image_processing_pil_owlv2 import Owlv2ImageProcessorPil
    from transformers.models.sam.image_processing_pil_sam import SamImageProcessorPil
    from transformers.models.vit.image_processing_pil_vit import ViTImageProcessorPil

    out = {k: Path(root) / k for k in ("owlv2", "grounding_dino", "sam", "clipseg")}
    for f in out.values():
        f.mkdir(parents=True, exist_ok=True)
    import torch

    torch.manual_seed(0)

    tok, n = _clip_tokenizer(out["owlv2"], 16)
    # OWLv2's class head maps vision features to the text width: text hidden size = projection_dim
    owl = Owlv2ForObjectDetection(Owlv2Config(text_config=_text(n, 32, 16), vision_config=_vision(64, 16),
                                              projection_dim=32))
    with torch.no_grad():  # logits = cosine in [-1, 1] (random shift/scale layers saturate the sigmoid)
        for layer in (owl.class_head.logit_shift, owl.class_head.logit_scale):
            layer.weight.zero_()
    owl.save_pretrained(out["owlv2"])
    Owlv2Processor(image_processor=Owlv2ImageProcessorPil(size={"height": 64, "width": 64}),
                   tokenizer=tok).save_pretrained(out["owlv2"])

    words = ["[PAD]", "[UNK]", "[CLS]", "[SEP]", "[MASK]", "."] + [chr(c) for c in range(97, 123)] + \
        ["##" + chr(c) for c in range(97, 123)]  # any lowercase word, letter by letter
    (out["grounding_dino"] / "vocab.txt").write_text("\n".join(words) + "\n")
    # d_model is a multiple of 32 (GroupNorm groups); two decoder layers (the box heads are tied layer to layer)
    gd = GroundingDinoConfig(
        backbone_config={"model_type": "swin", "embed_dim": 8, "depths": [1, 1, 1, 1], "num_heads": [1, 1, 1, 1],
                         "window_size": 4, "image_size": 128, "out_indices": [2, 3, 4]},
        text_config={"model_type": "bert", "vocab_size": len(words), "hidden_size": 32, "num_hidden_layers": 1,
                     "num_attention_heads": 2, "intermediate_size": 32, "max_position_embeddings": 64},
        num_queries=20, encoder_layers=1, decoder_layers=2, d_model=32, encoder_ffn_dim=32, decoder_ffn_dim=32,
        encoder_attention_heads=2, decoder_attention_heads=2, encoder_n_points=2, decoder_n_points=2, max_text_len=48)
    GroundingDinoForObjectDetection(gd).save_pretrained(out["grounding_dino"])
    GroundingDinoProcessor(image_processor=GroundingDinoImageProcessorPil(size={"shortest_edge": 128, "longest_edge": 128}),
                           tokenizer=BertTokenizer(str(out["grounding_dino"] / "vocab.txt"))).save_pretrained(out["grounding_dino"])

    sam = SamConfig(vision_config={"hidden_size": 16, "output_channels": 16, "num_hidden_layers": 2,
                                   "num_attention_heads": 2, "image_size": 64, "patch_size": 8, "window_size": 4,
                                   "global_attn_indexes": [1], "num_pos_feats": 8, "mlp_dim": 32},
                    prompt_encoder_config={"hidden_size": 16, "image_size": 64, "patch_size": 8, "mask_input_channels": 4},
                    mask_decoder_config={"hidden_size": 16, "mlp_dim": 32, "num_attention_heads": 2,
                                         "iou_head_hidden_dim": 16})
    SamModel(sam).save_pretrained(out["sam"])
    SamProcessor(image_processor=SamImageProcessorPil(size={"longest_edge": 64},
                                                      pad_size={"height": 64, "width": 64})).save_pretrained(out["sam"])

    tok, n = _clip_tokenizer(out["clipseg"], 32)
    CLIPSegForImageSegmentation(CLIPSegConfig(text_config=_text(n, 32, 32), vision_config=_vision(32, 8, layers=3),
                                              projection_dim=16, extract_layers=[1, 2], reduce_dim=16,
                                              decoder_num_attention_heads=2, decoder_intermediate_size=32)
                                ).save_pretrained(out["clipseg"])
    CLIPSegProcessor(image_processor=ViTImageProcessorPil(size={"height": 32, "width": 32}),
                     tokenizer=tok).save_pretrained(out["clipseg"])
    return {k: str(v) for k, v in out.items()}


def build_tiny_clip(folder: Path) -> Path:
    """A random CLIP (32 px images) with its processor, saved to ``folder`` (the review's CLIP floor)."""
    import torch
    from transformers import CLIPConfig, CLIPImageProcessor, CLIPModel, CLIPProcessor

    folder.mkdir(parents=True, exist_ok=True)
    tok, n = _clip_tokenizer(folder, 77)
    torch.manual_seed(0)
    CLIPModel(CLIPConfig(text_config=_text(n, 32, 77), vision_config=_vision(32, 8, layers=2),
                         projection_dim=16)).save_pretrained(folder)
    CLIPProcessor(image_processor=CLIPImageProcessor(size={"shortest_edge": 32}, crop_size=32),
                  tokenizer=tok).save_pretrained(folder)
    return folder


# one token per printable character and newline, after the four special tokens (ids 0-3)
LM_CHARS = [chr(i) for i in range(32, 127)] + ["\n"]
# a chat template in the Jinja form `apply_chat_template` takes: each turn as "[role]" and its text
CHAT_TEMPLATE = ("{% for m in messages %}[{{ m['role'] }}]\n{{ m['content'] }}\n{% endfor %}"
                 "{% if add_generation_prompt %}[assistant]\n{% endif %}")


def build_tiny_chat_lm(folder: Path, chat_template: str | None = None, sample: bool = False) -> Path:
    """A random 2-layer LlamaForCausalLM (seed 0, 8,192 positions) and a character tokenizer (no merges:
    one token per character of :data:`LM_CHARS`; ``<pad>``, ``<s>``, ``</s>``, ``<unk>`` are ids 0-3),
    saved to ``folder``. ``chat_template`` is saved with the tokenizer when given (without one, a chat
    backend must build its own prompt); ``sample`` writes ``do_sample: true`` into the generation config,
    so a server that takes its defaults from there samples with the request's temperature and seed."""
    import torch
    from tokenizers import Tokenizer, decoders, models
    from transformers import GenerationConfig, LlamaConfig, LlamaForCausalLM, PreTrainedTokenizerFast

    folder.mkdir(parents=True, exist_ok=True)
    vocab = {t: i for i, t in enumerate(["<pad>", "<s>", "</s>", "<unk>", *LM_CHARS])}
    tok = Tokenizer(models.BPE(vocab=vocab, merges=[], unk_token="<unk>"))
    tok.decoder = decoders.Fuse()
    fast = PreTrainedTokenizerFast(tokenizer_object=tok, bos_token="<s>", eos_token="</s>", pad_token="<pad>",
                                   unk_token="<unk>")
    if chat_template is not None:
        fast.chat_template = chat_template
    fast.save_pretrained(folder)
    torch.manual_seed(0)
    cfg = LlamaConfig(vocab_size=len(vocab), hidden_size=32, intermediate_size=64, num_hidden_layers=2,
                      num_attention_heads=4, num_key_value_heads=2, max_position_embeddings=8192,
                      bos_token_id=1, eos_token_id=2, pad_token_id=0)
    LlamaForCausalLM(cfg).save_pretrained(folder)
    if sample:
        GenerationConfig(bos_token_id=1, eos_token_id=2, pad_token_id=0, do_sample=True).save_pretrained(folder)
    return folder


def dag_params(root: Path) -> dict:
    """Params sections that switch render, depth and ground to the tiny models under ``root``."""
    ground = build_ground_models(root / "ground")
    return {
        "render": {"backend": "diffusers", "width": 64, "height": 64,
                   "diffusers": {"model": str(build_tiny_sd(root / "sd")), "steps": 2, "batch_size": 2},
                   "depth_model": {"model": str(build_tiny_dpt(root / "dpt")), "batch_size": 2}},
        "ground": {"backend": "owlv2-sam", "min_object_area": 1, "min_part_area": 1,
                   "rules": {"max_mask_iou": 1.0, "max_border_share": 1.0, "min_part_inside": 0.0},
                   "owlv2": {"model": ground["owlv2"], "box_threshold": 0.0, "min_score": 0.0},
                   "sam": {"model": ground["sam"]},
                   "clipseg": {"model": ground["clipseg"], "threshold": 0.05},
                   "review": {"size_check": False, "clip_model": str(build_tiny_clip(root / "clip")),
                              "min_clip_score": -1.0}},
    }


if __name__ == "__main__":
    import yaml

    print(yaml.safe_dump(dag_params(Path(sys.argv[1]).resolve()), sort_keys=False))
