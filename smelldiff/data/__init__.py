"""Procedural expert data set: layouts, A* expert trajectories (``expert``), generation's command
(``generate``) and the sharded store with its manifest (``store``). Training reads it through
:mod:`smelldiff.diffusion.datamodule`."""
