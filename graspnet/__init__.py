"""The grasp networks: a model library the grasp stage, the evaluation and training use.

It imports neither ``pipeline`` nor ``stages`` (only ``domain``), so a net can be built, loaded, run and
trained without the pipeline. Which file holds what:

- ``build.py``: :data:`~graspnet.build.ARCHS`, the one registry of architectures (name -> module and
  grasp-stage backend); a new architecture is a file under ``modeling/`` plus one line there;
- ``modeling/``: one file per architecture, each with its torch module and ``from_spec(spec)``:
  ``grconvnet.py`` (GR-ConvNet, ``grconvnet3``), ``ggcnn.py`` (GG-CNN, ``ggcnn``);
- ``netspec.py``: :class:`~graspnet.netspec.NetSpec`, what a set of weights needs besides its tensors
  (architecture, input channels, sizes, conventions), and the input preprocessing (``net_input``,
  ``part_map``);
- ``weights.py``: safetensors loading (``load_net``), conversion of released checkpoints
  (``convert_weights``) and the restricted unpickler that admits only the GR-ConvNet release's globals;
- ``header.py``: the safetensors header: the metadata keys the project writes (the NetSpec, the LVIS
  categories a net trained on: ``train_categories``), one byte layout for the same tensors and
  metadata, and a metadata rewrite that leaves every tensor's bytes alone;
- ``geometry.py``: the crop around a target and the mapping of rectangles between image and net input;
- ``decode.py``: grasp maps <-> rectangles (the training-target encoder and the decoder);
- ``predict.py``: running a net on targets of an image (``NetPredictor``, ``Target``, ``JawRule``);
- ``train.py``: the net side of training: one augmented example, the loss, writing the weights. The
  training run itself (teacher labels, validation, checkpoints; ``python -m pipeline train-grasp``) needs
  the grasp stage's teacher and metric and stays in ``stages/grasp/train.py``.
"""
