"""A sweep's store as one table in memory: the rows and columns of its CSV
(crw_sym.io.export), as a pandas DataFrame or a numpy structured array.

Real columns are float64 (NaN where missing), text columns str. An integer column
is int64, except the step's k and n_tc, which a run without recorded steps leaves
missing: float64 with NaN in the array, pandas' nullable Int64 in the DataFrame.
"""
import numpy as np

from ..core import quantities
from ..util import checks
from .export import table

#: Integer columns that a run failed during the transient leaves empty.
STEP_INTEGERS = ("k", "n_tc")


def _dtype(name):
    kind = quantities.kind(name)
    if kind == "text":
        return object
    return np.int64 if kind == "integer" and name not in STEP_INTEGERS else np.float64


def read_sweep(path, as_frame: bool = True):
    """The store of a sweep (``crw sweep``'s NAME.sqlite) as a table, one row per recorded
    step, the columns of its CSV.

    Parameters
    ----------
    path : path-like
        The store, opened read-only.
    as_frame : bool
        A pandas DataFrame (needs the optional extra: pip install 'crw-sym[pandas]');
        False, a numpy structured array (numpy only).

    Returns
    -------
    pandas.DataFrame or numpy.ndarray
        The columns' units are those of crw_sym.core.quantities (and the CSV's sidecar).

    Raises
    ------
    crw_sym.io.store.StoreError
        No store at ``path``.
    ImportError
        ``as_frame`` without pandas installed.
    """
    if checks.flag("as_frame", as_frame):
        try:
            import pandas
        except ImportError:
            raise ImportError("read_sweep(as_frame=True) needs pandas: pip install "
                              "'crw-sym[pandas]', or pass as_frame=False for a numpy "
                              "structured array") from None
    from .store import Store
    with Store(path) as store:
        header, rows = table(store)
    dtype = [(name, _dtype(name)) for name in header]
    array = np.array([tuple(np.nan if v is None else v for v in row) for row in rows],
                     dtype=dtype)
    if not as_frame:
        return array
    frame = pandas.DataFrame(array)
    return frame.astype({name: "Int64" for name in STEP_INTEGERS})
