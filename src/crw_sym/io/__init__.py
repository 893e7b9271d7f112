"""What is kept on disk: the sweeps' SQLite stores, saved results, CSV export and the
JSON form of results.
"""
