#!/bin/sh
# report-screenshot.sh -- remake share/examples/report-screenshot.png, the
# README's picture of the demo's report page: the top 900 x 1100 pixels of
# demo-out/report/index.html as Debian's headless chromium renders it
# (deps.txt installs it).  Run after `make demo`, from the source tree:
#   sh share/examples/report-screenshot.sh [PAGE [PNG]]
# As root chromium needs --no-sandbox; every host name resolves to nothing
# (--host-resolver-rules), so that chromium's background services do not
# reach the network (the page itself refers to nothing outside its
# directory: tests/tools/report.sh checks it).
set -e
page=${1:-demo-out/report/index.html}
png=${2:-share/examples/report-screenshot.png}
[ -f "$page" ] || { echo "report-screenshot: $page missing (run make demo first)" >&2; exit 1; }
command -v chromium > /dev/null || { echo "report-screenshot: chromium is not installed" >&2; exit 1; }
dir=$(cd "$(dirname "$page")" && pwd)
prof=$(mktemp -d "${TMPDIR:-/tmp}/report-shot.XXXXXX")
trap 'rm -rf "$prof"' EXIT
timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic \
  --no-first-run --disable-background-networking --disable-component-update \
  --disable-sync --disable-default-apps --disable-extensions \
  --host-resolver-rules='MAP * ~NOTFOUND' --user-data-dir="$prof" \
  --hide-scrollbars --window-size=900,1100 --screenshot="$prof/shot.png" \
  "file://$dir/$(basename "$page")" > "$prof/log" 2>&1 || { cat "$prof/log" >&2; exit 1; }
cp "$prof/shot.png" "$png"
echo "report-screenshot: $png"
