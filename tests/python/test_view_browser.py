"""The generated pages in a real browser: Debian's chromium, headless, driven by selenium.

For each page (a run's view, a campaign report, the demo index): no JavaScript console error and no
network request at all (Chrome's performance log lists every request the page makes; a control page shows
that a request and an error would be seen). On the view: the body mesh and both trajectories are drawn (the
scene differs from the empty scene, and each one's colour is in the scene and goes when that trace is
hidden); moving the slider moves the spacecraft's triad on the screen (and back); the N/B toggle switches
frames; play advances the slider. The report: a scatter point's hover label names its run and clicking it
shows that run's view command.

chromium and chromium-driver come from apt (``make test`` installs them; this test tries apt-get itself when
run as root, and skips, saying why, only where they cannot be installed). TSE3GNC_UPDATE_SCREENSHOT=1 also
writes the README's screenshot, docs/view.png.
"""

from __future__ import annotations

import io
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
WINDOW = (1400, 1500)
COLORS = {"true": (0x1F, 0x77, 0xB4), "est": (0xFF, 0x7F, 0x0E), "x_axis": (255, 0, 0)}
BODY = np.array([0xC8, 0xA2, 0x6E], float)


def _apt_install() -> str:
    if not shutil.which("apt-get"):
        return "no apt-get on this machine"
    if os.geteuid() != 0:
        return "not root, so apt-get cannot install them"
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    cmd = ["apt-get", "install", "-y", "-qq", "-o", "DPkg::Lock::Timeout=600", "chromium", "chromium-driver"]
    for pre in ([], ["apt-get", "update", "-qq"]):
        if pre:
            subprocess.run(pre, env=env, capture_output=True, timeout=900)
        p = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=1800)
        if p.returncode == 0:
            return ""
    return f"apt-get failed: {p.stderr.strip()[-300:]}"


def _selenium():
    try:
        import selenium  # noqa: F401
    except ImportError:
        subprocess.run([sys.executable, "-m", "pip", "install", "-q", "selenium"], capture_output=True)
    return pytest.importorskip("selenium", reason="selenium is not installed and pip could not install it")


@pytest.fixture(scope="module")
def browser():
    _selenium()
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    if not (shutil.which("chromium") and shutil.which("chromedriver")):
        why = _apt_install()
        if not (shutil.which("chromium") and shutil.which("chromedriver")):
            pytest.skip(f"chromium and chromium-driver are not installed and could not be installed ({why})")
    o = webdriver.ChromeOptions()
    o.binary_location = shutil.which("chromium")
    for a in (
        "--headless=new",
        "--no-sandbox",
        "--disable-dev-shm-usage",
        f"--window-size={WINDOW[0]},{WINDOW[1]}",
        "--force-device-scale-factor=1",
        "--hide-scrollbars",
        "--use-angle=swiftshader",  # WebGL in software: no GPU on a build machine
        "--enable-unsafe-swiftshader",
    ):
        o.add_argument(a)
    o.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    d = webdriver.Chrome(service=Service(shutil.which("chromedriver")), options=o)
    d.set_script_timeout(300)
    d.set_page_load_timeout(300)
    d.command_executor.client_config.timeout = (
        600  # a loaded machine: one command may exceed the 120 s default
    )
    yield d
    d.quit()


def _open(d, path: Path, divs: tuple[str, ...]) -> None:
    """Load a page and wait until Plotly has drawn every div in divs (and added the view's frames)."""
    d.get_log("browser"), d.get_log("performance")  # drop what came before
    d.get(path.as_uri())
    d.execute_async_script(
        """const [ids, done] = [arguments[0], arguments[1]];
        function ready() {
          const ok = ids.every(i => { const g = document.getElementById(i);
            return g && g._fullLayout && (i !== 'view' || (g._transitionData._frames || []).length > 0); });
          if (ok) setTimeout(done, 1500); else setTimeout(ready, 100);
        }
        ready();""",
        list(divs),
    )


def _problems(d, url: str) -> tuple[list[str], list[str]]:
    """(console errors, requests other than the page itself) since the last call."""
    errors = [e["message"] for e in d.get_log("browser") if e["level"] == "SEVERE"]
    requests = []
    for e in d.get_log("performance"):
        m = json.loads(e["message"])["message"]
        if m["method"] == "Network.requestWillBeSent":
            u = m["params"]["request"]["url"]
            if u != url and not u.startswith(("data:", "blob:")):
                requests.append(u)
    return errors, requests


def _shot(d) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(d.get_screenshot_as_png())).convert("RGB")).astype(int)


def _box(d, js: str) -> tuple[int, int, int, int]:
    r = d.execute_script(
        f"const r = ({js}).getBoundingClientRect(); return [r.left, r.top, r.right, r.bottom];"
    )
    return tuple(int(round(v)) for v in r)


def _region(img: np.ndarray, box, masks=()) -> np.ndarray:
    """The pixels of box, with the masked boxes (legend, buttons) painted white."""
    img = img.copy()
    for x0, y0, x1, y1 in masks:
        img[max(y0, 0) : y1, max(x0, 0) : x1] = 255
    x0, y0, x1, y1 = box
    return img[y0:y1, x0:x1]


def _count(px: np.ndarray, rgb, tol: int = 40) -> int:
    return int(np.sum(np.max(np.abs(px - np.asarray(rgb)), axis=-1) <= tol))


def _count_body(px: np.ndarray) -> int:
    """Pixels of the body's tan under any shading: its chromaticity, not too dark."""
    s = px.sum(axis=-1, keepdims=True)
    chroma = px / np.maximum(s, 1)
    return int(np.sum((np.max(np.abs(chroma - BODY / BODY.sum()), axis=-1) < 0.025) & (s[..., 0] > 200)))


def _centroid(px: np.ndarray, rgb, tol: int = 45) -> np.ndarray:
    ys, xs = np.nonzero(np.max(np.abs(px - np.asarray(rgb)), axis=-1) <= tol)
    assert xs.size > 5, "the triad's x axis is not on the screen"
    return np.array([xs.mean(), ys.mean()])


@pytest.fixture(scope="module")
def pages(tmp_path_factory):
    """A short run's view (the polyhedron scenario: its mesh file), a 4-run campaign report, an index."""
    from tse3gnc import Scenario, montecarlo, run, view_data, view_index, view_page
    from tse3gnc.view_campaign import datasets
    from tse3gnc.view_report import write_report

    tmp = tmp_path_factory.mktemp("pages")
    res = run(Scenario.load("bennu_polyhedron").with_overrides(top={"duration_s": 20.0}), seed=0)
    res.save(tmp / "case", figures=False)
    mesh = view_data.scenario_mesh_path("bennu_polyhedron")
    view = view_page.write_view(view_data.from_result(res), tmp / "case" / "view.html", mesh, 400, 10)
    index = view_index.write_index(tmp, [("case", res.summary)], "index")
    toml = tmp / "b.toml"
    text = (ROOT / "scenarios" / "bennu.toml").read_text().replace("duration_s = 300.0", "duration_s = 10.0")
    toml.write_text(text + "\n[dispersions]\nsigma_r_m = 20.0\nmu_rel = 0.1\n")
    montecarlo(str(toml), runs=4, workers=0, out=tmp / "mc", progress=False, figures=False)
    runs, stats = datasets(tmp / "mc")
    report = write_report(runs, stats, tmp / "mc" / "report.html", campaign="mc")
    return {"view": view, "index": index, "report": report}


def test_the_checks_can_see_requests_and_errors(browser, tmp_path):
    page = tmp_path / "bad.html"
    page.write_text(
        "<html><body><img src='http://127.0.0.1:9/x.png'><script>throw new Error('boom')</script>"
    )
    browser.get_log("browser"), browser.get_log("performance")
    browser.get(page.as_uri())
    time.sleep(1.0)
    errors, requests = _problems(browser, page.as_uri())
    assert any("boom" in e for e in errors) and "http://127.0.0.1:9/x.png" in requests


def test_view_in_the_browser(browser, pages):
    d = browser
    _open(d, pages["view"], ("view",))
    gd = "document.getElementById('view')"
    scene = _box(d, f"{gd}._fullLayout.scene._scene.container")
    n_buttons = d.execute_script(f"return {gd}.querySelectorAll('.updatemenu-button').length;")
    masks = [_box(d, f"{gd}.querySelector('.legend')")] + [
        _box(d, f"{gd}.querySelectorAll('.updatemenu-button')[{i}]") for i in range(n_buttons)
    ]
    names = d.execute_script(f"return {gd}.data.map(t => [t.name, t.visible !== false, t.type]);")
    shown = [i for i, (n, v, t) in enumerate(names) if v and t in ("scatter3d", "mesh3d")]

    def idx(prefix: str) -> list[int]:
        return [i for i in shown if (names[i][0] or "").startswith(prefix)]

    def restyle(hide: list[int], show: list[int] = ()) -> np.ndarray:
        """Hide some traces and show others (one redraw), then the scene's pixels."""
        d.execute_async_script(
            f"Plotly.restyle({gd}, {{visible: arguments[0]}}, arguments[1])"
            ".then(() => setTimeout(arguments[2], 500));",
            [False] * len(hide) + [True] * len(show),
            list(hide) + list(show),
        )
        return _region(_shot(d), scene, masks)

    full = _region(_shot(d), scene, masks)
    blank = restyle(shown)
    changed = np.mean(np.max(np.abs(full - blank), axis=-1) > 30)
    assert changed > 0.01, f"the scene is (nearly) the empty scene: {changed:.4f} of its pixels differ"
    counts = {
        "body": (_count_body(full), _count_body(blank)),
        "true": (_count(full, COLORS["true"]), _count(blank, COLORS["true"])),
        "est": (_count(full, COLORS["est"]), _count(blank, COLORS["est"])),
    }
    for what, (n_full, n_blank) in counts.items():
        assert n_full > 150 and n_full > 5 * n_blank, (what, counts)
    # Each colour is that trace's: hiding the trace takes it away.
    hidden = shown
    for what, prefix, count in (
        ("body", "body", _count_body),
        ("true", "true trajectory", lambda p: _count(p, COLORS["true"])),
        ("est", "estimated trajectory", lambda p: _count(p, COLORS["est"])),
    ):
        left = count(restyle(idx(prefix), [i for i in hidden if i not in idx(prefix)]))
        hidden = idx(prefix)
        assert left < 0.3 * counts[what][0], (what, left, counts[what])
    # The slider: drag it to the end; the triad moves on the screen and the panels' cursors to the end.
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By

    sigma = [i for i, (n, _, _) in enumerate(names) if (n or "").startswith("3-sigma")]
    # (the translucent ellipsoid may cover the triad: hidden while the triad is looked for)
    c0 = _centroid(restyle(sigma, hidden), COLORS["x_axis"])
    grip = d.find_element(By.CSS_SELECTOR, "#view .slider-grip-rect")
    rail = d.find_element(By.CSS_SELECTOR, "#view .slider-rail-rect")
    ActionChains(d).drag_and_drop_by_offset(grip, int(rail.rect["width"]) + 20, 0).perform()
    d.execute_async_script(
        f"""const done = arguments[0]; const g = {gd};
        (function wait() {{ if (g._fullLayout.sliders[0].active === g._fullLayout.sliders[0].steps.length - 1)
          setTimeout(done, 1000); else setTimeout(wait, 100); }})();"""
    )
    moved = _region(_shot(d), scene, masks)
    c1 = _centroid(moved, COLORS["x_axis"])
    assert np.linalg.norm(c1 - c0) > 5, (c0, c1)
    t_end = d.execute_script(
        f"const g = {gd}; return [g.data[g.data.length - 1].x[0], g.layout.xaxis2.range[1]];"
    )
    assert t_end[0] == pytest.approx(t_end[1])
    if os.environ.get("TSE3GNC_UPDATE_SCREENSHOT"):
        restyle([], [i for i in sigma if i in shown])
        _save_readme_shot(d, scene)
        restyle(sigma)
    # ... and back to the start: the triad is where it was.
    grip = d.find_element(By.CSS_SELECTOR, "#view .slider-grip-rect")
    ActionChains(d).drag_and_drop_by_offset(grip, -int(rail.rect["width"]) - 20, 0).perform()
    d.execute_async_script(
        f"""const done = arguments[0]; const g = {gd};
        (function wait() {{ if (g._fullLayout.sliders[0].active === 0) setTimeout(done, 1000);
          else setTimeout(wait, 100); }})();"""
    )
    c2 = _centroid(_region(_shot(d), scene, masks), COLORS["x_axis"])
    assert np.linalg.norm(c2 - c0) < 3, (c0, c2)
    # The frame toggle: B, with the body still drawn.
    d.find_element(By.XPATH, "//*[name()='text' and contains(., 'body frame B')]").click()
    time.sleep(1.5)
    assert d.execute_script(f"return {gd}.layout.scene.xaxis.title.text;") == "x_B [m]"
    assert _count_body(_region(_shot(d), scene, masks)) > 150
    # Play runs the frames (the slider advances by itself); pause stops them.
    d.find_element(By.XPATH, "//*[name()='text' and text()='play']").click()
    t0, active = time.monotonic(), 0
    while active == 0 and time.monotonic() - t0 < 240:  # software WebGL on a loaded machine can be slow
        time.sleep(0.5)
        active = d.execute_script(f"return {gd}._fullLayout.sliders[0].active;")
    d.find_element(By.XPATH, "//*[name()='text' and text()='pause']").click()
    assert active > 0, f"play did not advance the slider in {time.monotonic() - t0:.0f} s"
    errors, requests = _problems(d, pages["view"].as_uri())
    assert not errors and not requests, (errors, requests)


def _save_readme_shot(d, scene) -> None:
    from PIL import Image

    img = Image.open(io.BytesIO(d.get_screenshot_as_png())).convert("RGB")
    x0, y0, x1, y1 = scene
    img = img.crop((0, max(0, y0 - 10), WINDOW[0], min(img.height, y1 + 330)))
    img = img.resize((900, round(img.height * 900 / img.width)), Image.LANCZOS)
    out = ROOT / "docs" / "view.png"
    img.quantize(colors=256, method=Image.Quantize.FASTOCTREE).save(out, optimize=True)
    assert out.stat().st_size < 200_000


def test_report_in_the_browser(browser, pages):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By

    d = browser
    _open(d, pages["report"], ("time", "convergence", "scatter"))
    # The first point drawn in the scatter plots: hovering shows its run index, a click its view command.
    el = d.find_element(By.ID, "scatter")
    d.execute_script("arguments[0].scrollIntoView();", el)
    px = d.execute_script(
        """const g = document.getElementById('scatter');
        for (const t of g._fullData) {
          const ax = a => g._fullLayout[a.replace(/^(x|y)/, '$1axis')];
          const xa = ax(t.xaxis), ya = ax(t.yaxis);
          for (let i = 0; i < t.x.length; ++i)
            if (isFinite(t.x[i]) && isFinite(t.y[i]))
              return [xa._offset + xa.l2p(t.x[i]), ya._offset + ya.l2p(t.y[i]), t.customdata[i]];
        }"""
    )
    w, h = el.size["width"], el.size["height"]
    ActionChains(d).move_to_element_with_offset(el, int(px[0] - w / 2), int(px[1] - h / 2)).perform()
    time.sleep(0.7)
    hover = d.execute_script(
        "return Array.from(document.querySelectorAll('#scatter .hovertext')).map(e => e.textContent);"
    )
    ActionChains(d).click().perform()
    time.sleep(0.7)
    assert any(f"run {px[2]}" in h for h in hover), hover
    assert d.find_element(By.ID, "runcmd").text == f"tse3gnc view mc --run {px[2]}"
    errors, requests = _problems(d, pages["report"].as_uri())
    assert not errors and not requests, (errors, requests)


def test_index_in_the_browser(browser, pages):
    from selenium.webdriver.common.by import By

    d = browser
    d.get_log("browser"), d.get_log("performance")
    d.get(pages["index"].as_uri())
    time.sleep(0.5)
    hrefs = [a.get_attribute("href") for a in d.find_elements(By.CSS_SELECTOR, "#cases a")]
    assert any(h.endswith("case/view.html") for h in hrefs)
    for h in hrefs:
        assert Path(h.removeprefix("file://")).is_file(), h
    errors, requests = _problems(d, pages["index"].as_uri())
    assert not errors and not requests, (errors, requests)
