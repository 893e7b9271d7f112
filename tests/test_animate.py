"""crw animate's MP4: written by the ffmpeg imageio-ffmpeg ships, one frame per step of
film time, H.264, and titled with the case."""
import subprocess

import pytest

from crw_sym import Params
from crw_sym.plot import animate


def _frames(ffmpeg, path):
    """The frames and codec of a film, as ffmpeg decodes it."""
    done = subprocess.run([ffmpeg, "-i", str(path), "-map", "0:v:0", "-f", "null", "-"],
                          capture_output=True, text=True)
    frames = [line for line in done.stderr.splitlines() if line.startswith("frame=")]
    return int(frames[-1].split("frame=")[1].split()[0]), done.stderr


def test_the_mp4_has_every_frame_of_the_gif_by_imageio_ffmpegs_own_ffmpeg(tmp_path):
    pytest.importorskip("imageio_ffmpeg")
    ffmpeg = animate.ffmpeg()
    assert ffmpeg and "imageio_ffmpeg" in ffmpeg
    files = animate.animate(Params(f_c=3.0), 0.5, tmp_path, fps=8, dpi=30, snapshots=2)
    assert [x.name for x in files] == ["walker.gif", "walker.mp4", "walker_strip.png"]
    frames, log = _frames(ffmpeg, tmp_path / "walker.mp4")
    assert frames == 4 and "h264" in log


def test_the_strip_says_which_case_f_c_and_m_c(tmp_path):
    fig = animate.strip(Params(f_c=3.0, m_c=0.1), animate.frames(Params(f_c=3.0, m_c=0.1),
                        0.5, 0.5, fps=4), tmp_path / "s.png", snapshots=2,
                        title="1to2: $f_c$ = 3 Hz, $m_c$ = 0.1 kg: ")
    assert fig._suptitle.get_text().startswith("1to2: $f_c$ = 3 Hz, $m_c$ = 0.1 kg: walking")
