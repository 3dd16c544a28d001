#!/usr/bin/env bash
# A picture of a report page as a browser draws it: headless Chromium (Debian
# package chromium) renders DIR/report/index.html into a PNG, or prints it
# into an A4 PDF (the page's print stylesheet) when OUT ends in .pdf.
#
#   bash scripts/report_screenshot.sh DIR OUT.png [WIDTH [HEIGHT]]
#   bash scripts/report_screenshot.sh DIR OUT.pdf
#
# Make the report first (slosh report DIR --html). As root, Chromium needs
# --no-sandbox; it is added then.
set -euo pipefail
dir=${1:?usage: report_screenshot.sh DIR OUT.png|OUT.pdf [WIDTH [HEIGHT]]}
out=${2:?usage: report_screenshot.sh DIR OUT.png|OUT.pdf [WIDTH [HEIGHT]]}
width=${3:-1400}
height=${4:-3000}
page=$(realpath "$dir")/report/index.html
[ -f "$page" ] || { echo "report_screenshot: $page: no report page (run: slosh report $dir --html)" >&2; exit 2; }
browser=$(command -v chromium || command -v chromium-browser || true)
[ -n "$browser" ] || { echo "report_screenshot: chromium not found (Debian package chromium)" >&2; exit 3; }
if [[ "$out" == *.pdf ]]; then
  flags=(--headless --disable-gpu --no-pdf-header-footer --print-to-pdf="$(realpath -m "$out")")
else
  flags=(--headless --disable-gpu --hide-scrollbars --screenshot="$(realpath -m "$out")" --window-size="$width,$height")
fi
[ "$(id -u)" = 0 ] && flags+=(--no-sandbox)
mkdir -p "$(dirname "$out")"
rm -f "$out"
"$browser" "${flags[@]}" "file://$page" >/dev/null 2>&1
[ -s "$out" ] || { echo "report_screenshot: chromium wrote no $out" >&2; exit 1; }
if [[ "$out" == *.pdf ]]; then
  # Chromium writes each page as a plain /Type /Page dictionary.
  echo "pdf: $out ($(grep -a -c -E '/Type /Page($|[^s])' "$out") A4 pages) of $page"
else
  echo "screenshot: $out (${width}x${height}) of $page"
fi
