"""The live view's page in headless chromium (software rendering, a 2D canvas): its size, how long it takes to
open, and the frames per second it draws while playing at x1 and x32 from --at, measured in one invocation.

    python benchmarks/bench_view.py RUN_DIR [--seconds 5] [--screenshot PNG --at TIME]

RUN_DIR is a run folder with its view.npz (rampgame run --out); the page is written to RUN_DIR/view.html first.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from rampgame_experiments.headless_browser import after_frames, headless_chromium, open_page
from rampgame_experiments.live_view import view_page_of


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", type=Path)
    parser.add_argument("--seconds", type=float, default=5.0, help="wall time played at each speed")
    parser.add_argument("--screenshot", type=Path, help="write a PNG of the page at --at (s of simulated time)")
    parser.add_argument("--at", type=float, default=600.0, help="s of simulated time where playing starts "
                        "and the screenshot is taken")
    args = parser.parse_args()
    start = time.monotonic()
    page = view_page_of(args.run_dir)
    print(f"page {page}: {page.stat().st_size / 1e6:.2f} MB, written in {time.monotonic() - start:.1f} s")
    session = headless_chromium()
    try:
        start = time.monotonic()
        open_page(session, page)
        print(f"opened and decoded in {time.monotonic() - start:.2f} s")
        for speed in (1, 32):
            session.execute_script(f"replay.seek({args.at}); replay.setSpeed({speed}); replay.frameTimes = [];"
                                   "replay.play();")
            deadline = time.monotonic() + args.seconds
            while time.monotonic() < deadline:
                state = after_frames(session, 30)
            fps = session.execute_script("replay.pause(); return replay.fps();")
            print(f"x{speed}: {fps:.1f} frames/s drawn, {len(state['vehicles'])} vehicles on the last frame")
        if args.screenshot:
            session.execute_script(f"replay.seek({args.at});")
            session.save_screenshot(str(args.screenshot))
            print(f"screenshot at t = {args.at} s -> {args.screenshot}")
    finally:
        session.quit()


if __name__ == "__main__":
    main()
