#!/usr/bin/env bash
# Rewrites the A/B table between the ab-table markers of results/ab-quick/README.md, the
# README and docs/learning.md from the committed evaluations (summarize.py).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"; root="$here/../.."
table="$(python3 "$here/summarize.py")"
for f in "$here/README.md" "$root/README.md" "$root/docs/learning.md"; do
  TABLE="$table" python3 - "$f" <<'PY'
import os, re, sys
p = sys.argv[1]
s = open(p).read()
new = "<!-- ab-table: results/ab-quick/summarize.py -->\n" + os.environ["TABLE"] + "\n<!-- /ab-table -->"
s2 = re.sub(r"<!-- ab-table: results/ab-quick/summarize.py -->.*?<!-- /ab-table -->", lambda m: new, s, flags=re.S)
open(p, "w").write(s2)
PY
done
