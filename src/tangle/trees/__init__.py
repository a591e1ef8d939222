"""Branched-tree growth ensembles."""
