"""Selective source correction: the geometry study, its analysis, the peak-local gate and forward matching."""
