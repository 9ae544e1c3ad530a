#!/usr/bin/env bash
# Fails when a ctest test of the build (build/, or $BUILD_DIR) has no tier: every test carries
# exactly one of the labels unit, integration, slow (tests/CMakeLists.txt, docs/testing.md).
# Prints the count of each tier.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
ctest --test-dir "$build_dir" --show-only=json-v1 | /usr/bin/python3 -c '
import json, sys
from collections import Counter
tiers = {"unit", "integration", "slow"}
counts, untiered = Counter(), []
for test in json.load(sys.stdin)["tests"]:
    labels = set()
    for prop in test.get("properties", []):
        if prop["name"] == "LABELS":
            labels = set(prop["value"])
    found = labels & tiers
    if len(found) != 1:
        untiered.append("%s (labels: %s)" % (test["name"], ", ".join(sorted(labels)) or "none"))
    else:
        counts[found.pop()] += 1
print("test tiers: " + ", ".join(f"{tier} {counts[tier]}" for tier in ("unit", "integration", "slow")))
if untiered:
    print(f"check_test_tiers: {len(untiered)} tests without exactly one tier label:", *untiered[:20], sep="\n  ")
    sys.exit(1)
'
