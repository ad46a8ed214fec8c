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


def main():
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
            tables[tab] = load(os.path.join(d, tab))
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
