"""The foundation every layer shares: argument checks, atomic output files, progress on
stderr, and the executors that run batches of work (local processes or a dask cluster).
Nothing here knows the walker.
"""
