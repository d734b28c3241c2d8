# shellcheck shell=bash
# Shared by ab_step.sh and ab_dose.sh (sourced): the median of a file of numbers, and the bitwise check of
# two HDF5 files (every dataset of the first compared with the second's; exit 1 if any differs).
median() { sort -g "$1" | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
same_datasets() {
  /usr/bin/python3 - "$1" "$2" <<'PY'
import sys, h5py, numpy as np
fa, fb = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
names = []
fa.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
same = sum(1 for n in names if n in fb and np.array_equal(fa[n][()], fb[n][()]))
print(f"bitwise: {same}/{len(names)} datasets equal")
sys.exit(0 if same == len(names) else 1)
PY
}
