"""report.html in a real browser (headless Chromium): every image decodes and nothing is logged
as an error, with all network access blocked.

A copy of the page gets a probe script at the very top of <head>: it records window errors
(including failed resource loads, caught in the capture phase) and console.error calls, and on
load writes them with each <img>'s naturalWidth into a <pre> that ``--dump-dom`` prints. Skipped
when no Chromium is installed (CI installs Debian's ``chromium``, see .ci/run). The rendered
page also shows no rounding noise (no table cell holds a number below 1e-12 in magnitude other
than 0) and every figure has its caption (issue 11).
"""

from __future__ import annotations

import html
import json
import re
import shutil
import subprocess

import pytest

from freewing.rendering.markup import NOISE_FLOOR

BROWSERS = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")

PROBE = """<script>
window.__errors = [];
window.addEventListener("error", function (e) {
  var t = e.target && (e.target.src || e.target.href);
  window.__errors.push("error: " + (e.message || ("failed to load " + t)));
}, true);
var __ce = console.error;
console.error = function () {
  window.__errors.push("console.error: " + Array.prototype.join.call(arguments, " "));
  __ce.apply(console, arguments);
};
window.addEventListener("load", function () {
  var p = document.createElement("pre");
  p.id = "__probe";
  p.textContent = JSON.stringify({
    images: Array.prototype.map.call(document.images, function (i) {
      return {width: i.naturalWidth, height: i.naturalHeight}; }),
    cells: Array.prototype.map.call(document.querySelectorAll("td, th"), function (c) {
      return c.textContent; }),
    text: document.body.innerText,
    disagrees: Array.prototype.map.call(document.querySelectorAll("span.disagrees"),
      function (d) { var c = d.closest("td, li, p") || d.parentElement;
        var w = c.querySelector(".why"); return w ? w.textContent : ""; }),
    figures: Array.prototype.map.call(document.querySelectorAll("figure"), function (f) {
      var c = f.querySelector("figcaption");
      return {images: f.querySelectorAll("img").length, caption: c ? c.textContent : ""}; }),
    errors: window.__errors});
  document.body.appendChild(p);
});
</script>"""


def browser() -> str:
    for name in BROWSERS:
        path = shutil.which(name)
        if path:
            return path
    pytest.skip("no Chromium found (install Debian's 'chromium' package; CI does)")


@pytest.fixture(scope="module")
def report(reproduced):
    return reproduced / "report.html"


def test_report_renders_every_image_without_errors(report, tmp_path):
    exe = browser()
    page = report.read_text(encoding="utf-8")
    n_images = page.count("<img ")
    assert n_images >= 8
    probed = tmp_path / "probed.html"
    probed.write_text(page.replace("<head>", "<head>" + PROBE, 1), encoding="utf-8")
    cmd = [exe, "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
           "--disable-component-update", "--disable-sync", "--no-first-run",
           "--host-resolver-rules=MAP * ~NOTFOUND", f"--user-data-dir={tmp_path / 'profile'}",
           "--virtual-time-budget=10000", "--dump-dom", probed.as_uri()]  # fmt: skip
    # hang guard: one page rendered headless (seconds)
    dom = subprocess.run(cmd, capture_output=True, text=True, timeout=900).stdout
    found = re.search(r'<pre id="__probe">(.*?)</pre>', dom, re.S)
    assert found, f"the probe did not run; DOM starts {dom[:300]!r}"
    probe = json.loads(html.unescape(found.group(1)))
    assert probe["errors"] == []
    assert len(probe["images"]) == n_images
    assert all(img["width"] > 0 and img["height"] > 0 for img in probe["images"]), probe
    noise = [c for c in probe["cells"] for x in NUMBER.findall(c.replace("−", "-"))
             if 0.0 < abs(float(x)) < NOISE_FLOOR]  # fmt: skip
    assert noise == []
    assert probe["figures"] and all(f["images"] == 1 and len(f["caption"].split()) >= 5
                                    for f in probe["figures"]), probe["figures"]
    assert sum(f["images"] for f in probe["figures"]) == n_images
    # issue 22: no raw results key in the visible text, and a reason beside every "disagrees"
    assert raw_keys(probe["text"]) == []
    assert probe["disagrees"] and all(len(w.split()) >= 4 for w in probe["disagrees"]), \
        [w for w in probe["disagrees"] if len(w.split()) < 4]


#: A token with an underscore: a results key (residual_late_g) or a symbol (n_z).
SNAKE = re.compile(r"(?<![/\w.-])[A-Za-z][A-Za-z0-9]*(?:_[A-Za-z0-9]+)+(?![\w/-]|\.\w)")
#: Symbols written with an underscore: one or two letters, then a short subscript (n_z, C_m0,
#: dn_z, n_trim, L_gust), or these.
SYMBOL = re.compile(r"[A-Za-zθαγδ]{1,2}_[A-Za-z0-9]{1,5}")


def raw_keys(text: str) -> list[str]:
    """The underscore tokens of ``text`` that are not symbols, not in a file path, not code."""
    return sorted({t for t in SNAKE.findall(text) if not SYMBOL.fullmatch(t)})


def test_raw_keys_are_found_and_symbols_are_not():
    text = ("std n y g σ n_y residual_late_g C_m0 dn_z figures/step_elevator.png "
            "data/payload_psd.csv var_all hinge_damping n_trim")
    assert raw_keys(text) == ["hinge_damping", "residual_late_g", "var_all"]


#: A decimal number, possibly with an exponent ("4.1e-18", "-0.5", "3").
NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def test_the_number_pattern_sees_noise():
    cells = ["4.1e-18 rad", "0", "−6e-13 ± 0j", "1.5e-07 g²", "doubles in 328.7 s"]
    found = [float(x) for c in cells for x in NUMBER.findall(c.replace("−", "-"))]
    assert [x for x in found if 0 < abs(x) < NOISE_FLOOR] == [4.1e-18, -6e-13]
