"""generated/ is what derive/ emits, in the fast tier: `make derive` writes
generated/provenance.json last, the sha256 of every derive/ source and of every file it
emitted (derive.record.provenance); both must be those of derive/ and generated/ as they
are. The slow tests/test_generated.py regenerates generated/ byte for byte, provenance.json
with it, so the hashes recorded are those of a derivation that was run."""
import json
import shutil

from derive import record

GENERATED = record.PATH.parent


def changed(recorded: dict, now: dict) -> list[str]:
    """The sources and files whose hash (or sympy, its version) differs between two
    provenance records, and those only one of them names."""
    out = [] if recorded["sympy"] == now["sympy"] else ["sympy"]
    for part in ("derive", "generated"):
        names = sorted(set(recorded[part]) | set(now[part]))
        out += [name for name in names if recorded[part].get(name) != now[part].get(name)]
    return out


def test_generated_is_what_derive_emits_from_its_sources_as_they_are():
    """If this fails, run `make derive` and commit generated/ (a change to derive/, a
    comment too, needs a new derivation; a file of generated/ edited by hand is refused)."""
    recorded = json.loads(record.PROVENANCE_PATH.read_text())
    assert changed(recorded, json.loads(record.provenance(GENERATED))) == []


def test_each_emitted_file_is_held_to_its_hash(tmp_path):
    """A byte changed in any emitted file (crw_model.[ch] and crw_sensitivity.[ch] among
    them) is named by the comparison, that file alone."""
    recorded = json.loads(record.PROVENANCE_PATH.read_text())
    for name in record.EMITTED:
        copy = tmp_path / name
        shutil.copytree(GENERATED, copy)
        target = copy / name
        target.write_bytes(target.read_bytes() + b" ")
        assert changed(recorded, json.loads(record.provenance(copy))) == [name]
