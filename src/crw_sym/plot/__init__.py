"""Every figure and drawing: the paper's figures from the stores, the gait tools'
figures, the design figures, the walker drawn to scale and animated. Figures only draw.
"""
