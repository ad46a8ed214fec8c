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

report-check.py --netlog FILE.json -- the requests that the page made, from
chromium's --log-net-log: the URL_REQUEST_START_JOB events whose network
isolation key is the page's (file://), one URL a line; exits 1 when one of
them is not a file: URL (a request to the network).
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
    prev, ink, i = bytearray(stride), 0, 0
    for _ in range(h):
        ftype, line = raw[i], bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if ftype == 1:
                line[x] = (line[x] + a) & 255
            elif ftype == 2:
                line[x] = (line[x] + b) & 255
            elif ftype == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif ftype == 4:
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        for x in range(0, stride, bpp):
            if min(line[x:x + 3]) < 250:
                ink += 1
        prev = line
    print("%d %d %.6f" % (w, h, ink / float(w * h)))
    return 0


def netlog(path):
    import json
    with open(path) as f:
        d = json.load(f)
    names = {v: k for k, v in d["constants"]["logEventTypes"].items()}
    bad = 0
    for e in d["events"]:
        p = e.get("params", {})
        if names.get(e["type"]) != "URL_REQUEST_START_JOB" or "url" not in p:
            continue
        if not str(p.get("network_isolation_key", "")).startswith("file://"):
            continue  # chromium's own (none reach out: --host-resolver-rules)
        print(p["url"])
        bad += not p["url"].startswith("file:")
    return 1 if bad else 0


def main():
    if sys.argv[1] == "--png-ink":
        return png_ink(sys.argv[2])
    if sys.argv[1] == "--netlog":
        return netlog(sys.argv[2])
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
