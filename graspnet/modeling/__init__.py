"""One file per grasp-net architecture, each a torch module and its ``from_spec(spec)``; the registry
that names them is :data:`graspnet.build.ARCHS`."""
