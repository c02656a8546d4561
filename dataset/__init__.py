"""The dataset a run writes, as readers see it: the shard layout and its version check
(:mod:`dataset.shards`), the exports to training repositories' layouts (:mod:`dataset.export`) and the
preview sheet (:mod:`dataset.preview`).
"""
