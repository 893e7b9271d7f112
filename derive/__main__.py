"""`python -m derive [OUTDIR]`: derive everything and write generated/."""
import sys
import time
from pathlib import Path

from . import codegen, level_ground, pipeline, record, report, sensitivity


def write(outdir):
    """Derive, then write expressions.json, crw_model.[ch], crw_sensitivity.[ch],
    level_ground.json and DERIVATION.md into outdir, and last provenance.json, what they
    were derived from (record.provenance)."""
    start = time.perf_counter()
    entries, verdicts = pipeline.build()
    header, source = codegen.emit(entries)
    sens_header, sens_source = sensitivity.emit(entries)
    # Level ground's record is kept apart from expressions.json, which the kernel's code
    # version hashes: nothing the kernel computes depends on it.
    level_record, level_section = level_ground.derive(entries)
    seconds = time.perf_counter() - start
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    (outdir / "expressions.json").write_text(record.dumps(entries))
    (outdir / "crw_model.h").write_text(header)
    (outdir / "crw_model.c").write_text(source)
    (outdir / "crw_sensitivity.h").write_text(sens_header)
    (outdir / "crw_sensitivity.c").write_text(sens_source)
    (outdir / "level_ground.json").write_text(record.dumps(level_record))
    (outdir / "DERIVATION.md").write_text(report.render(
        verdicts, [sensitivity.report_section(entries), level_section]))
    (outdir / record.PROVENANCE_PATH.name).write_text(record.provenance(outdir))
    return seconds


if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else record.PATH.parent
    print(f"derive: wrote {out} in {write(out):.1f} s")
