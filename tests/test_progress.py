"""Progress: a few plain lines in a log, never carriage returns or 'nan s left'."""
import io

from crw_sym.util.progress import Progress


class Terminal(io.StringIO):
    def isatty(self):
        return True


def test_a_log_gets_plain_lines_only():
    log = io.StringIO()
    bar = Progress(100, "procedure A", stream=log, every_log=0.0)
    for _ in range(100):
        bar.update()
    text = log.getvalue()
    assert "\r" not in text and "nan" not in text
    lines = text.splitlines()
    assert lines[0] == "procedure A: 100 runs to do"
    assert lines[-1].startswith("procedure A: done: 100/100")
    assert 3 <= len(lines) <= 12


def test_a_resume_with_nothing_left_says_so_once():
    log = io.StringIO()
    Progress(0, "procedure B", stream=log)
    assert log.getvalue().splitlines() == ["procedure B: 0 runs to do",
                                           "procedure B: done: 0/0 runs in 0.0 s"]


def test_a_terminal_gets_a_live_bar_that_ends_with_a_newline():
    tty = Terminal()
    bar = Progress(3, "basin", stream=tty, unit="starts")
    for _ in range(3):
        bar.update()
    assert "3/3" in tty.getvalue() and tty.getvalue().endswith("\n")
