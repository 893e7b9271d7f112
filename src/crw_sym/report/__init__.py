"""docs/results.md written from the stores and the design answers (crw report).
"""
