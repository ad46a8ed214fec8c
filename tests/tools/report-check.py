#!/usr/bin/env python3
"""report-check.py DIR -- check a granum report directory (granum-report(1)).

Prints one line per check, "ok NAME" or "not ok NAME: why", and exits 1
when any check failed:
  - index.html parses: every element opened is closed in order (void
    elements aside), with Python's html.parser;
  - every chart the page names (figure data-chart) has its .svg, .png and
    .gp in DIR, and every href/src names a file in DIR (no reference out of
    the directory: no scheme, no absolute path, no '..');
  - every number cell (data-table, data-col, data-row) equals the cell of
    that table, column and data row, printed to 6 significant digits
    ('%.6g', or 'nan'), the table read independently here (csv module);
  - no number cell is empty.
With --table NAME=PATH the cells of table NAME are checked against PATH
instead (a table made by hand with the same command).

report-check.py --png-ink FILE.png -- "WIDTH HEIGHT INK": the size of a PNG
(8-bit RGB or RGBA, not interlaced: what chromium writes) and the fraction
of its pixels that are not white (any channel below 250), decoded here
(zlib and the five PNG filters), so that a blank page's screenshot, which
is all white, has INK 0.

report-check.py --shots CHROMIUM PROFILE LOG URL PNG REQS [URL PNG REQS]...
-- one headless chromium (as root: --no-sandbox; every host name resolves
to nothing, --host-resolver-rules) driven over its DevTools pipe
(--remote-debugging-pipe: JSON messages ending in NUL on its fds 3 and 4)
renders each URL in a tab of its own at 1000x1400 and device scale 1 (what
--window-size=1000,1400 --screenshot gives, byte for byte) once the page's
load event fired, writes the screenshot to PNG and to REQS the URL of every
request the tab made (DevTools' Network.requestWillBeSent, the page itself
first, and Network.webSocketCreated: a WebSocket's handshake is no
requestWillBeSent, chromium's net log had it), one a line; chromium's messages go to LOG.  One chromium for
several pages: a start costs ~3.5 s of CPU (its zygote, GPU, network and
storage processes), a page ~0.5 s.

report-check.py --requests REQS -- prints the requests REQS lists, one a
line, and exits 1 when one of them is not a file: URL (a request to the
network).
"""
import csv
import html.parser
import math
import os
import sys

VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link",
        "meta", "source", "track", "wbr", "path", "rect", "circle", "line",
        "polyline", "polygon", "use", "image", "stop", "ellipse"}


class Page(html.parser.HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack, self.errors = [], []
        self.cells, self.refs, self.charts = [], [], []
        self.cell = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag not in VOID:
            self.stack.append(tag)
        for k in ("href", "src", "xlink:href"):
            if k in a and a[k] is not None:
                self.refs.append(a[k])
        if "data-chart" in a:
            self.charts.append(a["data-chart"])
        if tag == "td" and "data-table" in a:
            self.cell = [a["data-table"], a["data-col"], int(a["data-row"]), ""]

    def handle_startendtag(self, tag, attrs):
        a = dict(attrs)
        for k in ("href", "src", "xlink:href"):
            if k in a and a[k] is not None:
                self.refs.append(a[k])

    def handle_endtag(self, tag):
        if tag in VOID:
            return
        if not self.stack or self.stack[-1] != tag:
            self.errors.append("</%s> closes <%s>" % (tag, self.stack[-1] if self.stack else "nothing"))
            if tag in self.stack:
                while self.stack and self.stack.pop() != tag:
                    pass
            return
        self.stack.pop()
        if tag == "td" and self.cell is not None:
            self.cells.append(self.cell)
            self.cell = None

    def handle_data(self, data):
        if self.cell is not None:
            self.cell[3] += data


def load(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f, delimiter="\t")
                if r and not r[0].startswith("#")]
    return rows[0], rows[1:]


def fmt(v):
    x = float(v)
    return "nan" if math.isnan(x) else "%.6g" % x


def png_ink(path):
    import struct
    import zlib
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise SystemExit("not ok %s: not a PNG" % path)
    pos, idat, w = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or colour not in (2, 6) or interlace:
                raise SystemExit("not ok %s: not 8-bit RGB(A)" % path)
            bpp = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw, stride = zlib.decompress(idat), w * bpp
    # Up (2) on whole rows at once: byte-wise sums modulo 256 of two rows
    # read as integers, the bytes' low 7 bits added (no carry leaves a
    # byte) and their top bits by exclusive or; Sub (1), Average (3) and
    # Paeth (4) byte by byte, each byte after its left neighbour
    low7 = int.from_bytes(b"\x7f" * stride, "big")
    top = int.from_bytes(b"\x80" * stride, "big")
    under = bytes(1 if v < 250 else 0 for v in range(256))
    prev, ink, i = bytearray(stride), 0, 0
    for _ in range(h):
        ftype, line = raw[i], bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        if ftype == 2:
            u, v = int.from_bytes(line, "big"), int.from_bytes(prev, "big")
            line = bytearray((((u & low7) + (v & low7)) ^ ((u ^ v) & top)).to_bytes(stride, "big"))
        elif ftype == 1:
            for x in range(bpp, stride):
                line[x] = (line[x] + line[x - bpp]) & 255
        elif ftype == 3:
            for x in range(stride):
                line[x] = (line[x] + ((line[x - bpp] if x >= bpp else 0) + prev[x]) // 2) & 255
        elif ftype == 4:
            for x in range(stride):
                if x >= bpp:
                    a, b, c = line[x - bpp], prev[x], prev[x - bpp]
                else:
                    a, b, c = 0, prev[x], 0
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        elif ftype != 0:
            raise SystemExit("not ok %s: PNG filter %d" % (path, ftype))
        # a pixel is ink when one of its R, G, B is below 250: each byte
        # mapped to 1 (below) or 0, the three channels' maps or'ed
        flags = line.translate(under)
        m = (int.from_bytes(flags[0::bpp], "big") | int.from_bytes(flags[1::bpp], "big")
             | int.from_bytes(flags[2::bpp], "big"))
        ink += bin(m).count("1")
        prev = line
    print("%d %d %.6f" % (w, h, ink / float(w * h)))
    return 0


def requests(path):
    bad = 0
    with open(path) as f:
        for url in f.read().split("\n")[:-1]:
            print(url)
            bad += not url.startswith("file:")
    return 1 if bad else 0


def shots(chromium, profile, logpath, jobs):
    import base64
    import fcntl
    import json
    import select
    import subprocess
    import time
    # chromium reads the commands on its fd 3 and writes on its fd 4: the
    # pipe ends moved above 10 first, so that dup2 always copies (and so
    # clears close-on-exec)
    cmd_r, cmd_w = os.pipe()
    res_r, res_w = os.pipe()
    ends = [fcntl.fcntl(fd, fcntl.F_DUPFD_CLOEXEC, 10) for fd in (cmd_r, res_w)]
    os.close(cmd_r)
    os.close(res_w)

    def child():
        os.dup2(ends[0], 3)
        os.dup2(ends[1], 4)
    args = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
            "--no-first-run", "--disable-background-networking",
            "--disable-component-update", "--disable-sync", "--disable-default-apps",
            "--disable-extensions", "--host-resolver-rules=MAP * ~NOTFOUND",
            "--user-data-dir=" + profile, "--remote-debugging-pipe", "about:blank"]
    with open(logpath, "w") as log:
        proc = subprocess.Popen(args, preexec_fn=child, close_fds=False,
                                stdin=subprocess.DEVNULL, stdout=log, stderr=log)
    for fd in ends:
        os.close(fd)
    buf, events, last = b"", [], [0]

    def recv(deadline):
        nonlocal buf
        while b"\0" not in buf:
            left = deadline - time.time()
            if left <= 0 or not select.select([res_r], [], [], left)[0]:
                raise RuntimeError("no answer from chromium in time")
            data = os.read(res_r, 1 << 20)
            if not data:
                raise RuntimeError("chromium closed its DevTools pipe")
            buf += data
        msg, buf = buf.split(b"\0", 1)
        return json.loads(msg)

    def send(method, params=None, session=None, timeout=100):
        last[0] += 1
        msg = {"id": last[0], "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(cmd_w, json.dumps(msg).encode() + b"\0")
        deadline = time.time() + timeout
        while True:
            r = recv(deadline)
            if r.get("id") == last[0]:
                if "error" in r:
                    raise RuntimeError("%s: %s" % (method, r["error"]))
                return r["result"]
            events.append(r)

    def wait_event(session, method, timeout=100):
        deadline = time.time() + timeout
        seen = 0
        while True:
            for e in events[seen:]:
                if e.get("sessionId") == session and e.get("method") == method:
                    return
            seen = len(events)
            events.append(recv(deadline))
    try:
        for url, png, reqs in jobs:
            target = send("Target.createTarget", {"url": "about:blank"})["targetId"]
            s = send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
            send("Page.enable", session=s)
            send("Network.enable", session=s)
            send("Emulation.setDeviceMetricsOverride", {"width": 1000, "height": 1400,
                 "deviceScaleFactor": 1, "mobile": False}, session=s)
            send("Page.navigate", {"url": url}, session=s)
            wait_event(s, "Page.loadEventFired")
            img = send("Page.captureScreenshot", {"format": "png"}, session=s)["data"]
            with open(png, "wb") as f:
                f.write(base64.b64decode(img))
            with open(reqs, "w") as f:
                for e in events:
                    if e.get("sessionId") != s:
                        continue
                    if e.get("method") == "Network.requestWillBeSent":
                        f.write(e["params"]["request"]["url"] + "\n")
                    elif e.get("method") == "Network.webSocketCreated":
                        f.write(e["params"]["url"] + "\n")
            send("Target.closeTarget", {"targetId": target})
    except RuntimeError as e:
        print("report-check.py --shots: %s" % e, file=sys.stderr)
        proc.kill()
        proc.wait()
        return 1
    try:
        send("Browser.close", timeout=30)
    except RuntimeError:
        pass  # chromium may close the pipe before it answers
    return 1 if proc.wait() not in (0, -15) else 0


def main():
    if sys.argv[1] == "--png-ink":
        return png_ink(sys.argv[2])
    if sys.argv[1] == "--requests":
        return requests(sys.argv[2])
    if sys.argv[1] == "--shots":
        a = sys.argv[2:]
        return shots(a[0], a[1], a[2], [tuple(a[i:i + 3]) for i in range(3, len(a), 3)])
    subst = {}
    while sys.argv[1] == "--table":
        name, path = sys.argv[2].split("=", 1)
        subst[name] = path
        del sys.argv[1:3]
    d = sys.argv[1]
    fails = 0

    def check(cond, name, why=""):
        nonlocal fails
        print(("ok " if cond else "not ok ") + name + ("" if cond else ": " + why))
        fails += 0 if cond else 1

    p = Page()
    with open(os.path.join(d, "index.html")) as f:
        p.feed(f.read())
    p.close()
    check(not p.errors and not p.stack, "index.html parses, every element closed",
          "; ".join(p.errors[:3]) + (" unclosed: %s" % p.stack if p.stack else ""))
    bad = [r for r in p.refs if r.startswith("#") is False and
           ("://" in r or r.startswith("/") or ".." in r or
            not os.path.exists(os.path.join(d, r)))]
    check(not bad, "every href/src is a file of the directory", " ".join(bad[:5]))
    missing = [c + ext for c in p.charts for ext in (".svg", ".png", ".gp")
               if not os.path.exists(os.path.join(d, c + ext))
               or os.path.getsize(os.path.join(d, c + ext)) == 0]
    check(not missing, "every chart (%d) has its svg, png and gp" % len(p.charts), " ".join(missing))
    tables, wrong = {}, []
    for tab, col, row, text in p.cells:
        if tab not in tables:
            tables[tab] = load(subst.get(tab, os.path.join(d, tab)))
        names, rows = tables[tab]
        text = text.strip()
        if not text or col not in names or row >= len(rows):
            wrong.append("%s:%s:%d empty or absent" % (tab, col, row))
            continue
        want = fmt(rows[row][names.index(col)])
        if text != want:
            wrong.append("%s:%s:%d page %s, table %s" % (tab, col, row, text, want))
    check(p.cells and not wrong, "every number (%d) equals its table's cell" % len(p.cells),
          "; ".join(wrong[:5]) or "no number cell")
    print("cells %d charts %d" % (len(p.cells), len(p.charts)))
    return 1 if fails else 0


sys.exit(main())
