"""Evaluation suites: each writes its tables and figures under ``results/<suite>/``."""
