#!/usr/bin/env bash
# The module rules that a reader relies on, checked (a ctest test and a CI step):
#  - headers of the physics and solver modules (aero, model, control, simulation, care) include no
#    file-format or file-system library: nlohmann, toml++, <fstream>, <filesystem>;
#  - no file under src/ is longer than 650 lines (a file per idea);
#  - code cites docs/model.md, never a file outside the repository, and holds no machine path;
#  - every module folder of include/rotorbeam/ is named in docs/architecture.md's "What is where"
#    (the module list moved there from the README).
set -uo pipefail
cd "$(dirname "$0")/.."
failures=0
fail() { echo "check_layout: $*"; failures=$((failures + 1)); }

for module in aero model control simulation care; do
  while IFS= read -r hit; do
    fail "physics header includes I/O: $hit"
  done < <(grep -nE '#include *[<"](nlohmann/|toml\+\+/|fstream>|filesystem>)' include/rotorbeam/$module/*.hpp 2>/dev/null)
done

while IFS= read -r file; do
  lines=$(wc -l < "$file")
  ((lines <= 650)) || fail "$file has $lines lines (at most 650)"
done < <(git ls-files 'src/*.cpp' 'src/*.hpp')

while IFS= read -r hit; do
  fail "reference outside the repository: $hit"
done < <(git ls-files include src apps tests bench fuzz python examples | grep -vE '\.(json|csv|png)$' |
         xargs grep -nE 'MODEL\.md|\.\./shared|/work/' 2>/dev/null)

where=$(sed -n '/^## What is where/,/^## /p' docs/architecture.md)
[[ -n $where ]] || fail "docs/architecture.md has no \"## What is where\" section"
for folder in include/rotorbeam/*/; do
  name=$(basename "$folder")
  grep -q "$name/" <<<"$where" ||
    fail "docs/architecture.md's \"What is where\" does not name the module $name/"
done

if ((failures > 0)); then
  echo "check_layout: $failures problem(s)"
  exit 1
fi
echo "check_layout: module rules hold"
