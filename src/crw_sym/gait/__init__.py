"""Gaits as fixed points of the return map and what follows from them: Floquet
multipliers, continuation, Arnold tongues, basins, hysteresis, Lyapunov exponents and
the exact sensitivities in the parameters; one procedure run as plain data.
"""
