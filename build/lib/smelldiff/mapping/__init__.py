"""Gas zones and source estimators on SweepMaps."""
