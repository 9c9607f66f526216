#!/usr/bin/env bash
# check_report_chromium.sh CHROMIUM REPORT.html
# Opens the regression report in headless Chromium twice: with #selftest, dumping the
# DOM after the page's own check (every <img> decoded, every toggle and slider changes
# what is shown), which must say PASS; and for a screenshot saved beside the report.
# Exit 77 (CTest: skipped) when chromium is not installed.
set -euo pipefail
chromium=${1:-}
report=$2
if [[ -z "$chromium" || "$chromium" == *NOTFOUND* || ! -x "$chromium" ]]; then
  echo "chromium is not installed (scripts/install-deps installs it); skipping"
  exit 77
fi
[[ -f "$report" ]] || { echo "no report at $report"; exit 1; }
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
       --disable-component-update --disable-sync --disable-extensions --user-data-dir="$profile"
       --virtual-time-budget=5000)
url="file://$(realpath "$report")"
dom=$(timeout 90 "$chromium" "${flags[@]}" --dump-dom "$url#selftest" 2>"$profile/stderr.txt") || {
  cat "$profile/stderr.txt"; echo "chromium failed"; exit 1; }
result=$(printf '%s' "$dom" | grep -o '<pre id="selftest">[^<]*</pre>' || true)
echo "selftest: $result"
shot="$(dirname "$report")/report.png"
rm -f "$shot"
timeout 90 "$chromium" "${flags[@]}" --window-size=1400,2000 --screenshot="$shot" "$url" 2>"$profile/stderr.txt" || {
  cat "$profile/stderr.txt"; echo "chromium screenshot failed"; exit 1; }
[[ -s "$shot" ]] || { echo "no screenshot written"; exit 1; }
echo "screenshot: $shot"
[[ "$result" == '<pre id="selftest">PASS '* ]] || { echo "report self-test did not pass"; exit 1; }
