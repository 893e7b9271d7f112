"""The fingerprints of code (util.fingerprint): a change of wording leaves them, a change of
code moves them, and they follow a module by its import name."""
from crw_sym.util.fingerprint import code_digest, code_tokens

CODE = b'''"""A module."""
import math


def f(x):
    """Its docstring."""
    # a comment
    return math.sqrt(x)   # why
'''


def test_docstrings_comments_and_blank_lines_leave_the_code_as_it_is():
    reworded = CODE.replace(b"Its docstring.", b"Another\n    docstring.").replace(
        b"# a comment", b"# another comment\n\n")
    assert code_tokens(reworded) == code_tokens(CODE)


def test_every_change_of_code_moves_the_tokens():
    for old, new in ((b"sqrt", b"exp"), (b"return", b"x = 1\n    return"),
                     (b"import math", b"import cmath as math"),
                     (b"    return math.sqrt(x)   # why", b"\nz = 2\nreturn math.sqrt(x)")):
        assert code_tokens(CODE.replace(old, new)) != code_tokens(CODE), new


def test_a_string_that_is_a_value_is_code():
    assert code_tokens(b'x = "a"\n') != code_tokens(b'x = "b"\n')
    assert code_tokens(b'f(\n    "a")\n') != code_tokens(b'f(\n    "b")\n')


def test_a_digest_names_its_modules_and_prefix():
    one = code_digest(["crw_sym.core.params"], "v1")
    assert one == code_digest(["crw_sym.core.params"], "v1")
    assert one != code_digest(["crw_sym.core.params"], "v2")
    assert one != code_digest(["crw_sym.core.params", "crw_sym.core.simulate"], "v1")
