#!/usr/bin/env bash
# Refreshes the Foxglove schema copies beside this script from the npm package.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
version="${1:-2.1.0}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
(cd "$tmp" && npm init -y >/dev/null && npm install --silent "@foxglove/schemas@$version")
(cd "$tmp" && node -e '
const s = require("@foxglove/schemas/jsonschema");
const fs = require("fs");
for (const k of ["CompressedImage", "RawImage", "Odometry"])
  fs.writeFileSync(process.argv[1] + "/" + k + ".json", JSON.stringify(s[k], null, 2) + "\n");
' "$here")
echo "updated $here from @foxglove/schemas@$version"
