"""The report and the notebook pages as a reader opens them: headless Chromium at 800 and 1280 px, and printed.

Chromium is driven over its DevTools protocol (``websockets`` is pinned in
requirements.lock) with every network route closed: a proxy on a dead port and
a host resolver that resolves nothing.  A page fails on a table, figure, image,
claim block or code block that reaches beyond the page or needs sideways
scrolling, on an image that did not decode, and on any request that is not to
a local file or an inline ``data:`` URI (code blocks may scroll sideways, as code does).  Printing is checked with the print
media emulated at the width of an A4 page's text: the claim blocks keep
their unit, verdict and note, inside the page.

Set ``QCAR_BROWSER_SHOTS=<folder>`` to keep a screenshot of each page at
each width (the top, and the claim list of the report).
"""

from __future__ import annotations

import base64
import json
import os
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import pytest

from qcar.repro import paths

WIDTHS_PX = (800, 1280)
# A4 (210 mm) less the print style's 14 mm side margins, at the CSS 96 px per inch.
PRINT_WIDTH_PX = round((210 - 2 * 14) / 25.4 * 96)
PAGES = [paths.PAPER / "replication.html"] + sorted((paths.ROOT / "notebooks" / "executed").glob("*.html"))
LOCAL_SCHEMES = ("file:", "data:", "about:", "blob:")

ws_client = pytest.importorskip("websockets.sync.client",
                                reason="the browser test drives Chromium with the websockets package (requirements.lock)")


def _chromium() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable"):
        if shutil.which(name):
            return shutil.which(name)
    return None


# Runs inside the page; returns what the test asserts on.  A table, figure, image, claim block or formula
# "overflows" when it reaches beyond the viewport or its scroll box is wider than its visible box (a reader
# would have to scroll sideways).  Code blocks may scroll, as code does.
MEASURE = r"""
(async () => {
  await Promise.all([...document.images].map(i => i.decode().catch(() => null)));
  const vw = document.documentElement.clientWidth, out = {overflow: [], images: [], requests: [], checks: 0};
  const name = e => e.tagName.toLowerCase() + (e.id ? '#' + e.id : '') +
      (e.dataset.claim ? '[' + e.dataset.claim + ']' : '') + (e.dataset.figure ? '[' + e.dataset.figure + ']' : '');
  for (const e of document.querySelectorAll('table, figure, img, .wide, article.claim, dl, .claims, math')) {
    if (!e.getClientRects().length) continue;
    out.checks++;
    const r = e.getBoundingClientRect();
    if (r.right > vw + 1 || r.left < -1) out.overflow.push(name(e) + ` spans ${Math.round(r.left)}..${Math.round(r.right)} px of ${vw}`);
    else if (e.scrollWidth > e.clientWidth + 1 && getComputedStyle(e).overflowX !== 'visible')
      out.overflow.push(name(e) + ` scrolls sideways: ${e.scrollWidth} px content in ${e.clientWidth} px`);
  }
  if (document.documentElement.scrollWidth > vw + 1) out.overflow.push(`the page is ${document.documentElement.scrollWidth} px wide`);
  for (const i of document.images) if (!i.complete || i.naturalWidth === 0) out.images.push((i.alt || i.src).slice(0, 80));
  for (const e of performance.getEntriesByType('resource')) out.requests.push(e.name.slice(0, 120));
  out.images_total = document.images.length;
  return JSON.stringify(out);
})()
"""

PRINT_CHECK = r"""
(() => {
  const vw = document.documentElement.clientWidth, out = {missing: [], outside: [], shown_controls: [], claims: 0};
  const visible = e => e && e.getClientRects().length > 0 && getComputedStyle(e).visibility !== 'hidden';
  for (const c of document.querySelectorAll('article.claim')) {
    out.claims++;
    for (const f of ['unit', 'verdict', 'note']) {
      const e = c.querySelector(`[data-field="${f}"]`);
      if (f === 'note' && !e) continue;   // a claim without a note has none to keep
      if (!visible(e)) out.missing.push(`${c.dataset.claim}: ${f}`);
      else if (e.getBoundingClientRect().right > vw + 1) out.outside.push(`${c.dataset.claim}: ${f}`);
    }
  }
  for (const e of document.querySelectorAll('.filter, nav.toc')) if (visible(e)) out.shown_controls.push(e.className);
  return JSON.stringify(out);
})()
"""


class _DevTools:
    """A minimal synchronous DevTools client: one page target, its events kept."""

    def __init__(self, ws) -> None:
        self.ws = ws
        self.next_id, self.events = 0, []
        target = self.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        self.session = self.call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        for domain in ("Page", "Network", "Runtime"):
            self.call(f"{domain}.enable", session=True)

    def call(self, method: str, params: dict | None = None, session: bool = False, timeout_s: float = 30) -> dict:
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = self.session
        self.ws.send(json.dumps(msg))
        deadline = time.monotonic() + timeout_s
        while True:
            reply = json.loads(self.ws.recv(timeout=max(deadline - time.monotonic(), 0.1)))
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply.get("result", {})
            self.events.append(reply)

    def wait_for(self, event: str, timeout_s: float = 30) -> None:
        deadline = time.monotonic() + timeout_s
        while not any(e.get("method") == event for e in self.events):
            self.events.append(json.loads(self.ws.recv(timeout=max(deadline - time.monotonic(), 0.1))))

    def evaluate(self, script: str) -> dict:
        res = self.call("Runtime.evaluate", {"expression": script, "awaitPromise": True, "returnByValue": True},
                        session=True)
        if "exceptionDetails" in res:
            raise RuntimeError(f"script failed: {res['exceptionDetails']}")
        return json.loads(res["result"]["value"])

    def open(self, url: str, width_px: int, media: str = "screen") -> list[str]:
        """Load ``url`` at a viewport width; return every URL the page asked for."""
        self.call("Emulation.setDeviceMetricsOverride",
                  {"width": width_px, "height": 900, "deviceScaleFactor": 1, "mobile": False}, session=True)
        self.call("Emulation.setEmulatedMedia", {"media": media}, session=True)
        self.events.clear()
        self.call("Page.navigate", {"url": url}, session=True)
        self.wait_for("Page.loadEventFired")
        return [e["params"]["request"]["url"] for e in self.events if e.get("method") == "Network.requestWillBeSent"]

    def screenshot(self, path: Path, scroll_to: str | None = None) -> None:
        if scroll_to:
            self.evaluate(f"(() => {{ document.querySelector({json.dumps(scroll_to)}).scrollIntoView(); "
                          "return '{}'; })()")
        data = self.call("Page.captureScreenshot", {"format": "png"}, session=True)["data"]
        path.write_bytes(base64.b64decode(data))
        self.evaluate("(() => { window.scrollTo(0, 0); return '{}'; })()")


@pytest.fixture(scope="module")
def browser():
    exe = _chromium()
    if exe is None:
        pytest.skip("headless Chromium not found (looked for chromium, chromium-browser, google-chrome): "
                    "install the system package chromium (.ci/run does, as root with apt-get)")
    with tempfile.TemporaryDirectory() as profile:
        proc = subprocess.Popen(
            [exe, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", "--no-first-run",
             "--remote-debugging-port=0", f"--user-data-dir={profile}",
             # No network: every proxied request goes to a dead port, and no host name resolves.
             "--proxy-server=http://127.0.0.1:9", "--host-resolver-rules=MAP * ~NOTFOUND",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             "--disable-default-apps", "--disable-extensions", "about:blank"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            port_file = Path(profile) / "DevToolsActivePort"
            deadline = time.monotonic() + 30
            while not (port_file.exists() and len(port_file.read_text().splitlines()) >= 2):
                if proc.poll() is not None or time.monotonic() > deadline:
                    pytest.fail(f"{exe} did not start its DevTools endpoint (exit code {proc.poll()})")
                time.sleep(0.1)
            port, ws_path = port_file.read_text().splitlines()[:2]
            with ws_client.connect(f"ws://127.0.0.1:{port}{ws_path}", max_size=None, open_timeout=20) as ws:
                yield _DevTools(ws)
        finally:
            proc.terminate()
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()


def _shots_dir() -> Path | None:
    d = os.environ.get("QCAR_BROWSER_SHOTS")
    if not d:
        return None
    Path(d).mkdir(parents=True, exist_ok=True)
    return Path(d)


def test_pages_exist():
    assert PAGES[0].exists() and len(PAGES) >= 2, [str(p) for p in PAGES]


@pytest.mark.parametrize("width_px", WIDTHS_PX)
@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_page_reads_at_width(browser, page, width_px):
    requested = browser.open(page.resolve().as_uri(), width_px)
    m = browser.evaluate(MEASURE)
    network = [u for u in requested + m["requests"] if not u.startswith(LOCAL_SCHEMES)]
    assert not network, f"{page.name} asks the network for {network[:5]}"
    assert m["checks"] > 0, f"{page.name}: no table, figure or block was laid out"
    assert not m["images"], f"{page.name} at {width_px} px: images that did not load: {m['images'][:5]}"
    assert not m["overflow"], f"{page.name} at {width_px} px: {len(m['overflow'])} overflow(s): {m['overflow'][:8]}"
    shots = _shots_dir()
    if shots:
        browser.screenshot(shots / f"{page.stem}_{width_px}.png")
        if page.name == "replication.html":
            for part, selector in (("claims", "#claim-table"), ("errata", "#claims-not_reproduced-partially"),
                                   ("hardware", "#claims-needs_hardware"), ("figure", "#fig_4_6_sine_test figcaption"),
                                   ("norms", "#h-norms-of-the-published-designs-52"), ("limitations", "#limitations"),
                                   ("versions", "table.versions")):
                browser.screenshot(shots / f"{page.stem}_{width_px}_{part}.png", selector)


def test_report_prints_unit_verdict_and_note(browser):
    page = PAGES[0]
    browser.open(page.resolve().as_uri(), PRINT_WIDTH_PX, media="print")
    m = browser.evaluate(PRINT_CHECK)
    ledger = json.loads(paths.CLAIMS_JSON.read_text(encoding="utf-8"))
    # Every claim's full block, plus the copies in the lists by verdict (inconclusive, errata, hardware).
    assert m["claims"] >= len(ledger["claims"]), m["claims"]
    assert not m["missing"], f"printed without: {m['missing'][:8]}"
    assert not m["outside"], f"printed beyond the page: {m['outside'][:8]}"
    assert not m["shown_controls"], f"screen-only controls printed: {m['shown_controls']}"
    over = browser.evaluate(MEASURE)["overflow"]
    assert not over, f"printed layout overflows: {over[:8]}"
    shots = _shots_dir()
    if shots:
        browser.screenshot(shots / "replication_print_claims.png", "#claim-table")


def test_verdict_filter_shows_only_that_verdict(browser):
    browser.open(PAGES[0].resolve().as_uri(), WIDTHS_PX[0])
    got = browser.evaluate(r"""
    (() => {
      const list = document.getElementById('claim-table');
      list.querySelector('.filter button[data-show="needs_hardware"]').click();
      const shown = [...list.querySelectorAll('article.claim')].filter(a => a.getClientRects().length).map(a => a.dataset.claim);
      list.querySelector('.filter button[data-show="all"]').click();
      const all = [...list.querySelectorAll('article.claim')].filter(a => a.getClientRects().length).length;
      return JSON.stringify({shown, all, bar: !list.querySelector('.filter').hidden});
    })()""")
    ledger = json.loads(paths.CLAIMS_JSON.read_text(encoding="utf-8"))
    thesis = [r for r in ledger["claims"] if r["category"] == "thesis"]
    assert got["bar"]
    assert sorted(got["shown"]) == sorted(r["id"] for r in thesis if r["verdict"] == "needs_hardware")
    assert got["all"] == len(thesis)


def test_the_checks_catch_a_bad_page(browser, tmp_path):
    """The measurements themselves: a page with each fault is caught on each count."""
    bad = tmp_path / "bad.html"
    bad.write_text('<!DOCTYPE html><html><head><meta name="viewport" content="width=device-width"></head><body>'
                   '<table><tr><td style="white-space:nowrap">' + "wide cell " * 200 + '</td></tr></table>'
                   '<div class="wide" style="overflow-x:auto"><table><tr><td style="min-width:3000px">x</td></tr></table></div>'
                   '<img alt="remote" src="http://example.com/a.png"><img alt="broken" src="nosuch.png">'
                   '</body></html>', encoding="utf-8")
    requested = browser.open(bad.as_uri(), WIDTHS_PX[0])
    m = browser.evaluate(MEASURE)
    assert any(u.startswith("http://example.com/") for u in requested + m["requests"]), (requested, m["requests"])
    assert sorted(m["images"]) == ["broken", "remote"]
    assert any("spans" in o for o in m["overflow"]) and any("scrolls sideways" in o for o in m["overflow"])
