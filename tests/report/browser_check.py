#!/usr/bin/python3
"""The HTML report of `stray run` in a real browser (issue 17).

    /usr/bin/python3 tests/report/browser_check.py STRAY [--scratch DIR] [--report DIR] [--self-test]

Runs `stray run` of the default scenario (assets/scenarios/starmapper.toml, as
scripts/run_default.sh does; about 15 s on 2 cores, so the real default run is used, not a
reduced one) into a scratch folder, opens its report.html in Debian's headless Chromium through
selenium + chromedriver at a laptop window size (1366 x 768), and checks:

  images      every <img> has loaded (complete and naturalWidth > 0);
  console     the browser console has no SEVERE entry;
  answers     the "Answers" table (the first table, after <h2>Answers</h2>, built in
              study/report.cpp build_document) is displayed, starts inside the first viewport
              with its first answer row wholly on the first screen, and has no empty cell;
  links       the page refers to nothing outside its folder (see check_links for what is allowed);
  screenshot  `chromium --headless --screenshot` of the first screen is a non-blank PNG.

--self-test then breaks copies of the report one way per check (an <img> with a bad src, a
<script>console.error</script>, no answers table, an image beside and one outside the folder, a
page that paints nothing) and fails unless each copy fails the check it was broken for and
passes the real report. --report DIR checks an existing report folder instead of running stray.

Chromium runs with the flags this machine needs (no sandbox as root, no GPU, no background
networking, no host name resolution, so it makes no network connection), a fresh --user-data-dir
in the scratch folder that is also its $HOME (removed after each start), and the scratch folder
is a new temporary one removed at the end (unless --scratch DIR or --keep is given).
Exit status 0 when every check passes, 1 otherwise.
"""

import argparse
import html.parser
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.parse

CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"
WIDTH, HEIGHT = 1366, 768
CHROMIUM_FLAGS = [
    "--headless",
    "--no-sandbox",  # root in CI
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    # no host name resolves, so not even a DNS query leaves the machine (a report that asks for
    # a network resource then fails the console check as well as the links check)
    "--host-resolver-rules=MAP * ~NOTFOUND",
    "--disable-default-apps",
    "--disable-extensions",
    "--hide-scrollbars",
    f"--window-size={WIDTH},{HEIGHT}",
]
CHECKS = ["images", "console", "answers", "links", "screenshot"]
REPO = pathlib.Path(__file__).resolve().parents[2]


# ---------------------------------------------------------------------------------------------
# links: every reference in the HTML text, checked without a browser.

class _Refs(html.parser.HTMLParser):
    """Collects (tag, attribute, value) of every attribute that can name a resource, and the
    bodies of <style> elements and style="" attributes (for CSS url(...) and @import)."""

    URL_ATTRS = {"src", "href", "srcset", "poster", "data", "action", "formaction", "background",
                 "cite", "longdesc", "manifest", "xlink:href", "ping"}

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.refs = []
        self.css = []
        self._in_style = False

    def handle_starttag(self, tag, attrs):
        for name, value in attrs:
            if value is None:
                continue
            if name in self.URL_ATTRS:
                values = [v.strip().split()[0] for v in value.split(",") if v.strip()] if name == "srcset" else [value]
                self.refs.extend((tag, name, v) for v in values)
            elif name == "style":
                self.css.append((tag, value))
            elif tag == "meta" and name == "content" and "url=" in value.lower():  # <meta http-equiv=refresh>
                self.refs.append((tag, "content", value.split("=", 1)[1].strip()))
        self._in_style = tag == "style"

    def handle_endtag(self, tag):
        if tag == "style":
            self._in_style = False

    def handle_data(self, data):
        if self._in_style:
            self.css.append(("style", data))


def _css_urls(css):
    import re
    out = re.findall(r"url\(\s*['\"]?([^'\")]*)['\"]?\s*\)", css)
    out += re.findall(r"@import\s+['\"]([^'\"]+)['\"]", css)
    return out


def check_links(report_dir, html_text):
    """Allowed: data: URIs (the figures are embedded, docs/cli.md "Outputs of stray run");
    fragments (#...); relative paths that resolve to an existing file inside the report folder
    (a figure PNG beside report.html, say); http(s) links only as <a href> (a link the reader may
    follow is not needed to display the page). Anything else fails: absolute paths, file:,
    protocol-relative //host, ../ out of the folder, a missing file, http(s) in src/<link>/CSS
    (it would be fetched to display the page), javascript: and other schemes."""
    parser = _Refs()
    parser.feed(html_text)
    refs = list(parser.refs)
    for where, css in parser.css:
        refs.extend((where, "css url", u) for u in _css_urls(css))
    root = pathlib.Path(report_dir).resolve()
    bad = []
    counts = {"data": 0, "fragment": 0, "relative": 0, "external link": 0}
    for tag, attr, value in refs:
        v = value.strip()
        shown = f"<{tag} {attr}=\"{v[:60]}{'…' if len(v) > 60 else ''}\">"
        parts = urllib.parse.urlsplit(v)
        scheme = parts.scheme.lower()
        if scheme == "data":
            counts["data"] += 1
        elif v.startswith("#"):
            counts["fragment"] += 1
        elif scheme in ("http", "https"):
            if tag == "a" and attr == "href":
                counts["external link"] += 1
            else:
                bad.append(f"{shown}: fetched from the network to display the page")
        elif scheme or v.startswith("//"):
            bad.append(f"{shown}: scheme '{scheme or '//'}' is not inside the report folder")
        elif v == "":
            bad.append(f"{shown}: empty reference")
        elif v.startswith("/") or v.startswith("\\"):
            bad.append(f"{shown}: absolute path, outside the report folder")
        else:
            target = (root / urllib.parse.unquote(parts.path)).resolve()
            if root != target and root not in target.parents:
                bad.append(f"{shown}: points outside the report folder ({target})")
            elif not target.is_file():
                bad.append(f"{shown}: no such file in the report folder")
            else:
                counts["relative"] += 1
    summary = ", ".join(f"{n} {k}" for k, n in counts.items())
    if bad:
        return False, f"{len(bad)} reference(s) outside the folder ({summary} allowed): " + "; ".join(bad)
    return True, f"{len(refs)} reference(s), all inside the folder: {summary}"


# ---------------------------------------------------------------------------------------------
# the browser checks: images, console, answers (selenium + chromedriver).

def _browser_env(home):
    """Chromium writes its crash-reporter folder under $HOME/.config/chromium and dconf state
    under $HOME/.cache, whatever --user-data-dir says: give it a home in the scratch folder."""
    env = dict(os.environ)
    env.update(HOME=home, XDG_CONFIG_HOME=os.path.join(home, ".config"), XDG_CACHE_HOME=os.path.join(home, ".cache"))
    return env


def _driver(user_data_dir):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for f in CHROMIUM_FLAGS + [f"--user-data-dir={user_data_dir}"]:
        options.add_argument(f)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    service = Service(CHROMEDRIVER, log_path=os.devnull, env=_browser_env(user_data_dir))
    return webdriver.Chrome(service=service, options=options)


IMAGES_JS = """
return Array.from(document.images).map((im, i) => ({
  index: i, complete: im.complete, w: im.naturalWidth, h: im.naturalHeight,
  alt: im.getAttribute('alt') || '', src: (im.getAttribute('src') || '').slice(0, 60)}));
"""

ANSWERS_JS = """
const h = Array.from(document.querySelectorAll('h2')).find(e => e.textContent.trim() === 'Answers');
if (!h) return {error: 'no <h2>Answers</h2> heading'};
const t = h.nextElementSibling;
if (!t || t.tagName !== 'TABLE') return {error: 'the element after <h2>Answers</h2> is ' + (t ? '<' + t.tagName.toLowerCase() + '>' : 'nothing') + ', not a table'};
const r = t.getBoundingClientRect();
const rows = Array.from(t.rows);
const first = rows.length > 1 ? rows[1].getBoundingClientRect() : null;
return {table: t, top: r.top, bottom: r.bottom, left: r.left, right: r.right, width: r.width, height: r.height,
        inner_height: window.innerHeight, inner_width: window.innerWidth, scroll_y: window.scrollY,
        first_row_bottom: first ? first.bottom : null,
        rows: rows.map(row => Array.from(row.cells).map(c => c.textContent.trim()))};
"""


def browser_checks(report_dir, scratch):
    """images, console and answers of report_dir/report.html, in one Chromium session."""
    results = {}
    user_data = tempfile.mkdtemp(prefix="chromium-profile.", dir=scratch)
    driver = None
    try:
        driver = _driver(user_data)
        driver.set_page_load_timeout(120)
        url = pathlib.Path(report_dir, "report.html").resolve().as_uri()
        driver.get(url)
        # the load event has fired (images included); give image decoding and late console
        # messages a moment.
        deadline = time.time() + 10
        while time.time() < deadline and driver.execute_script(
                "return document.readyState !== 'complete' || Array.from(document.images).some(i => !i.complete)"):
            time.sleep(0.2)
        time.sleep(0.5)

        imgs = driver.execute_script(IMAGES_JS)
        broken = [i for i in imgs if not i["complete"] or i["w"] <= 0]
        if not imgs:
            results["images"] = (False, "the page has no <img> at all (the report's figures are missing)")
        elif broken:
            results["images"] = (False, f"{len(broken)} of {len(imgs)} image(s) broken: " + "; ".join(
                f"#{i['index']} alt=\"{i['alt'][:70]}\" src=\"{i['src']}…\" (complete={i['complete']}, "
                f"naturalWidth={i['w']})" for i in broken))
        else:
            results["images"] = (True, f"{len(imgs)} image(s) loaded: " + ", ".join(f"{i['w']}x{i['h']}" for i in imgs))

        log = driver.get_log("browser")
        severe = [e for e in log if e.get("level") == "SEVERE"]
        if severe:
            results["console"] = (False, f"{len(severe)} SEVERE console entr{'y' if len(severe) == 1 else 'ies'}: "
                                  + "; ".join(e.get("message", "")[:200] for e in severe))
        else:
            results["console"] = (True, f"no SEVERE entry ({len(log)} console entr{'y' if len(log) == 1 else 'ies'} in all)")

        a = driver.execute_script(ANSWERS_JS)
        if "error" in a:
            results["answers"] = (False, a["error"])
        else:
            problems = []
            if not a["table"].is_displayed():
                problems.append("the table is not displayed")
            if a["width"] <= 0 or a["height"] <= 0:
                problems.append(f"the table has no size ({a['width']:.0f} x {a['height']:.0f})")
            if not (0 <= a["top"] < a["inner_height"]):
                problems.append(f"its top {a['top']:.0f} px is outside the first viewport (0..{a['inner_height']})")
            if a["first_row_bottom"] is None:
                problems.append("it has no answer row")
            elif a["first_row_bottom"] > a["inner_height"]:
                problems.append(f"its first answer row ends at {a['first_row_bottom']:.0f} px, below the first "
                                f"screen ({a['inner_height']} px)")
            if a["right"] > a["inner_width"] + 1:
                problems.append(f"it runs off the right edge ({a['right']:.0f} > {a['inner_width']} px)")
            empty = [(r, c) for r, row in enumerate(a["rows"]) for c, cell in enumerate(row) if not cell]
            if empty:
                problems.append(f"empty cell(s) at (row, column) {empty}")
            if any(len(row) != 2 for row in a["rows"]):
                problems.append("a row without the two cells question, answer: " + str([len(r) for r in a["rows"]]))
            if problems:
                results["answers"] = (False, "the Answers table: " + "; ".join(problems))
            else:
                results["answers"] = (True, f"{len(a['rows']) - 1} answer rows, top {a['top']:.0f} px, first answer "
                                      f"row ends at {a['first_row_bottom']:.0f} px, the table at {a['bottom']:.0f} px, "
                                      f"of a {a['inner_width']}x{a['inner_height']} viewport")
    except Exception as e:  # a browser that does not start fails every browser check, loudly
        for name in ("images", "console", "answers"):
            results.setdefault(name, (False, f"the browser failed: {type(e).__name__}: {e}"))
    finally:
        if driver is not None:
            driver.quit()
        shutil.rmtree(user_data, ignore_errors=True)
    return results


# ---------------------------------------------------------------------------------------------
# screenshot: `chromium --headless --screenshot` of the first screen, decoded and looked at.

def check_screenshot(report_dir, scratch, png):
    user_data = tempfile.mkdtemp(prefix="chromium-profile.", dir=scratch)
    try:
        if os.path.exists(png):
            os.remove(png)
        url = pathlib.Path(report_dir, "report.html").resolve().as_uri()
        cmd = [CHROMIUM] + CHROMIUM_FLAGS + [f"--user-data-dir={user_data}", f"--screenshot={png}", url]
        p = subprocess.run(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           timeout=180, text=True, env=_browser_env(user_data))
        if not os.path.isfile(png):
            return False, f"chromium --screenshot wrote no PNG (exit {p.returncode}): {p.stdout[-500:]}"
    except subprocess.TimeoutExpired:
        return False, "chromium --screenshot did not finish within 180 s"
    finally:
        shutil.rmtree(user_data, ignore_errors=True)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image
    import numpy as np

    img = matplotlib.image.imread(png)  # float in [0, 1], H x W x (3|4)
    h, w = img.shape[:2]
    if (w, h) != (WIDTH, HEIGHT):
        return False, f"{png}: {w}x{h}, not the {WIDTH}x{HEIGHT} first screen"
    rgb = np.round(img[..., :3] * 255).astype(np.uint8).reshape(-1, 3)
    colours, counts = np.unique(rgb, axis=0, return_counts=True)
    background = colours[counts.argmax()]
    share = 1.0 - counts.max() / counts.sum()
    # The first screen holds the title, the provenance line and the Answers table: several % of
    # its pixels are text, borders and the grey header row. A blank page has one colour.
    if len(colours) < 2 or share < 0.01:
        return False, (f"{png} is blank: {len(colours)} colour(s), {100 * share:.3f} % of the pixels differ from the "
                       f"background {tuple(int(c) for c in background)}")
    return True, (f"{png}: {w}x{h}, {os.path.getsize(png)} bytes, {len(colours)} colours, {100 * share:.1f} % of "
                  f"the pixels off the background {tuple(int(c) for c in background)}")


# ---------------------------------------------------------------------------------------------

def check_report(report_dir, scratch, label="report"):
    html_path = pathlib.Path(report_dir, "report.html")
    text = html_path.read_text(encoding="utf-8")
    results = browser_checks(report_dir, scratch)
    results["links"] = check_links(report_dir, text)
    results["screenshot"] = check_screenshot(report_dir, scratch, os.path.join(scratch, f"{label}-first-screen.png"))
    return results


def print_results(label, results):
    for name in CHECKS:
        ok, msg = results[name]
        print(f"  [{'ok' if ok else 'FAIL'}] {name}: {msg}", flush=True)


# Each break is (name, the check it must fail, a function of (report folder, html text) -> text).
def _insert_after_body(text, snippet):
    i = text.index("<body>") + len("<body>")
    return text[:i] + snippet + text[i:]


def _drop_answers_table(text):
    i = text.index("<h2>Answers</h2>")
    j = text.index("<table>", i)
    k = text.index("</table>", j) + len("</table>")
    return text[:j] + text[k:]


def _outside_refs(d, text):
    # a PNG beside the report is allowed and one outside the folder is not
    shutil.copy(os.path.join(d, "pst.png") if os.path.exists(os.path.join(d, "pst.png")) else __file__,
                os.path.join(d, "beside.png"))
    outside = os.path.join(os.path.dirname(d), "outside.png")
    shutil.copy(os.path.join(d, "beside.png"), outside)
    return text.replace("</body>", '<p><img alt="beside" src="beside.png"><img alt="outside" src="../outside.png">'
                        '<a href="https://example.org/">a link to follow is allowed</a></p></body>')


BREAKS = [
    ("bad <img> src", "images",
     lambda d, t: t.replace("</body>", '<img alt="deliberately broken" src="data:image/png;base64,AAAA"></body>')),
    ("console.error", "console", lambda d, t: _insert_after_body(t, "<script>console.error('x')</script>")),
    ("no Answers table", "answers", lambda d, t: _drop_answers_table(t)),
    ("Answers table below the first screen", "answers",
     lambda d, t: t.replace("<h2>Answers</h2>", '<div style="height:2000px"></div><h2>Answers</h2>', 1)),
    ("a file outside the folder", "links", _outside_refs),
    ("a stylesheet from the network", "links",
     lambda d, t: t.replace("</head>", '<link rel="stylesheet" href="https://example.org/x.css"></head>', 1)),
    ("a page that paints nothing", "screenshot",
     lambda d, t: t.replace("</head>", "<style>body *{visibility:hidden}</style></head>", 1)),
]


def self_test(report_dir, scratch, real_results):
    failures = []
    if not all(ok for ok, _ in real_results.values()):
        failures.append("the real report does not pass, so the breaks prove nothing")
    for n, (name, must_fail, brk) in enumerate(BREAKS):
        broken_parent = os.path.join(scratch, f"broken-{n}")
        broken = os.path.join(broken_parent, "report")
        shutil.copytree(report_dir, broken)
        html_path = pathlib.Path(broken, "report.html")
        html_path.write_text(brk(broken, html_path.read_text(encoding="utf-8")), encoding="utf-8")
        print(f"self-test: broken copy '{name}' (must fail '{must_fail}')", flush=True)
        results = check_report(broken, scratch, label=f"broken-{n}")
        print_results(name, results)
        failed = [c for c in CHECKS if not results[c][0]]
        if must_fail not in failed:
            failures.append(f"'{name}': the {must_fail} check passed")
        else:
            print(f"  -> as expected, '{must_fail}' failed (failed: {', '.join(failed)})", flush=True)
        shutil.rmtree(broken_parent, ignore_errors=True)
    return failures


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("stray", help="the stray executable (unused with --report)")
    ap.add_argument("--scratch", help="scratch folder (default: a new temporary one, removed at the end)")
    ap.add_argument("--keep", action="store_true", help="keep the scratch folder (report, screenshots)")
    ap.add_argument("--report", help="check this existing report folder instead of running stray")
    ap.add_argument("--self-test", action="store_true", help="also break copies of the report and expect each check to fail")
    args = ap.parse_args()

    own_scratch = args.scratch is None
    scratch = tempfile.mkdtemp(prefix="stray-browser-check.") if own_scratch else os.path.abspath(args.scratch)
    os.makedirs(scratch, exist_ok=True)
    started = time.time()
    try:
        if args.report:
            report_dir = os.path.abspath(args.report)
        else:
            report_dir = os.path.join(scratch, "out")
            cmd = [os.path.abspath(args.stray), "run", str(REPO / "assets/scenarios/starmapper.toml"), "--out", report_dir,
                   "--quiet"]
            t0 = time.time()
            p = subprocess.run(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            print(f"browser_check: {' '.join(cmd)}: exit {p.returncode} in {time.time() - t0:.1f} s", flush=True)
            if p.returncode != 0:
                print(p.stdout[-2000:], p.stderr[-4000:], sep="\n", file=sys.stderr)
                return 1
        print(f"browser_check: {report_dir}/report.html in {CHROMIUM} ({WIDTH}x{HEIGHT})", flush=True)
        results = check_report(report_dir, scratch)
        print_results("report", results)
        failures = [f"{c}: {results[c][1]}" for c in CHECKS if not results[c][0]]
        if args.self_test:
            failures += [f"self-test: {f}" for f in self_test(report_dir, scratch, results)]
        print(f"browser_check: {'FAILED' if failures else 'passed'} in {time.time() - started:.1f} s", flush=True)
        for f in failures:
            print(f"browser_check: FAIL {f}", file=sys.stderr)
        return 1 if failures else 0
    finally:
        if own_scratch and not args.keep:
            shutil.rmtree(scratch, ignore_errors=True)
        elif args.keep or not own_scratch:
            print(f"browser_check: scratch kept in {scratch}")


if __name__ == "__main__":
    sys.exit(main())
