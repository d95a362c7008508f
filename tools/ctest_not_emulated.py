#!/usr/bin/env python3
"""Names of the tests `tools/test --target aarch64` leaves out, joined by '|' (escaped for a
ctest regex): those whose command does not start with the emulator (argv[1]) and that do not
start their programs through it themselves (MIDAAS_EMULATOR in their ENVIRONMENT), read from
`ctest --show-only=json-v1` on stdin, and those matching a regex of the exclusion file
(argv[2]: one regex per line, then the reason; '#' starts a comment)."""
import json
import re
import sys

emulator, exclusions_path = sys.argv[1], sys.argv[2]
patterns = []
with open(exclusions_path) as exclusions:
    for line in exclusions:
        line = line.split("#", 1)[0].strip()
        if line:
            patterns.append(re.compile(line.split()[0]))


def emulated(test):
    if test.get("command") and test["command"][0] == emulator:
        return True
    for prop in test.get("properties", []):
        if prop["name"] == "ENVIRONMENT":
            return any(v.startswith("MIDAAS_EMULATOR=") for v in prop["value"])
    return False


tests = json.load(sys.stdin)["tests"]
names = [
    t["name"] for t in tests if not emulated(t) or any(p.search(t["name"]) for p in patterns)
]
print("|".join(re.escape(n) for n in names))
