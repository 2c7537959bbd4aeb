"""The explorer (`bike serve`) in a real headless Chromium, driven by Selenium: the page
loads without console errors, sliders redraw with the numbers `bike sweep` gives, an
impossible design says why and keeps the plots, files round-trip, a measured bicycle shows
its uncertainty, a shared link restores the design. Screenshots go to target/explorer/.

Nothing here is timed: the tests wait for conditions (the page ready, no request in flight,
a number shown), each with a deadline far beyond any load, and check what the page shows.
How fast a slider redraws is measured by benches/latency/run.

Needs Debian's chromium and chromium-driver; scripts/test installs them when it runs as root.
"""

import json
import os
import pathlib
import shutil
import signal
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[4]
SHOTS = ROOT / "target" / "explorer"
DATA = ROOT / "tests" / "data" / "bicycleparameters"
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
DRIVER = shutil.which("chromedriver") or "/usr/bin/chromedriver"

webdriver = pytest.importorskip("selenium.webdriver")
from selenium.webdriver.chrome.service import Service  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.support.ui import WebDriverWait  # noqa: E402

if not (os.path.exists(CHROMIUM) and os.path.exists(DRIVER)):
    if os.environ.get("CI") == "true":
        raise RuntimeError("the browser tests must run under CI: chromium or chromedriver is missing")
    pytest.skip("chromium and chromedriver are not installed", allow_module_level=True)


def bike_bin():
    return os.environ.get("BIKE_BIN") or str(ROOT / "target" / "release" / "bike")


@pytest.fixture(scope="module")
def server():
    proc = subprocess.Popen([bike_bin(), "serve", "--port", "0"], stdout=subprocess.PIPE, text=True)
    line = proc.stdout.readline()
    assert line.startswith("serving on http://"), line
    yield line.split()[-1]
    proc.send_signal(signal.SIGINT)
    assert proc.wait(timeout=10) == 0


@pytest.fixture(scope="module")
def downloads(tmp_path_factory):
    return tmp_path_factory.mktemp("downloads")


@pytest.fixture(scope="module")
def driver(downloads):
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for arg in ["--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1500,1900"]:
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    options.add_experimental_option("prefs", {
        "download.default_directory": str(downloads), "download.prompt_for_download": False,
    })
    d = webdriver.Chrome(options=options, service=Service(DRIVER))
    d.set_script_timeout(30)
    SHOTS.mkdir(parents=True, exist_ok=True)
    yield d
    d.quit()


def ready(driver, url):
    driver.get(url)
    WebDriverWait(driver, 20).until(lambda d: d.find_element(By.TAG_NAME, "body").get_attribute("data-ready") == "true")


def idle(driver):
    """Wait until no request is in flight. The page shows #busy from the moment a request is
    made (a slider's input event makes its request before the event returns) until the last
    answer is in, and draws an answer before the next task runs, so once #busy is hidden the
    plots are those of the last answer: no settling time is needed after it."""
    WebDriverWait(driver, 30).until(lambda d: not d.find_element(By.ID, "busy").is_displayed())


def text(driver, element_id):
    return driver.find_element(By.ID, element_id).text


def move(driver, key, value):
    """Move a geometric slider as a user would: set it and fire its input event."""
    driver.execute_script(
        "const e = document.getElementById(arguments[0]); e.value = arguments[1];"
        "e.dispatchEvent(new Event('input', {bubbles: true}));",
        f"slider-{key}", str(value))


def console_errors(driver):
    return [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]


def bike(*args):
    out = subprocess.run([bike_bin(), *args], check=True, capture_output=True, text=True)
    return out.stdout


def test_the_page_loads_without_console_errors(driver, server):
    ready(driver, server)
    idle(driver)
    assert text(driver, "weave-speed") == "4.2924 m/s"
    assert text(driver, "capsize-speed") == "6.0243 m/s"
    # Every plot is drawn, with axis labels.
    for plot in ["eig-plot", "side-view", "mode-plot", "bode-magnitude", "bode-phase"]:
        svg = driver.find_element(By.ID, plot)
        assert svg.find_elements(By.CSS_SELECTOR, "polyline, ellipse"), plot
        assert svg.find_elements(By.CSS_SELECTOR, "text.label"), plot
    driver.save_screenshot(str(SHOTS / "benchmark.png"))
    assert console_errors(driver) == []


def test_the_trail_slider_gives_the_sweeps_weave_speed(driver, server):
    ready(driver, server)
    driver.find_element(By.CSS_SELECTOR, "#preset option[value='road-bike']").click()
    WebDriverWait(driver, 20).until(lambda d: d.find_element(By.ID, "geometry").is_displayed())
    idle(driver)
    before = text(driver, "weave-speed")
    sweep = json.loads(bike("sweep", "--bicycle", "road-bike", "--vary", "trail=0.07:0.07:0.01",
                            "--speeds", "0:10:0.01", "--format", "json"))
    expect = f"{sweep['points'][0]['weave_speed']:.4f} m/s"
    driver.execute_script("window.bikeTimings.length = 0; window.bikeTimingParts.length = 0")
    # A drag: many small moves, as fast as they can be sent (the page loads the first and
    # then only the latest), then the last value's weave speed, waited for.
    for trail in [0.060, 0.062, 0.064, 0.066, 0.068, 0.070]:
        move(driver, "trail", trail)
    WebDriverWait(driver, 30).until(lambda d: text(d, "weave-speed") == expect)
    idle(driver)
    after = text(driver, "weave-speed")
    assert after != before
    assert after == expect
    # The page timed its slider loads (what benches/latency/run reads).
    timings = driver.execute_script("return window.bikeTimings")
    assert timings and all(t >= 0 for t in timings), timings
    driver.save_screenshot(str(SHOTS / "road-bike-trail.png"))
    assert console_errors(driver) == []


def test_an_impossible_design_says_why_and_keeps_the_plots(driver, server):
    ready(driver, server)
    driver.find_element(By.CSS_SELECTOR, "#preset option[value='road-bike']").click()
    WebDriverWait(driver, 20).until(lambda d: d.find_element(By.ID, "geometry").is_displayed())
    idle(driver)
    weave = text(driver, "weave-speed")
    lines = len(driver.find_elements(By.CSS_SELECTOR, "#eig-plot polyline"))
    # Chainstays too short to reach the bottom bracket: the frame cannot close.
    driver.execute_script(
        "const e = document.getElementById('number-chainstay'); e.value = '0.05';"
        "e.dispatchEvent(new Event('input', {bubbles: true}));")
    WebDriverWait(driver, 10).until(lambda d: d.find_element(By.ID, "chainstay-error").is_displayed())
    message = text(driver, "chainstay-error")
    assert "chainstay" in message and "\n" not in message
    assert text(driver, "weave-speed") == weave
    assert len(driver.find_elements(By.CSS_SELECTOR, "#eig-plot polyline")) == lines
    driver.save_screenshot(str(SHOTS / "impossible-design.png"))
    # The refused requests are the browser's only complaints: their 400 answers.
    errors = console_errors(driver)
    assert errors and all("status of 400" in e["message"] for e in errors), errors


def test_upload_and_download_round_trip(driver, server, downloads):
    ready(driver, server)
    fisher = DATA / "text" / "FisherBenchmark.txt"
    driver.find_element(By.ID, "upload").send_keys(str(fisher))
    WebDriverWait(driver, 20).until(lambda d: text(d, "bicycle-name") == "Fisher")
    idle(driver)
    driver.find_element(By.ID, "download-toml").click()
    target = downloads / "Fisher.toml"
    WebDriverWait(driver, 10).until(lambda d: target.exists() and target.stat().st_size > 0)
    import tomllib
    ours = tomllib.loads(target.read_text())
    theirs = tomllib.loads(bike("params", "show", "--bicycle", str(fisher)))
    assert ours == theirs
    # The capsize-caster pair of this bicycle is drawn in its own colour.
    assert driver.find_elements(By.CSS_SELECTOR, "#eig-plot polyline.mode-capsize-caster")
    # And the downloaded file loads back as the same bicycle. (The name is cleared first, so
    # that its coming back shows the file was read: the upload is read before it is loaded.)
    driver.execute_script("document.getElementById('bicycle-name').textContent = ''")
    driver.find_element(By.ID, "upload").send_keys(str(target))
    WebDriverWait(driver, 20).until(lambda d: text(d, "bicycle-name") != "")
    idle(driver)
    assert text(driver, "bicycle-name") == "Fisher"
    assert text(driver, "weave-speed") == "3.7981 m/s"


MEASURED = DATA / "measured" / "raw" / "bicycles" / "Browser" / "RawData" / "BrowserMeasured.txt"


def post(server, path, body):
    import urllib.request
    request = urllib.request.Request(server.rstrip("/") + path, data=json.dumps(body).encode(),
                                     headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(request) as reply:
        return json.loads(reply.read())


def with_sigma(value, sigma):
    """A speed as the page shows one with its σ: σ to two significant digits, the value to
    the same decimal."""
    import math
    rounded = float(f"{sigma:.2g}")
    decimals = max(0, 1 - math.floor(math.log10(rounded)))
    return f"{value:.{decimals}f} ± {rounded:.{decimals}f} m/s"


def band_count(eig):
    """The ±σ bands the page draws: one per run of a column with one mode label (the runs of
    its lines), broken where σ(Re λ) is null."""
    speeds, count = len(eig["speeds"]), 0
    for k in range(4):
        start = 0
        for i in range(1, speeds + 1):
            if i < speeds and eig["modes"][i][k] == eig["modes"][start][k]:
                continue
            run = 0
            for j in range(start, min(i + 1, speeds)):
                if eig["eigenvalue_sigmas"][j][k][0] is None:
                    count += run > 1
                    run = 0
                else:
                    run += 1
            count += run > 1
            start = i
    return count


BARS = """
return [...document.querySelectorAll(`#${arguments[0]} rect.budget-bar`)].map((r) => [
  r.dataset.measurement, Number(r.dataset.share), r.classList.contains("budget-rest"),
  Number(r.getAttribute("width"))]);
"""


def test_a_measured_bicycle_shows_its_uncertainty(driver, server):
    """Browser's bench measurements uploaded: the critical speeds with their σ and what it
    rests on, Re λ ± σ shaded, the budget as bars; the σ survive a change of the speeds; a
    preset afterwards shows none of it."""
    ready(driver, server)
    idle(driver)
    driver.get_log("browser")
    driver.find_element(By.ID, "upload").send_keys(str(MEASURED))
    WebDriverWait(driver, 20).until(lambda d: text(d, "bicycle-name") == "Browser")
    WebDriverWait(driver, 20).until(lambda d: d.find_element(By.ID, "budget-card").is_displayed())
    idle(driver)
    spec = {"file": {"name": MEASURED.name, "text": MEASURED.read_text()}}
    theirs = post(server, "/api/eig", {"bicycle": spec, "speeds": "0:10:0.01", "budget": True})
    assert theirs["method"] == "first-order"
    for name in ["weave", "capsize"]:
        shown = text(driver, f"{name}-speed")
        value, sigma = theirs[f"{name}_speed"], theirs[f"{name}_speed_sigma"]
        assert "±" in shown, shown
        assert shown == with_sigma(value, sigma), shown
        v, s = (float(x) for x in shown.removesuffix(" m/s").split(" ± "))
        assert abs(v - value) < 1e-3 and abs(s - sigma) <= 0.05 * sigma, (shown, value, sigma)
    assert text(driver, "weave-speed") == "4.195 ± 0.045 m/s"
    note = text(driver, "uncertainty-note")
    assert "first-order" in note and theirs["basis"] in note and "thinner than the lines" in note, note
    # The bands: one per run of each column, in its mode's colour, under the lines.
    bands = driver.find_elements(By.CSS_SELECTOR, "#eig-plot polygon.sigma-band")
    assert len(bands) == band_count(theirs) > 0
    for band in bands:
        mode = next(c for c in band.get_attribute("class").split() if c.startswith("mode-"))
        line = driver.find_element(By.CSS_SELECTOR, f"#eig-plot polyline.{mode}")
        assert band.get_attribute("fill") == line.get_attribute("stroke")
        assert 0 < float(band.get_attribute("opacity")) < 1
    assert driver.find_elements(By.CSS_SELECTOR, "#eig-plot rect.weave-band")
    # The budget: the largest ten by name with the API's shares, the rest in one bar, in all 100 %.
    for svg, speed in [("budget-weave", "weave_speed"), ("budget-capsize", "capsize_speed")]:
        bars = driver.execute_script(BARS, svg)
        entries = theirs["budget"][speed]
        named = [(m, s) for m, s, rest, _ in bars if not rest]
        assert named == [(e["measurement"], e["share"]) for e in entries[:10]]
        assert len(bars) == 11 and bars[-1][2] and bars[-1][0] == f"{len(entries) - 10} others"
        assert abs(sum(s for _, s, _, _ in bars) - 1) < 1e-9
        widths = [b[3] for b in bars[:10]]
        assert widths == sorted(widths, reverse=True) and widths[0] > 0
    driver.save_screenshot(str(SHOTS / "measured.png"))
    # Other speeds: the bicycle keeps its file, so its σ and budget.
    driver.execute_script(
        "const e = document.getElementById('speeds'); e.value = '0:8:0.02';"
        "e.dispatchEvent(new Event('change', {bubbles: true}));")
    WebDriverWait(driver, 20).until(lambda d: d.execute_script("return window.bikeState.eig.speeds.length") == 401)
    idle(driver)
    assert "±" in text(driver, "weave-speed")
    assert driver.find_elements(By.CSS_SELECTOR, "#eig-plot polygon.sigma-band")
    assert driver.find_element(By.ID, "budget-card").is_displayed()
    # A preset: no σ, no bands, no budget.
    driver.find_element(By.CSS_SELECTOR, "#preset option[value='benchmark']").click()
    WebDriverWait(driver, 20).until(lambda d: text(d, "bicycle-name") != "Browser")
    idle(driver)
    for name in ["weave", "capsize"]:
        assert "±" not in text(driver, f"{name}-speed")
    assert not driver.find_elements(By.CSS_SELECTOR, "#eig-plot polygon.sigma-band")
    assert not driver.find_element(By.ID, "budget-card").is_displayed()
    assert not driver.find_element(By.ID, "uncertainty-note").is_displayed()
    assert console_errors(driver) == []


def test_a_shared_link_restores_the_design(driver, server):
    ready(driver, server)
    driver.find_element(By.CSS_SELECTOR, "#preset option[value='road-bike']").click()
    WebDriverWait(driver, 20).until(lambda d: d.find_element(By.ID, "geometry").is_displayed())
    idle(driver)
    move(driver, "head_angle", 71.5)
    idle(driver)
    move(driver, "rider_mass", 60)
    idle(driver)
    url = driver.current_url
    weave = text(driver, "weave-speed")
    head = driver.find_element(By.ID, "number-head_angle").get_attribute("value")
    driver.get("about:blank")
    ready(driver, url)
    idle(driver)
    assert text(driver, "weave-speed") == weave
    assert driver.find_element(By.ID, "number-head_angle").get_attribute("value") == head
    assert float(driver.find_element(By.ID, "number-rider_mass").get_attribute("value")) == 60
    # Pin it, change it, and the reference stays drawn in grey.
    driver.find_element(By.ID, "pin").click()
    move(driver, "trail", 0.09)
    idle(driver)
    assert driver.find_elements(By.CSS_SELECTOR, "#eig-plot polyline[stroke='#b0b0b0']")
    driver.find_element(By.ID, "turns-run").click()
    WebDriverWait(driver, 60).until(lambda d: d.find_elements(By.CSS_SELECTOR, "#turns-lean polyline"))
    driver.find_element(By.ID, "sim-run").click()
    WebDriverWait(driver, 30).until(lambda d: d.find_elements(By.CSS_SELECTOR, "#path-plot polyline"))
    driver.save_screenshot(str(SHOTS / "compare.png"))
    assert console_errors(driver) == []


# Every label's text boxes (the glyphs, not the label's own box, which holds its input)
# against every visible control's box: a label must not run under a slider, a number box, a
# list or a button. Text boxes come from a Range over the label's text nodes. And no control
# may stick out of a scrolling panel, half hidden.
OVERLAPS = """
const shown = (e) => {
  const r = e.getBoundingClientRect();
  return r.width > 0 && r.height > 0 && getComputedStyle(e).visibility !== "hidden";
};
const controls = [...document.querySelectorAll("input, select, button, textarea")]
  .filter((e) => e.type !== "file" && e.type !== "hidden" && shown(e));
const meets = (a, b) =>
  a.left < b.right - 0.5 && b.left < a.right - 0.5 && a.top < b.bottom - 0.5 && b.top < a.bottom - 0.5;
const found = [];
for (const label of document.querySelectorAll("label")) {
  if (!shown(label)) continue;
  const walker = document.createTreeWalker(label, NodeFilter.SHOW_TEXT);
  for (let node = walker.nextNode(); node; node = walker.nextNode()) {
    if (!node.textContent.trim()) continue;
    const range = document.createRange();
    range.selectNodeContents(node);
    for (const box of range.getClientRects()) {
      for (const control of controls) {
        if (meets(box, control.getBoundingClientRect())) {
          found.push(`"${node.textContent.trim()}" runs under #${control.id || control.tagName}`);
        }
      }
    }
  }
}
// And no control hidden in part by a scrolling panel it overflows.
for (const control of controls) {
  const r = control.getBoundingClientRect();
  for (let a = control.parentElement; a; a = a.parentElement) {
    const style = getComputedStyle(a);
    if (style.overflowX === "visible" || a === document.body || a === document.documentElement) continue;
    const box = a.getBoundingClientRect();
    if (r.left < box.left - 0.5 || r.right > box.left + a.clientWidth + 0.5) {
      found.push(`#${control.id || control.tagName} overflows #${a.id || a.tagName}`);
    }
  }
}
return found;
"""


def test_labels_stay_clear_of_their_controls_at_the_narrowest_width(driver, server):
    """At 1,280 px, the narrowest width the page supports, with every panel of the road bike
    shown (its geometric sliders and the benchmark parameters)."""
    driver.set_window_size(1280, 1900)
    try:
        ready(driver, server)
        driver.find_element(By.CSS_SELECTOR, "#preset option[value='road-bike']").click()
        WebDriverWait(driver, 20).until(lambda d: d.find_element(By.ID, "geometry").is_displayed())
        idle(driver)
        labels = driver.execute_script("return document.querySelectorAll('label').length")
        assert labels >= 15, labels
        assert driver.execute_script(OVERLAPS) == []
        driver.save_screenshot(str(SHOTS / "narrowest.png"))
    finally:
        driver.set_window_size(1500, 1900)


# The points of every polyline of a plot against its frame: a curve leaving the axes is cut
# at their edge, not drawn outside them under a clip mask.
OUTSIDE_FRAME = """
const svg = document.getElementById(arguments[0]);
const frame = svg.querySelector("rect.frame");
const [x, y, w, h] = ["x", "y", "width", "height"].map((k) => Number(frame.getAttribute(k)));
const outside = [];
for (const line of svg.querySelectorAll("polyline")) {
  for (const pair of line.getAttribute("points").trim().split(/\\s+/)) {
    const [px, py] = pair.split(",").map(Number);
    if (px < x - 0.1 || px > x + w + 0.1 || py < y - 0.1 || py > y + h + 0.1) outside.push(pair);
  }
}
return outside;
"""


def test_the_linear_companion_ends_where_it_leaves_the_axes(driver, server):
    """Below the weave speed the linear model's weave grows past the nonlinear run's axes: it
    is drawn up to the axes' edge and no further, and the plot says when it left."""
    ready(driver, server)
    driver.find_element(By.CSS_SELECTOR, "#preset option[value='road-bike']").click()
    WebDriverWait(driver, 20).until(lambda d: d.find_element(By.ID, "geometry").is_displayed())
    idle(driver)
    driver.find_element(By.ID, "sim-run").click()
    WebDriverWait(driver, 30).until(lambda d: d.find_elements(By.CSS_SELECTOR, "#sim-plot polyline"))
    assert driver.execute_script(OUTSIDE_FRAME, "sim-plot") == []
    # The page's run, asked of the API again: the companion stops at its first sample
    # outside the nonlinear run's range of angles (the plot's y range, padded by 5 %).
    import math
    import urllib.request
    body = json.dumps({"bicycle": "road-bike", "speed": 4.6, "lean_rate": 0.5, "duration": 10,
                       "linear": True, "trajectory": True}).encode()
    request = urllib.request.Request(server.rstrip("/") + "/api/sim", data=body,
                                     headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(request) as reply:
        t = json.loads(reply.read())["trajectory"]
    angles = [math.degrees(v) for v in t["lean"] + t["steer"]]
    lo, hi = min(angles), max(angles)
    lo, hi = lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo)
    linear = t["linear"]
    exit_time = next(s for s, a, b in zip(linear["time"], linear["lean"], linear["steer"])
                     if not (lo <= math.degrees(a) <= hi and lo <= math.degrees(b) <= hi))
    note = driver.find_element(By.CSS_SELECTOR, "#sim-plot text.linear-exit").text
    assert note == f"linear model leaves the axes at {exit_time:.2f} s", note
    assert console_errors(driver) == []
