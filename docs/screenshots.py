"""Screenshots of every surface a student sees, for review: the student page of a real
`kfgrade serve` in every state (a compile error, a rejected file, the untouched template,
a 50 / 100 file, a slerp mistake, a program whose Idle never returns, the model answer),
in Japanese and English, at 1280 px and 390 px (Debian's chromium through Playwright), and
each one's terminal report at 80 and 40 columns and VPL comments as text.

    .venv/bin/python docs/screenshots.py --out screenshots/

It prints each file it wrote and, for each page, whether anything overflows the width.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

PROJECT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(PROJECT / "tests"))

from service_server import Server  # noqa: E402
from test_service_browser import CHROMIUM, CHROMIUM_FLAGS, fifty_points  # noqa: E402

from corpus_entries import CORPUS_DIR, REFERENCE, CorpusEntry  # noqa: E402
from cpp_source import replace_functions  # noqa: E402
from test_feedback_layout import TEMPLATE, idle_that_never_returns  # noqa: E402

CASES = {
    "compile_error": replace_functions(REFERENCE.read_text(encoding="utf-8"),
                                       (CORPUS_DIR / "compile_error_missing_semicolon.cpp").read_text(encoding="utf-8")
                                       ).encode("utf-8"),
    "rejected": b'#include <cstdio>\nint main() { puts("hello"); }\n',
    "template": TEMPLATE.read_bytes(),
    "fifty_points": fifty_points(),
    "slerp_long_path": CorpusEntry("slerp_long_path", CORPUS_DIR / "slerp_long_path.cpp").source().encode("utf-8"),
    "idle_never_returns": idle_that_never_returns(),
    "model_answer": REFERENCE.read_bytes(),
}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", type=Path, default=Path("screenshots"))
    args = parser.parse_args(argv)
    out = args.out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory(prefix="kfgrade-shots-") as tmp, Server(Path(tmp) / "data",
                                                                             ("--rate-per-minute", "0")) as server:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_FLAGS)
            for case, source in CASES.items():
                submission = Path(tmp) / case / "keyframe_sample.cpp"
                submission.parent.mkdir()
                submission.write_bytes(source)
                for lang, locale in (("ja", "ja-JP"), ("en", "en-US")):
                    for name, columns, extra in (("terminal", "80", ()), ("terminal-40", "40", ()),
                                                 ("vpl", "80", ("--format", "vpl"))):
                        text = subprocess.run([sys.executable, "-m", "grader", "grade", str(submission), "--lang", lang,
                                               *extra], cwd=PROJECT, env=dict(os.environ, COLUMNS=columns),
                                              capture_output=True, text=True).stdout
                        (out / f"{case}-{lang}-{name}.txt").write_text(text, encoding="utf-8")
                        print(out / f"{case}-{lang}-{name}.txt")
                    for width in (1280, 390):
                        page = browser.new_page(locale=locale, viewport={"width": width, "height": 900})
                        page.goto(server.url + "/")
                        page.set_input_files("#file", str(submission))
                        page.click("#send")
                        page.wait_for_selector("#outcome:not([hidden])", timeout=120_000)
                        page.wait_for_timeout(1500)  # the report's frame sizes itself
                        shot = out / f"{case}-{lang}-{width}.png"
                        page.screenshot(path=str(shot), full_page=True)
                        overflow = page.evaluate("document.documentElement.scrollWidth") > width
                        print(f"{shot}  {'OVERFLOWS' if overflow else 'fits'} {width} px")
                        page.close()
            browser.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
