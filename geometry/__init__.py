"""Asymmetric involute helical gear geometry: rack generation, profiles, solids, contact ratios."""
