"""Procedural expert data set and its Lightning DataModule."""
