"""Grasp-net speed: inference images/s for each net and training seconds per step, on this CPU (and on a
GPU when one is present).

    OMP_NUM_THREADS=1 .venv/bin/python bench/bench_grasp_nets.py [--threads 1] [--repeats 20] [--forms-only]

Nets, at the input each is used with: the project's net (GR-ConvNet topology, 16 channels, 96 px, RGB +
target mask + part map: ``models/graspnet/``), GR-ConvNet 16 channels at 224 px RGB-D (the Cornell release's shape),
GR-ConvNet 32 channels at 224 px, and GG-CNN at 300 px depth. Weights are random (speed does not depend
on them). One training step = forward + backward + Adam on a batch, with the project's loss. All nets run
one after another in this one process, so their ratios are comparable; absolute figures move with the
machine's load. First, the training step of the project's net two ways, alternating: through ``forward``
(conv6 and the four heads composed into one convolution, what ``train-grasp`` runs) and layer by layer.
"""

from __future__ import annotations

import argparse
import time

import torch

from graspnet.netspec import NetSpec

NETS = {
    "graspnet (grconvnet3 c16, 96 px, rgb+mask+parts)": NetSpec(inputs=("rgb", "mask", "parts")),
    "grconvnet3 c16, 224 px, rgb-d": NetSpec(inputs=("depth", "rgb"), channel_size=16, input_size=224),
    "grconvnet3 c32, 224 px, rgb-d": NetSpec(inputs=("depth", "rgb"), channel_size=32, input_size=224),
    "ggcnn, 300 px, depth": NetSpec(arch="ggcnn", inputs=("depth",), input_size=300),
}


def _time(fn, repeats: int, sync=lambda: None) -> float:
    fn()  # warm-up
    sync()
    t0 = time.perf_counter()
    for _ in range(repeats):
        fn()
    sync()
    return (time.perf_counter() - t0) / repeats


def bench(device: str, repeats: int, batch: int, train_batch: int) -> None:
    from graspnet.train import grasp_loss

    sync = torch.cuda.synchronize if device == "cuda" else (lambda: None)
    for name, spec in NETS.items():
        # NCHW, and channels-last: the layout train-grasp trains in and the grasp stage's predictor runs in
        for layout, fmt in (("nchw", torch.contiguous_format), ("channels-last", torch.channels_last)):
            torch.manual_seed(0)
            net = spec.build().to(device, memory_format=fmt).eval()
            x = torch.randn(batch, spec.in_channels, spec.input_size, spec.input_size, device=device)
            x = x.contiguous(memory_format=fmt)
            with torch.inference_mode():
                per_batch = _time(lambda: net(x), repeats, sync)
            net.train()
            opt = torch.optim.Adam(net.parameters(), 1e-3)
            xt = torch.randn(train_batch, spec.in_channels, spec.input_size, spec.input_size, device=device)
            xt = xt.contiguous(memory_format=fmt)
            target = torch.zeros(train_batch, 5, spec.input_size, spec.input_size, device=device)
            target[:, 0, 40:50, 40:50] = 1.0
            target[:, 4, 30:60, 30:60] = 1.0

            def step():
                loss, _ = grasp_loss(net(xt), target)
                opt.zero_grad(set_to_none=True)
                loss.backward()
                opt.step()

            per_step = _time(step, max(2, repeats // 4), sync)
            print(f"{device:4s} {name:48s} {layout:13s} inference {batch / per_batch:8.1f} images/s (batch {batch})   "
                  f"train {per_step:7.3f} s/step (batch {train_batch})")


def bench_training_forms(rounds: int, steps: int, batch: int) -> None:
    """The project's net trained through ``forward`` (conv6 and the heads as one composed convolution) and
    through ``forward_layers`` (layer by layer), alternating in rounds so both see the same load."""
    import statistics

    from graspnet.train import grasp_loss

    spec = NETS["graspnet (grconvnet3 c16, 96 px, rgb+mask+parts)"]
    torch.manual_seed(0)
    net = spec.build().to(memory_format=torch.channels_last).train()
    opt = torch.optim.Adam(net.parameters(), 1e-3)
    x = torch.randn(batch, spec.in_channels, spec.input_size, spec.input_size).contiguous(memory_format=torch.channels_last)
    target = torch.zeros(batch, 5, spec.input_size, spec.input_size)
    target[:, 0, 40:50, 40:50] = 1.0
    target[:, 4, 30:60, 30:60] = 1.0

    def step(forward):
        loss, _ = grasp_loss(forward(x), target)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()

    forms = {"composed heads (forward)": net.forward, "layer by layer (forward_layers)": net.forward_layers}
    times: dict[str, list[float]] = {k: [] for k in forms}
    for name, fwd in forms.items():
        step(fwd)  # warm-up
    for _ in range(rounds):
        for name, fwd in forms.items():
            times[name].append(_time(lambda: step(fwd), steps))
    base = statistics.median(times["layer by layer (forward_layers)"])
    for name, ts in times.items():
        m = statistics.median(ts)
        print(f"cpu  train step, {name:34s} {m:7.3f} s/step (median of {rounds} rounds of {steps}, batch {batch})  "
              f"{base / m:5.2f}x of layer by layer")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--repeats", type=int, default=20)
    p.add_argument("--batch", type=int, default=8, help="inference batch")
    p.add_argument("--train-batch", type=int, default=32)
    p.add_argument("--forms-only", action="store_true",
                   help="only the training-step comparison of the composed heads and the layers")
    p.add_argument("--rounds", type=int, default=6, help="alternating rounds of that comparison")
    args = p.parse_args()
    torch.set_num_threads(args.threads)
    print(f"torch {torch.__version__}, {args.threads} CPU thread(s)")
    bench_training_forms(args.rounds, max(2, args.repeats // 4), args.train_batch)
    if args.forms_only:
        return
    bench("cpu", args.repeats, args.batch, args.train_batch)
    if torch.cuda.is_available():
        print(f"GPU: {torch.cuda.get_device_name(0)}")
        bench("cuda", args.repeats * 5, args.batch * 8, args.train_batch)
    else:
        print("cuda -: no GPU on this machine (run the same command where one is to get the GPU line)")


if __name__ == "__main__":
    main()
