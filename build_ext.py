"""cffi (out-of-line API mode): the generated model, DOP853 and the hybrid driver
compiled into the extension module crw_sym._kernel.  Run by `pip install .`
through setup.py's cffi_modules."""
import hashlib
from pathlib import Path

from cffi import FFI

ROOT = Path(__file__).resolve().parent
C_DIR = ROOT / "src" / "crw_sym" / "_c"
GENERATED = ROOT / "generated"


def declarations(header):
    """A header's declarations for cffi's cdef: the include guard and includes dropped,
    nothing re-typed."""
    keep = [line for line in header.read_text().splitlines()
            if not line.startswith(("#ifndef", "#endif", "#include")) and not line.endswith("_H")]
    return "\n".join(keep)


SOURCES = (GENERATED / "crw_model.c", C_DIR / "root.c", C_DIR / "dop853.c", C_DIR / "taylor.c",
           C_DIR / "taylor_var.c", C_DIR / "saltation.c", C_DIR / "bernstein.c", C_DIR / "plant.c",
           C_DIR / "stepper.c",
           C_DIR / "events.c", C_DIR / "tally.c", C_DIR / "hybrid.c",
           GENERATED / "crw_sensitivity.c", C_DIR / "augment.c")
#: The headers between the kernel and Python, in cffi's cdef.
PUBLIC = (GENERATED / "crw_model.h", C_DIR / "mode.h", C_DIR / "status.h", C_DIR / "hybrid.h",
          GENERATED / "crw_sensitivity.h", C_DIR / "sensitivity.h")
HASHED = sorted([GENERATED / "expressions.json", *GENERATED.glob("*.[ch]"), *C_DIR.glob("*.[ch]")])


def code_version():
    """sha256 over generated/ and the hand-written C: what the kernel computes."""
    h = hashlib.sha256()
    for path in HASHED:
        h.update(path.relative_to(ROOT).as_posix().encode() + b"\0" + path.read_bytes())
    return h.hexdigest()[:16]


#: Flags for each of setuptools' compiler types; setup.py's build_ext applies the one in use.
#: gcc and clang: errno is never read; nothing relies on signed overflow wrapping, and Python's
#: own -fwrapv costs the Taylor recurrences 10% (benchmarks/bench_kernel.py, W); the kernel's
#: functions are hidden (the module exports PyInit__kernel only), so that in the -fPIC build a
#: call from one to another is direct and may be inlined, not bound through the PLT for a
#: symbol another library could interpose (W 8% faster); the link-time optimisation inlines
#: across the files too, the generated model's functions into the events' and the stepper's
#: (W 3% faster, the same bits: no fast-math, and -std=c99 contracts no a*b+c); libm is a
#: library of its own. MSVC: its C runtime holds the maths, and /O2 is its full optimisation.
COMPILER_OPTIONS = {
    "unix": {"extra_compile_args": ["-O3", "-std=c99", "-fno-math-errno", "-fno-wrapv",
                                    "-fvisibility=hidden", "-flto"],
             "extra_link_args": ["-O3", "-flto"],
             "libraries": ["m"]},
    "msvc": {"extra_compile_args": ["/O2"], "extra_link_args": [], "libraries": []},
}
COMPILER_OPTIONS["mingw32"] = COMPILER_OPTIONS["cygwin"] = COMPILER_OPTIONS["unix"]  # gcc

CDEF = "\n".join([*(declarations(h) for h in PUBLIC), "const char *crw_code_version(void);"])

ffibuilder = FFI()
ffibuilder.cdef(CDEF)
ffibuilder.set_source(
    "crw_sym._kernel",
    "".join(f'#include "{h.name}"\n' for h in PUBLIC)
    + f'const char *crw_code_version(void) {{ return "{code_version()}"; }}\n',
    sources=[str(p.relative_to(ROOT)) for p in SOURCES],
    include_dirs=[str(GENERATED.relative_to(ROOT)), str(C_DIR.relative_to(ROOT))],
    # gcc's or clang's for `python build_ext.py`; under pip, setup.py's for the compiler in use.
    # cffi compiles against the limited API (py_limited_api), so the wheel is abi3.
    **COMPILER_OPTIONS["unix"],
)

if __name__ == "__main__":
    ffibuilder.compile(verbose=True)
