#!/usr/bin/env bash
# The regression gate must catch a deliberate change in the contact law (issue 5): ci run 1 (the cheapest,
# ~10 s) with the Luding loading stiffness k1 changed by one part in a million (100 -> 100.0001 N/m) must
# FAIL against its committed reference, with exit code 1 and a diff that names the final mass.
# Usage: gate_catches_change.sh DOSATOR WORK
set -uo pipefail
dosator=$1
work=$2
rm -rf "$work"
out=$("$dosator" validate --suite ci --runs 1 --jobs 1 --threads 1 --work "$work" --set luding.k1=100.0001 2>&1)
rc=$?
echo "$out"
if [[ $rc -ne 1 ]]; then
  echo "gate_catches_change: expected exit code 1 (a failed comparison), got $rc" >&2
  exit 1
fi
for needle in "FAIL" "final mass"; do
  if ! grep -q "$needle" <<< "$out"; then
    echo "gate_catches_change: the output does not contain '$needle'" >&2
    exit 1
  fi
done
echo "gate_catches_change: k1 + 1e-6 relative was caught"
