#!/usr/bin/env python3
"""Drives the web page (web/dist) in headless Chromium for tests/web_page.rs.

Serves DIST with `python3 -m http.server --bind 127.0.0.1`, starts Chromium headless with the
DevTools protocol over a pipe (--remote-debugging-pipe: no port, no WebSocket library), and:

1. loads the page (the finite-element tables shipped in DIST/tables), waits for the first
   dynamic steady state and 30 played frames, pauses through the Pause button, and takes a
   screenshot (page.png) with the page's own report (`window.gearscopeStats`) of where it drew
   the gear bodies and the contact markers;
2. clicks the *Speed sweep* tab and *Run sweep* (9 speeds), and takes a screenshot (sweep.png)
   with where the sweep's points were drawn; then clicks the highest point of the pinion-normal
   curve and waits for the live run at that speed (click-to-jump);
2b. the files, through the app's own buttons: opens the *Export* section and clicks *Export
   traces (CSV)* and *Screenshot (PNG)*, opens *Parameters* and clicks *Download TOML*; each
   download is awaited through the DevTools download events (Browser.downloadWillBegin and
   Browser.downloadProgress, saved under OUT/downloads/ by their suggested names). Then
   *Open TOML…* with the downloaded TOML's brake torque changed, chosen through the app's file
   input (Page.setInterceptFileChooserDialog: the input the app clicks reports
   Page.fileChooserOpened, and DOM.setFileInputFiles answers it), *Apply*, and the run that
   follows; then the pinion's measured-profile *browse* button with a profile CSV, *Apply*.
   Widgets are brought into view as a user would: the mouse wheel over the left panel, and its
   edge dragged wider where a row is wider than the panel;
3. loads the page again with ?tables=build (the tables built in the browser), times its first
   steady state, runs a 641-speed sweep and clicks *Cancel* once two speeds are done.

Writes OUT/result.json (stats of each step, timings, the downloads, console messages of the
page and its Worker, the clicks each button took); the assertions are in tests/web_page.rs.
Exits 2 on a timeout or a browser failure.
"""
import argparse
import base64
import fcntl
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request


class Cdp:
    """The DevTools protocol over Chromium's pipe (fd 3 in, fd 4 out; messages end with NUL)."""

    def __init__(self, chromium, args):
        to_child_r, self._w = os.pipe()
        self._r, from_child_w = os.pipe()
        # Out of the way of 3 and 4 before the child's dup2.
        to_child_r = fcntl.fcntl(to_child_r, fcntl.F_DUPFD, 10)
        from_child_w = fcntl.fcntl(from_child_w, fcntl.F_DUPFD, 10)

        def child_fds():
            os.dup2(to_child_r, 3)
            os.dup2(from_child_w, 4)

        self.proc = subprocess.Popen(
            [chromium, "--remote-debugging-pipe", *args],
            preexec_fn=child_fds,
            close_fds=False,
            stdout=subprocess.DEVNULL,
            stderr=open(os.path.join(tempfile.gettempdir(), "gearscope-chromium.log"), "w"),
        )
        os.close(to_child_r)
        os.close(from_child_w)
        self._id = 0
        self._lock = threading.Condition()
        self._replies = {}
        self.events = []
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        buf = b""
        while True:
            chunk = os.read(self._r, 1 << 16)
            if not chunk:
                with self._lock:
                    self._replies["closed"] = True
                    self._lock.notify_all()
                return
            buf += chunk
            while b"\0" in buf:
                raw, buf = buf.split(b"\0", 1)
                msg = json.loads(raw)
                with self._lock:
                    if "id" in msg:
                        self._replies[msg["id"]] = msg
                    else:
                        self.events.append(msg)
                    self._lock.notify_all()

    def send(self, method, params=None, session=None, timeout=60):
        with self._lock:
            self._id += 1
            mid = self._id
        msg = {"id": mid, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self._w, json.dumps(msg).encode() + b"\0")
        deadline = time.time() + timeout
        with self._lock:
            while mid not in self._replies:
                if "closed" in self._replies:
                    raise RuntimeError("chromium closed the DevTools pipe")
                left = deadline - time.time()
                if left <= 0:
                    raise TimeoutError(f"no reply to {method} in {timeout} s")
                self._lock.wait(left)
            reply = self._replies.pop(mid)
        if "error" in reply:
            raise RuntimeError(f"{method}: {reply['error']}")
        return reply.get("result", {})

    def close(self):
        try:
            self.send("Browser.close", timeout=10)
        except Exception:
            pass
        try:
            self.proc.wait(10)
        except subprocess.TimeoutExpired:
            self.proc.kill()


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Page:
    def __init__(self, cdp):
        self.cdp = cdp
        target = cdp.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        self.session = cdp.send("Target.attachToTarget", {"targetId": target, "flatten": True})[
            "sessionId"
        ]
        for m in ("Runtime.enable", "Log.enable", "Page.enable"):
            self.send(m)
        # The app's file input (FilePicker) reports here instead of opening a dialog.
        self.send("Page.setInterceptFileChooserDialog", {"enabled": True})
        # The solver's Worker: its console too.
        self.send(
            "Target.setAutoAttach",
            {"autoAttach": True, "waitForDebuggerOnStart": False, "flatten": True},
        )
        self.send(
            "Emulation.setDeviceMetricsOverride",
            {"width": 1280, "height": 800, "deviceScaleFactor": 1, "mobile": False},
        )
        self.seen_events = 0
        self.workers = set()
        self.tries = {}
        self.widened = None

    def send(self, method, params=None, timeout=60):
        return self.cdp.send(method, params, self.session, timeout)

    def pump_events(self):
        """Enables Runtime on newly attached Workers (their console messages then arrive)."""
        with self.cdp._lock:
            new = self.cdp.events[self.seen_events :]
            self.seen_events = len(self.cdp.events)
        for e in new:
            if e.get("method") == "Target.attachedToTarget":
                s = e["params"]["sessionId"]
                if s not in self.workers:
                    self.workers.add(s)
                    try:
                        self.cdp.send("Runtime.enable", session=s, timeout=10)
                        self.cdp.send("Runtime.runIfWaitingForDebugger", session=s, timeout=10)
                    except Exception:
                        pass

    def stats(self):
        self.pump_events()
        r = self.send(
            "Runtime.evaluate",
            {"expression": "window.gearscopeStats || null", "returnByValue": True},
        )
        v = r.get("result", {}).get("value")
        return json.loads(v) if v else None

    def wait(self, what, cond, timeout):
        deadline = time.time() + timeout
        while time.time() < deadline:
            s = self.stats()
            if s is not None and cond(s):
                return s
            time.sleep(0.1)
        raise TimeoutError(f"timed out after {timeout} s waiting for {what}; last stats: {self.stats()}")

    def click(self, rect):
        x, y = (rect[0] + rect[2]) / 2, (rect[1] + rect[3]) / 2
        for kind in ("mouseMoved", "mousePressed", "mouseReleased"):
            p = {"type": kind, "x": x, "y": y}
            if kind != "mouseMoved":
                p.update({"button": "left", "clickCount": 1, "buttons": 1 if kind == "mousePressed" else 0})
            self.send("Input.dispatchMouseEvent", p)
            time.sleep(0.05)

    def nudge(self):
        """A pointer move over the scene asks egui for a frame (a paused page draws on input)."""
        self.send("Input.dispatchMouseEvent", {"type": "mouseMoved", "x": 900, "y": 120})

    def visible(self, name, timeout=30):
        """Scrolls the left panel (mouse wheel over it) until the widget `name` lies inside its
        visible part at the same place in two frames; returns where it was drawn. A widget
        past the panel's right edge is brought in by widening the panel."""
        deadline = time.time() + timeout
        last = None
        while time.time() < deadline:
            self.nudge()
            time.sleep(0.25)
            s = self.stats()
            marks = (s or {}).get("marks", {})
            r, c = marks.get(name), marks.get("controls")
            if r is None or c is None:
                last = None
                continue
            if r[0] < c[0]:
                raise KeyError(f"{name} at {r} lies left of the left panel's visible part {c}")
            if r[2] > c[2] - 2:
                # Past the panel's right edge (a wide row): widen the panel as a user would, by
                # dragging its edge (egui's resize handle), then look again.
                self.widen(marks, r[2] + 40)
                last = None
                continue
            if r[1] >= c[1] + 2 and r[3] <= c[3] - 2:
                # Put in two different frames (a report read twice proves nothing).
                if last is not None and last[0] == r and last[1] != s["frames"]:
                    return r
                last = (r, s["frames"])
                continue
            last = None
            dy = (r[1] + r[3]) / 2 - (c[1] + c[3]) / 2
            # egui scrolls what the pointer is over: the pointer onto the panel first.
            at = {"x": (c[0] + c[2]) / 2, "y": (c[1] + c[3]) / 2}
            self.send("Input.dispatchMouseEvent", {"type": "mouseMoved", **at})
            self.frame_after("a frame with the pointer on the panel")
            self.send(
                "Input.dispatchMouseEvent",
                {
                    "type": "mouseWheel",
                    **at,
                    "deltaX": 0,
                    "deltaY": max(-300.0, min(300.0, dy)),
                },
            )
        raise TimeoutError(f"{name} not in the left panel's view after {timeout} s; marks: {marks}")

    def frame_after(self, what):
        """Waits for the page to draw a frame after this call."""
        n = self.stats()["frames"]
        self.wait(what, lambda s: s["frames"] > n, 20)

    def widen(self, marks, right):
        """Drags the left panel's right edge to x = `right` [pt]."""
        p = marks.get("controls_panel")
        if p is None:
            raise KeyError(f"the left panel's rectangle is not reported; marks: {marks}")
        x, y = p[2], (p[1] + p[3]) / 2
        left = {"button": "left", "buttons": 1}
        self.send("Input.dispatchMouseEvent", {"type": "mouseMoved", "x": x, "y": y})
        self.frame_after("a frame with the pointer on the panel's edge")
        self.send("Input.dispatchMouseEvent", {"type": "mousePressed", "x": x, "y": y, "clickCount": 1, **left})
        self.frame_after("a frame with the edge pressed")
        for k in range(1, 6):
            xk = x + (right - x) * k / 5
            self.send("Input.dispatchMouseEvent", {"type": "mouseMoved", "x": xk, "y": y, **left})
            self.frame_after("a frame of the drag")
        self.send(
            "Input.dispatchMouseEvent",
            {"type": "mouseReleased", "x": right, "y": y, "clickCount": 1, "button": "left", "buttons": 0},
        )
        self.frame_after("a frame after the drag")
        self.widened = self.stats()["marks"].get("controls_panel")

    def press(self, name, effect, what, tries=3, timeout=8):
        """Clicks the widget `name` (scrolled into view; the pointer over it for a frame first,
        so that egui's hit test of the press sees it hovered) until `effect()` is true; returns
        its value. On this loaded 2-core machine the page draws a frame every 0.4-2 s, and a
        click without that first frame was missed now and then (the file dialog did not open
        in 2 of 3 runs); a missed click is tried again, and every click is counted in
        self.tries (the result's "clicks")."""
        for _ in range(tries):
            r = self.visible(name)
            x, y = (r[0] + r[2]) / 2, (r[1] + r[3]) / 2
            n = self.stats()["frames"]
            self.send("Input.dispatchMouseEvent", {"type": "mouseMoved", "x": x, "y": y})
            self.wait(f"a frame with the pointer on {name}", lambda s: s["frames"] > n, 20)
            self.click(r)
            self.tries[name] = self.tries.get(name, 0) + 1
            deadline = time.time() + timeout
            while time.time() < deadline:
                v = effect()
                if v:
                    return v
                time.sleep(0.2)
        raise TimeoutError(f"{what}: nothing after {tries} clicks on {name}; last stats: {self.stats()}")

    def find_event(self, since, method, ok):
        """The first event `method` after index `since` for which `ok(params)` holds, or None."""
        self.pump_events()
        with self.cdp._lock:
            events = self.cdp.events[since:]
        return next((e for e in events if e.get("method") == method and ok(e.get("params", {}))), None)

    def event_mark(self):
        with self.cdp._lock:
            return len(self.cdp.events)

    def next_event(self, since, method, ok, timeout):
        """The first event `method` after index `since` for which `ok(params)` holds."""
        deadline = time.time() + timeout
        while time.time() < deadline:
            e = self.find_event(since, method, ok)
            if e is not None:
                return e
            time.sleep(0.1)
        raise TimeoutError(f"no {method} in {timeout} s")

    def download(self, since, name, into, folder, timeout=60):
        """Waits for the download of `name` begun after event `since` to complete (the events
        of Browser.setDownloadBehavior with eventsEnabled); moves it to `into`/`name`."""
        begun = self.next_event(
            since, "Browser.downloadWillBegin", lambda p: p.get("suggestedFilename") == name, timeout
        )["params"]
        guid = begun["guid"]
        end = self.next_event(
            since,
            "Browser.downloadProgress",
            lambda p: p.get("guid") == guid and p.get("state") in ("completed", "canceled"),
            timeout,
        )["params"]
        if end["state"] != "completed":
            raise RuntimeError(f"the download of {name} was cancelled: {end}")
        os.makedirs(into, exist_ok=True)
        path = os.path.join(into, name)
        shutil.move(os.path.join(folder, guid), path)
        return {"name": name, "bytes": end.get("receivedBytes"), "path": path}

    def choose_file(self, since, path, timeout=30):
        """Answers the file dialog the app opened after event `since` with the file `path`."""
        opened = self.next_event(since, "Page.fileChooserOpened", lambda p: True, timeout)["params"]
        self.send("DOM.setFileInputFiles", {"files": [path], "backendNodeId": opened["backendNodeId"]})
        return opened

    def screenshot(self, path):
        data = self.send("Page.captureScreenshot", {"format": "png"})["data"]
        with open(path, "wb") as f:
            f.write(base64.b64decode(data))


def console_messages(cdp):
    """Every console call, exception and log entry of the page and its Worker."""
    out = []
    with cdp._lock:
        events = list(cdp.events)
    for e in events:
        m, p = e.get("method"), e.get("params", {})
        if m == "Runtime.consoleAPICalled":
            text = " ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", []))
            out.append({"level": p.get("type"), "text": text, "session": e.get("sessionId")})
        elif m == "Runtime.exceptionThrown":
            d = p.get("exceptionDetails", {})
            text = d.get("exception", {}).get("description") or d.get("text")
            out.append({"level": "exception", "text": text, "session": e.get("sessionId")})
        elif m == "Log.entryAdded":
            en = p.get("entry", {})
            out.append({"level": en.get("level"), "text": en.get("text"), "source": en.get("source")})
    return out


# The brake torque the driver writes into the downloaded TOML before opening it again [N m]
# (the paper's is 1000), and the measured profile it chooses for the pinion.
BRAKE_TORQUE_N_M = 637.5
PROFILE_CSV = "roll_length_mm,deviation_um\n5,0\n12,0.8\n20,1.5\n28,3\n"


def files(page, result, out, downloads, folder):
    """Step 2b: CSV, PNG and TOML downloads; a TOML and a profile CSV opened through the app's
    file input, applied, and the runs that follow."""
    steps, got = result["steps"], result["downloads"]
    result["clicks"] = page.tries

    def drawn(name):
        return lambda: name in (page.stats() or {}).get("marks", {})

    def download(name, button):
        since = page.event_mark()
        page.press(
            button,
            lambda: page.find_event(since, "Browser.downloadWillBegin", lambda p: p.get("suggestedFilename") == name),
            f"the download of {name}",
        )
        return page.download(since, name, downloads, folder)

    def chooser(button, path):
        since = page.event_mark()
        page.press(button, lambda: page.find_event(since, "Page.fileChooserOpened", lambda p: True), "a file dialog")
        page.choose_file(since, path)

    def applied():
        page.press("apply_params", lambda: not page.stats()["draft_edited"], "Apply")

    page.press("export", drawn("export_csv"), "the Export section")
    # The run the CSV holds (tests/web_page.rs checks the file against its speed and frames).
    steps["before_csv"] = page.stats()
    got["csv"] = download("gearscope_traces.csv", "export_csv")
    steps["csv"] = page.wait("the CSV message", lambda s: "downloaded" in (s.get("export_message") or ""), 10)
    got["png"] = download("gearscope_traces.png", "screenshot_png")
    steps["png"] = page.stats()
    page.press("parameters", drawn("download_toml"), "the Parameters section")
    got["toml"] = download("gearscope.toml", "download_toml")
    steps["toml"] = page.wait(
        "the TOML message", lambda s: "downloaded gearscope.toml" in ((s.get("file_message") or [0, ""])[1]), 10
    )
    # Open TOML… with the brake torque changed, then Apply.
    with open(got["toml"]["path"]) as f:
        text = f.read()
    changed, n = re.subn(
        r"^brake_torque_n_m\s*=\s*[^#\n]*?(\s*#|$)", f"brake_torque_n_m = {BRAKE_TORQUE_N_M}\\1", text, flags=re.M
    )
    if n != 1:
        raise KeyError(f"{n} brake_torque_n_m lines in the downloaded TOML")
    brake = os.path.join(out, "brake.toml")
    with open(brake, "w") as f:
        f.write(changed)
    chooser("open_toml", brake)
    steps["toml_opened"] = page.wait(
        "the opened TOML in the editor",
        lambda s: "loaded brake.toml" in ((s.get("file_message") or [0, ""])[1]) and s["draft_edited"],
        20,
    )
    applied()
    steps["toml_applied"] = page.wait(
        "the run with the opened TOML's brake torque",
        lambda s: s.get("run_brake_torque_n_m") == BRAKE_TORQUE_N_M and s.get("run_mode") == "Dynamic",
        120,
    )
    # The pinion's measured profile through its browse button, then Apply.
    profile = os.path.join(out, "pinion_profile.csv")
    with open(profile, "w") as f:
        f.write(PROFILE_CSV)
    browse = "browse.pinion.modification.profile_deviation_csv"
    page.press("section.pinion", drawn(browse), "the Pinion section")
    chooser(browse, profile)
    result["widened_panel"] = page.widened
    steps["profile_chosen"] = page.wait(
        "the chosen profile in the editor", lambda s: s["draft_edited"] or s["param_errors"], 20
    )
    applied()
    steps["profile_applied"] = page.wait(
        "the run with the chosen profile",
        lambda s: (s.get("run_pinion_profile") or {}).get("path") == "pinion_profile.csv"
        and s.get("run_mode") == "Dynamic",
        120,
    )


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dist", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--chromium", default="chromium")
    ap.add_argument("--sweep-range", default="1000,3000,250")
    ap.add_argument("--timeout", type=float, default=240)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    port = free_port()
    server = subprocess.Popen(
        [sys.executable, "-m", "http.server", str(port), "--bind", "127.0.0.1", "--directory", a.dist],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    base = f"http://127.0.0.1:{port}/"
    for _ in range(100):
        try:
            urllib.request.urlopen(base, timeout=1).read()
            break
        except OSError:
            time.sleep(0.1)
    profile = tempfile.mkdtemp(prefix="gearscope-chromium-")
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
    result = {"url": base, "steps": {}, "downloads": {}}
    t = time.time()
    # Downloads land here under their GUIDs (behaviour allowAndName), then move to OUT/downloads.
    download_folder = tempfile.mkdtemp(prefix="gearscope-downloads-")
    downloads = os.path.join(a.out, "downloads")
    try:
        result["browser"] = cdp.send("Browser.getVersion")
        cdp.send(
            "Browser.setDownloadBehavior",
            {"behavior": "allowAndName", "downloadPath": download_folder, "eventsEnabled": True},
        )
        page = Page(cdp)
        # 1. The page with the shipped tables.
        t0 = time.time()
        page.send("Page.navigate", {"url": f"{base}?sweep_range={a.sweep_range}"})
        s = page.wait("the first steady state", lambda s: s.get("steady_state_ms") is not None, a.timeout)
        result["steps"]["steady"] = s
        result["steady_wall_s"] = time.time() - t0
        n = s["frames"]
        s = page.wait("30 played frames", lambda s: s["frames"] >= n + 30, 150)
        result["steps"]["played"] = s
        page.click(s["marks"]["play_pause"])
        s = page.wait("the pause", lambda s: "play_pause" in s["marks"], 10)
        time.sleep(0.5)
        s = page.stats()
        page.screenshot(os.path.join(a.out, "page.png"))
        result["steps"]["paused"] = s
        # 2. The sweep tab and a whole sweep.
        page.click(s["marks"]["sweep_tab"])
        s = page.wait("the Run sweep button", lambda s: "run_sweep" in s["marks"], 20)
        page.click(s["marks"]["run_sweep"])
        t1 = time.time()
        s = page.wait(
            "the whole sweep",
            lambda s: not s["sweep_running"] and s["sweep_rows"] > 0 and len(s["sweep_points"]) == s["sweep_rows"],
            a.timeout,
        )
        result["sweep_wall_s"] = time.time() - t1
        # The picture and the report of one and the same frame: a pointer move asks for a
        # frame, then the report before and after the picture must name the same frame.
        for attempt in range(5):
            page.send("Input.dispatchMouseEvent", {"type": "mouseMoved", "x": 100 + attempt, "y": 500})
            time.sleep(1.5)
            s = page.stats()
            page.screenshot(os.path.join(a.out, "sweep.png"))
            if page.stats()["frames"] == s["frames"]:
                break
        result["steps"]["sweep"] = s
        # Click-to-jump: a click on the sweep's highest pinion-normal point asks for a live run
        # at that speed (rounded to 10 rpm); tests/web_page.rs checks the new run's speed.
        lo, hi, step = (float(v) for v in a.sweep_range.split(","))
        rpms = [lo + k * step for k in range(int(round((hi - lo) / step)) + 1)]
        points = s["sweep_points"]
        if len(points) != len(rpms):
            raise KeyError(f"{len(points)} sweep points for {len(rpms)} speeds")
        # The highest point at another speed than the run shown (else no change could be seen).
        shown = s.get("run_rpm")
        peak = min((k for k in range(len(points)) if rpms[k] != shown), key=lambda k: points[k][1])
        x, y = points[peak]
        result["jump"] = {
            "target_rpm": rpms[peak],
            "px_per_rpm": (points[-1][0] - points[0][0]) / (rpms[-1] - rpms[0]),
            "at": [x, y],
        }
        page.click([x, y, x, y])
        s = page.wait(
            "a run at another speed after the click",
            lambda s: s.get("run_rpm") != shown and s.get("run_mode") == "Dynamic",
            120,
        )
        result["steps"]["jumped"] = s
        # 2b. Downloads and file dialogs, through the app's buttons.
        files(page, result, a.out, downloads, download_folder)
        # 3. The tables built in the browser; a long sweep (641 speeds) cancelled after two.
        t2 = time.time()
        page.send("Page.navigate", {"url": f"{base}?tables=build&sweep_range=600,7000,10"})
        page.wait("the reload", lambda s: s["frames"] < 50 and s.get("steady_state_ms") is None, 60)
        s = page.wait("the steady state with tables built in the browser",
                      lambda s: s.get("steady_state_ms") is not None, a.timeout)
        result["steps"]["built_tables"] = s
        result["built_tables_wall_s"] = time.time() - t2
        page.click(s["marks"]["sweep_tab"])
        s = page.wait("the Run sweep button", lambda s: "run_sweep" in s["marks"], 20)
        page.click(s["marks"]["run_sweep"])
        s = page.wait(
            "two speeds of the sweep",
            lambda s: (s.get("sweep_done") or [0])[0] >= 2 and "cancel_sweep" in s["marks"],
            a.timeout,
        )
        result["steps"]["sweep_progress"] = s
        page.click(s["marks"]["cancel_sweep"])
        s = page.wait("the cancel", lambda s: not s["sweep_running"] and "run_sweep" in s["marks"], 30)
        result["steps"]["cancelled"] = s
        time.sleep(0.5)
        code = 0
    except (TimeoutError, RuntimeError, KeyError) as e:
        result["failure"] = f"{type(e).__name__}: {e}"
        try:
            page.screenshot(os.path.join(a.out, "failure.png"))
        except Exception:
            pass
        code = 2
    finally:
        result["console"] = console_messages(cdp)
        result["total_wall_s"] = time.time() - t
        cdp.close()
        server.terminate()
        server.wait()
        shutil.rmtree(download_folder, ignore_errors=True)
    with open(os.path.join(a.out, "result.json"), "w") as f:
        json.dump(result, f, indent=1)
    if code:
        print(result["failure"], file=sys.stderr)
    sys.exit(code)


if __name__ == "__main__":
    main()
