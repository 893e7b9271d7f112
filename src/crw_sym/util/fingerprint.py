"""The fingerprint of code: what a module computes, by its import name, wherever its file
lives. Comments, docstrings and layout are left out, so that a change of wording alone
does not make saved answers or drawn figures stale; every other token counts."""
import hashlib
import importlib.util
import io
import tokenize
from collections.abc import Iterable
from pathlib import Path

_SKIPPED = (tokenize.COMMENT, tokenize.NL, tokenize.INDENT, tokenize.DEDENT,
            tokenize.ENCODING, tokenize.ENDMARKER)


def code_tokens(source: bytes) -> list[str]:
    """The tokens of ``source`` that decide what it computes: a string that stands alone
    as a statement (a docstring) is dropped with the comments and the layout tokens; an
    indentation change is kept as its depth."""
    out, depth, line_start = [], 0, True
    tokens = list(tokenize.tokenize(io.BytesIO(source).readline))
    for k, tok in enumerate(tokens):
        if tok.type == tokenize.INDENT:
            depth += 1
        elif tok.type == tokenize.DEDENT:
            depth -= 1
        if tok.type in _SKIPPED:
            continue
        if tok.type == tokenize.NEWLINE:
            line_start = True
            out.append("\n")
            continue
        if line_start and tok.type == tokenize.STRING and \
                tokens[k + 1].type in (tokenize.NEWLINE, tokenize.ENDMARKER):
            continue                    # a docstring: the statement is a bare string
        if line_start:
            out.append(f"{depth}:")
        line_start = False
        out.append(tok.string)
    return out


def module_code(name: str) -> bytes:
    """The code tokens of the module imported as ``name`` (a dotted name)."""
    spec = importlib.util.find_spec(name)
    if spec is None or spec.origin is None:
        raise ModuleNotFoundError(f"no module {name!r}")
    return " ".join(code_tokens(Path(spec.origin).read_bytes())).encode()


def code_digest(names: Iterable[str], *prefix: str) -> str:
    """A sha256 (hex) of ``prefix`` and of the code of the modules ``names``, in order."""
    h = hashlib.sha256(" ".join(prefix).encode())
    for name in names:
        h.update(name.encode())
        h.update(module_code(name))
    return h.hexdigest()
