"""The paper's procedures A and B and the prototype run over their grids into stores,
the summaries of what a sweep shows, and the model series of Figs 1-5.
"""
