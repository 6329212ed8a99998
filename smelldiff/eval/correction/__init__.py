"""The geometry study of source correction and the methods it compares (the paper's analysis,
whole-map matching): research that the source_correction and source_inference suites report. The
deployable gate and estimator are in :mod:`smelldiff.correction`."""
