"""Selective source correction as deployed: the peak-local gate, forward matching and the fitted model."""
