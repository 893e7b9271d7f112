"""crw-sym: the combined rimless wheel with an active wobbling mass.

The equations are derived in derive/ and emitted as C into generated/; this
package will hold the compiled hybrid stepper, the gait descriptors, the
sweeps and the figures built on them.
"""
__version__ = "0.1.0"
