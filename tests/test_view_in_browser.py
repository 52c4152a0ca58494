"""``rampgame view``'s page in a real browser: Debian's chromium, headless, driven over its chromedriver.

The page is made from a short run and opened from disk. Skipped, saying what to install, where chromium or
chromedriver is missing (scripts/bootstrap.sh installs both where apt-get is available, as on CI).
"""

from __future__ import annotations

import json
import math
import subprocess

import numpy as np
import pytest

from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import Select, WebDriverWait

from conftest import REPO
from rampgame_experiments.headless_browser import (
    MISSING, PAGE_WAIT_S, after_frames, browser_available, headless_chromium, open_page)
from sumo_bridge.view_record import read_view

ROLE_RGB = {"free": (255, 0, 0), "leader": (255, 140, 0), "follower": (0, 120, 255), "fallback": (153, 153, 153)}


def _cli(*args: str) -> None:
    result = subprocess.run(["python", "-m", "rampgame_bringup.cli", *args], capture_output=True, text=True,
                            timeout=600, cwd=REPO)
    assert result.returncode == 0, result.stderr


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """A 60 s congested run with 70 % CAVs, and its page."""
    out = tmp_path_factory.mktemp("viewed") / "run"
    _cli("run", "--mode", "direct", "--demand", "3400", "--penetration", "0.7", "--seed", "2", "--duration", "60",
         "--out", str(out))
    _cli("view", str(out))
    return out


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    if not browser_available():
        pytest.skip(MISSING)
    session = headless_chromium(profile=tmp_path_factory.mktemp("chromium"))
    yield session
    session.quit()


def _rows_at(view: dict, frame: int) -> dict[str, tuple]:
    rows = np.flatnonzero(view["row_frame"] == frame)
    ids = view["vehicle_id"][view["row_vehicle"][rows]]
    return {str(vehicle_id): (float(view["row_x"][r]), float(view["row_y"][r]), float(view["row_speed"][r]),
                              int(view["row_lane"][r])) for vehicle_id, r in zip(ids, rows)}


def test_the_page_opens_from_disk_and_sends_no_request(browser, run_dir):
    page = run_dir / "view.html"
    open_page(browser, page)
    browser.execute_script("replay.setSpeed(32); replay.play();")
    after_frames(browser, 30)
    requests = [json.loads(entry["message"])["message"] for entry in browser.get_log("performance")]
    urls = {m["params"]["request"]["url"] for m in requests if m["method"] == "Network.requestWillBeSent"}
    assert urls and all(url == page.as_uri() or url.startswith(("data:", "blob:")) for url in urls), urls
    assert page.stat().st_size < 2_000_000


def test_played_to_a_time_the_vehicles_on_the_page_are_the_datas(browser, run_dir):
    view = read_view(run_dir / "view.npz")
    open_page(browser, run_dir / "view.html")
    browser.execute_script("replay.setSpeed(32); replay.play();")
    WebDriverWait(browser, PAGE_WAIT_S).until(lambda b: b.execute_script("return replay.state().time") >= 20.0)
    browser.execute_script("replay.pause();")
    state = browser.execute_script("return replay.state()")
    expected = _rows_at(view, state["frame"])
    assert state["time"] == pytest.approx(float(view["frame_time"][state["frame"]]))
    shown = {v["id"]: v for v in state["vehicles"]}
    assert shown.keys() == expected.keys() and len(shown) > 10
    transform = browser.execute_script("return [replay.scale, replay.originX, replay.originY]")
    for vehicle_id, (x, y, speed, lane) in expected.items():
        v = shown[vehicle_id]
        assert math.hypot(v["x"] - x, v["y"] - y) <= 0.01 and abs(v["speed"] - speed) <= 0.01 and v["lane"] == lane
        scale, origin_x, origin_y = transform
        assert abs(v["screen_x"] - (x - origin_x) * scale) <= 1 and abs(v["screen_y"] - (origin_y - y) * scale) <= 1


def _cav_pixels(browser) -> list[tuple[str, tuple[int, ...]]]:
    """Each CAV on the canvas: its role and the colour of the pixel at its box's centre (half a length behind
    the front bumper, along the heading; y down on the screen)."""
    state, scale = browser.execute_script("return [replay.state(), replay.scale]")
    width, height = browser.execute_script("const c = document.getElementById('road'); return [c.width, c.height]")
    out = []
    for v in state["vehicles"]:
        px = v["screen_x"] - math.cos(v["heading"]) * v["length"] / 2 * scale
        py = v["screen_y"] + math.sin(v["heading"]) * v["length"] / 2 * scale
        if v["class"] == "CAV" and 0 <= px < width and 0 <= py < height:
            out.append((v["role"], tuple(browser.execute_script(
                "return Array.from(document.getElementById('road').getContext('2d')"
                ".getImageData(arguments[0], arguments[1], 1, 1).data).slice(0, 3);", int(px), int(py)))))
    return out


def test_a_cav_is_drawn_at_its_position_in_its_roles_colour(browser, run_dir):
    view = read_view(run_dir / "view.npz")
    open_page(browser, run_dir / "view.html")
    seen: dict[str, int] = {}
    for frame in sorted(set(view["row_frame"][np.isin(view["row_role"], (1, 2))].tolist()))[::10]:
        browser.execute_script(f"replay.seek({float(view['frame_time'][frame])});")
        for role, rgb in _cav_pixels(browser):
            assert rgb == ROLE_RGB[role], (frame, role, rgb)
            seen[role] = seen.get(role, 0) + 1
        if seen.get("leader", 0) >= 2 and seen.get("follower", 0) >= 2:
            break
    assert seen.get("leader", 0) >= 2 and seen.get("follower", 0) >= 2 and seen.get("free", 0) >= 2, seen


def test_pause_scrub_and_speed_do_what_they_say(browser, run_dir):
    open_page(browser, run_dir / "view.html")
    frames = browser.execute_script("return replay.frames")
    # the scrubber: the frame it is moved to, its time on the clock
    browser.execute_script("const s = document.getElementById('scrub'); s.value = arguments[0];"
                           "s.dispatchEvent(new Event('input'));", 200)
    state = browser.execute_script("return replay.state()")
    assert state["frame"] == 200 and browser.find_element(By.ID, "clock").text == f"t = {state['time']:.1f} s"
    # the speed: x8 plays 80 frames (0.1 s each) a second of the page's clock, within a quarter
    Select(browser.find_element(By.ID, "speed")).select_by_value("8")
    browser.find_element(By.ID, "play").click()
    start = browser.execute_script("return [replay.frame, performance.now()]")
    after = after_frames(browser, 40)
    elapsed = browser.execute_script("return performance.now()") - start[1]
    assert after["playing"] and after["speed"] == 8
    assert after["frame"] - start[0] == pytest.approx(elapsed / 1000 * 8 / 0.1, rel=0.25)
    # pause: the frame stays
    browser.find_element(By.ID, "play").click()
    paused = browser.execute_script("return replay.state()")
    assert not paused["playing"] and after_frames(browser, 20)["frame"] == paused["frame"] < frames


def test_the_reports_page_holds_its_figures_and_its_links_open_the_views(browser, tmp_path):
    out = tmp_path / "sweep"
    _cli("sweep", "--mode", "direct", "--demands", "2400", "--penetrations", "0,0.7", "--seeds", "1",
         "--duration", "30", "--jobs", "2", "--out", str(out))
    report = out / "report.html"
    text = report.read_text()
    assert text.count('<img src="data:image/png;base64,') >= 4 and "<table>" in text
    browser.get(report.as_uri())
    links = browser.find_elements(By.LINK_TEXT, "view")
    assert len(links) == 2
    targets = sorted(link.get_attribute("href") for link in links)
    assert targets == sorted((out / "runs" / name / "view.html").as_uri() for name in ("d2400_p0_s1", "d2400_p0.7_s1"))
    links[-1].click()
    WebDriverWait(browser, PAGE_WAIT_S).until(lambda b: b.execute_script("return document.body.dataset.ready"))
    assert browser.current_url in targets
    assert browser.execute_script("return replay.frames") > 100
