"""The documentation site as a reader sees it: `make docs` builds it (warnings are errors)
and headless Chromium opens the landing page, the API page of simulate and a gallery
page; each renders with its figures. The screenshots are kept as artefacts in
docs/_build/screenshots/."""
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SITE = ROOT / "docs" / "_build" / "html"
SHOTS = ROOT / "docs" / "_build" / "screenshots"
#: The pages, what each must say, and how many of its figures must load at least.
PAGES = {"index.html": ("crw-sym", 1),
         "generated/crw_sym.simulate.html": ("Examples using", 1),
         "auto_examples/run_and_figure.html": ("One run and its figure", 1)}


def _chromium():
    return shutil.which("chromium") or shutil.which("chromium-browser")


def _sources():
    """The files the site is built from: docs/ (but what the build writes), examples/,
    the package's modules."""
    built = {"_build", "generated", "auto_examples"}
    docs = [p for p in (ROOT / "docs").rglob("*") if p.is_file()
            and not built & set(p.relative_to(ROOT / "docs").parts)]
    return docs + list((ROOT / "examples").iterdir()) + list((ROOT / "src").rglob("*.py"))


@pytest.fixture(scope="module")
def site():
    """The built site: docs/_build/html as `make docs` leaves it, built again (as `make
    docs` does, warnings as errors) if absent or older than any of its sources."""
    pytest.importorskip("sphinx", reason="the [docs] extra is not installed (make docs)")
    pytest.importorskip("sphinx_gallery", reason="the [docs] extra is not installed")
    index = SITE / "index.html"
    if not index.exists() or max(p.stat().st_mtime for p in _sources()) > index.stat().st_mtime:
        subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b",
                        "html", "docs", str(SITE)], cwd=ROOT, check=True, timeout=900)
    return SITE


def _browse(page, *options):
    done = subprocess.run([_chromium(), "--headless", "--no-sandbox", "--disable-gpu",
                           "--allow-file-access-from-files", "--window-size=1280,1800",
                           "--virtual-time-budget=5000", *options, page.as_uri()],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    return done.stdout


@pytest.mark.workflow
@pytest.mark.skipif(_chromium() is None, reason="no chromium: apt-get install chromium "
                    "(make test installs it where apt-get works)")
@pytest.mark.parametrize("name", list(PAGES))
def test_the_page_renders_with_its_figures_in_chromium(site, name):
    from html.parser import HTMLParser

    from PIL import Image
    page = site / name
    dom = _browse(page, "--dump-dom")
    words, figures = PAGES[name]
    assert words in dom

    class Images(HTMLParser):
        found: list = []

        def handle_starttag(self, tag, attrs):
            if tag == "img":
                self.found.append(dict(attrs)["src"])
    images = Images()
    images.found = []
    images.feed(dom)
    shown = [src for src in images.found if src.endswith(".png")]
    assert len(shown) >= figures, shown
    for src in shown:                        # each figure is a real image beside the page
        with Image.open(page.parent / src) as im:
            assert min(im.size) > 50
    SHOTS.mkdir(parents=True, exist_ok=True)
    shot = SHOTS / (name.replace("/", "_").removesuffix(".html") + ".png")
    _browse(page, f"--screenshot={shot}")
    with Image.open(shot) as im:             # not a blank page
        assert len(im.convert("L").getcolors(maxcolors=1 << 16) or range(1 << 16)) > 20
