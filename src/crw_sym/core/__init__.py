"""The walker and one run of it: the parameters (Table 1), the one face to the compiled
kernel, simulate() and its Run, Section 4.1's descriptors and a run's efficiency.
"""
