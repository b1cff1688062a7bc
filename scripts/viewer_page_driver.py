#!/usr/bin/env python3
"""Opens the official Rerun web viewer in headless Chromium for tests/viewer_page.rs.

Starts Chromium headless with the DevTools protocol over a pipe (the `Cdp` class of
web_page_driver.py) and, for each colour scheme of --themes in turn (`prefers-color-scheme`, which
the viewer follows), opens URL and then, every INTERVAL seconds, takes a screenshot
OUT/THEME-K.png and prints `shot THEME PATH SECONDS` on stdout (seconds since that theme's
navigation). The test reads it and answers on stdin: `more` for another screenshot, `done` for the
next theme. One browser serves all themes (a tab each), so the viewer's WebAssembly comes from its cache. Exits 0
after the last `done`, 2 on a timeout or a browser failure. Writes OUT/driver.json: the browser's
version and the page's console messages.

(Chromium's own `--screenshot` mode is not used: with `--virtual-time-budget=5000` it wrote its
picture after 8.7 s here, showing the viewer's "Loading Application Bundle… 100%" page, before
the viewer's WebAssembly had drawn anything.)
"""
import argparse
import json
import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from web_page_driver import Cdp, Page, console_messages  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--url", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--chromium", default="chromium")
    ap.add_argument("--themes", default="light,dark")
    ap.add_argument("--interval", type=float, default=3.0)
    ap.add_argument("--timeout", type=float, default=200)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    profile = tempfile.mkdtemp(prefix="gearscope-viewer-")
    cdp = Cdp(
        a.chromium,
        [
            "--headless",
            "--no-sandbox",
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            "--window-size=1280,800",
            "--force-device-scale-factor=1",
            "--no-first-run",
            "--no-default-browser-check",
            f"--user-data-dir={profile}",
            "about:blank",
        ],
    )
    result = {"url": a.url}
    code = 2
    try:
        result["browser"] = cdp.send("Browser.getVersion")
        deadline = time.time() + a.timeout
        for theme in a.themes.split(","):
            # A fresh tab per theme: navigating the viewer's tab again detaches its session.
            page = Page(cdp)
            page.send(
                "Emulation.setEmulatedMedia",
                {"features": [{"name": "prefers-color-scheme", "value": theme}]},
            )
            t0 = time.time()
            page.send("Page.navigate", {"url": a.url})
            k = 0
            while True:
                if time.time() > deadline:
                    raise TimeoutError(f"no answer `done` for {theme} within {a.timeout} s")
                time.sleep(a.interval)
                page.pump_events()
                path = os.path.join(a.out, f"{theme}-{k}.png")
                page.screenshot(path)
                print(f"shot {theme} {path} {time.time() - t0:.1f}", flush=True)
                k += 1
                if sys.stdin.readline().strip() == "done":
                    break
            page.send("Page.close")
        code = 0
    except (TimeoutError, RuntimeError, KeyError) as e:
        result["failure"] = f"{type(e).__name__}: {e}"
    finally:
        result["console"] = console_messages(cdp)
        cdp.close()
    with open(os.path.join(a.out, "driver.json"), "w") as f:
        json.dump(result, f, indent=1)
    if code:
        print(result.get("failure"), file=sys.stderr)
    sys.exit(code)


if __name__ == "__main__":
    main()
